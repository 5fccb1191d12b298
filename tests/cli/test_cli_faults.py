"""Bad input to the command line (issue 13): one line on stderr, exit 2, before any work.

Each test fails if its fault comes back: a traceback, an error after the computation, a
wrong option named, or a half-written output file.
"""

import importlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import slipgait.memory
from slipgait.analyses.planner.beam import Planner
from slipgait.cli import main
from slipgait.cli import sweep as sweep_cli
from slipgait.data.integrity import DiskFullError

SWEEP = ["sweep", "--energy", "820", "--points", "60", "--alphas", "3"]


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def assert_one_line(code, out, err, *words):
    assert code == 2, err
    assert out == ""
    assert err.count("\n") == 1 and err.startswith("slipgait: error:"), err
    assert "Traceback" not in err
    for word in words:
        assert word in err, err


@pytest.fixture
def no_work(monkeypatch):
    """Make the mesh, the sweep and the planner's search fail loudly if they are reached."""

    def forbidden(*args, **kwargs):
        raise AssertionError("the computation started before the input was checked")

    monkeypatch.setattr(sweep_cli, "disk_mesh", forbidden)
    monkeypatch.setattr(sweep_cli, "sweep", forbidden)
    monkeypatch.setattr(Planner, "plan", forbidden)
    monkeypatch.setattr(Planner, "target_set", forbidden)


def _out_cases(tmp_path):
    folder = tmp_path / "maps.nc"
    folder.mkdir()
    a_file = tmp_path / "plain"
    a_file.write_text("x")
    return {
        "a folder": (folder, "is a folder"),
        "a file as folder": (a_file / "maps.nc", "is a file"),
        "a missing folder": (tmp_path / "missing" / "maps.nc", "does not exist"),
    }


@pytest.mark.parametrize("case", ["a folder", "a file as folder", "a missing folder"])
def test_sweep_out_refused_before_computing(case, tmp_path, capsys, no_work):
    out, word = _out_cases(tmp_path)[case]
    before = sorted(tmp_path.rglob("*"))
    code, stdout, err = run([*SWEEP, "--out", str(out)], capsys)
    assert_one_line(code, stdout, err, word)
    assert sorted(tmp_path.rglob("*")) == before  # nothing half-written


def test_sweep_out_in_unwritable_folder_refused_before_computing(capsys, no_work):
    # the tests run as root, whom chmod does not stop; /proc takes no new file even from root
    code, out, err = run([*SWEEP, "--out", "/proc/slipgait-test-maps.nc"], capsys)
    assert_one_line(code, out, err, "/proc/slipgait-test-maps.nc", "cannot write")


def test_full_disk_at_write_is_one_line(tmp_path, capsys, monkeypatch):
    target = tmp_path / "maps.nc"

    def full(ds, path):
        raise DiskFullError(path, 0)

    monkeypatch.setattr(sweep_cli, "write_netcdf", full)
    code, out, err = run([*SWEEP, "--out", str(target)], capsys)
    assert_one_line(code, out, err, "disk full", str(target))
    assert not target.exists()


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--points", "10000000", "--alphas", "200"], ["10000000 points x 200 angles", "GiB"]),
        (["--points", "100", "--alphas", "10000000"], ["100 points x 10000000 angles", "GiB"]),
    ],
)
def test_sweep_size_refused_with_estimate(args, words, tmp_path, capsys, no_work, monkeypatch):
    # whatever this machine has: 8 GiB here, far below both requests' ~100 GiB
    monkeypatch.setattr(slipgait.memory, "available_memory_bytes", lambda: 8 * 2**30)
    cmd = ["sweep", "--energy", "820", *args, "--out", str(tmp_path / "m.nc")]
    code, out, err = run(cmd, capsys)
    assert_one_line(code, out, err, "needs ~", "8 GiB available", *words)
    assert list(tmp_path.iterdir()) == []


def test_sweep_size_refused_on_this_machine(tmp_path, capsys, no_work):
    cmd = ["sweep", "--energy", "820", "--points", "10000000", "--alphas", "10000000"]
    code, out, err = run([*cmd, "--out", str(tmp_path / "m.nc")], capsys)
    assert_one_line(code, out, err, "needs ~", "available")


def test_plan_alpha_step_refused_with_estimate(capsys, no_work):
    cmd = ["plan", "--r", "0.95", "--vy", "0", "--to", "W", "--alpha-step", "1e-9"]
    code, out, err = run(cmd, capsys)
    assert_one_line(code, out, err, "needs ~", "GiB", "alpha_step 1e-09")


def test_non_unique_alpha_grid_refused(tmp_path, capsys, no_work):
    cmd = [*SWEEP, "--alpha-min", "60", "--alpha-max", "60", "--out", str(tmp_path / "m.nc")]
    code, out, err = run(cmd, capsys)
    assert_one_line(code, out, err, "--alphas 3", "60")
    assert list(tmp_path.iterdir()) == []


def test_points_error_names_the_option(tmp_path, capsys, no_work):
    cmd = ["sweep", "--energy", "820", "--points", "11", "--alphas", "3"]
    code, out, err = run([*cmd, "--out", str(tmp_path / "m.nc")], capsys)
    assert_one_line(code, out, err, "--points", "12", "11")
    assert "n_vertices" not in err


@pytest.mark.parametrize(
    ("option", "value", "word"),
    [
        ("--seed", "-1", "--seed"),
        ("--alpha-step", "0", "--alpha-step"),
        ("--alpha-step", "50", "--alpha-step"),
        ("--alpha-min", "80", "--alpha-max"),
    ],
)
def test_plan_options_checked_before_planning(option, value, word, capsys, no_work):
    cmd = ["plan", "--r", "0.95", "--vy", "0", "--to", "W", "--noise", "1", option, value]
    if option == "--alpha-min":
        cmd += ["--alpha-max", "70"]
    code, out, err = run(cmd, capsys)
    assert_one_line(code, out, err, word, value)


@pytest.mark.parametrize(
    "cmd",
    [
        ["step", "W", "--r", "0.95", "--vy", "0", "--alpha", "70"],
        [*SWEEP, "--out", "never-written.nc"],
        ["fixed-points", "W", "--alpha", "70"],
        ["plan", "--r", "0.95", "--vy", "0", "--to", "W"],
    ],
    ids=["step", "sweep", "fixed-points", "plan"],
)
def test_huge_energy_is_one_line(cmd, capsys, no_work):
    cmd = [a if a != "820" else "1e200" for a in cmd]
    if "--energy" not in cmd:
        cmd += ["--energy", "1e200"]
    code, out, err = run(cmd, capsys)
    assert_one_line(code, out, err, "energy", "1e+200")


@pytest.mark.parametrize(
    ("cmd", "words"),
    [
        (
            ["step", "W", "--r", "0.95", "--vy", "0", "--alpah", "68"],
            ["--alpah", "did you mean --alpha?"],
        ),
        ([*SWEEP, "--outt", "x.nc"], ["--outt", "did you mean --out?"]),
        (["plan", "--r", "0.95", "--vy", "0", "--to", "W", "--zzz"], ["--zzz"]),
    ],
)
def test_mistyped_option_is_named(cmd, words, capsys, no_work):
    code, out, err = run(cmd, capsys)
    assert_one_line(code, out, err, "unrecognized argument", *words)
    assert "required" not in err


def test_abbreviated_option_still_accepted(capsys):
    code, out, err = run(["step", "W", "--r", "0.98", "--vy", "0.2", "--alph", "68"], capsys)
    assert code == 0 and out.startswith("W step ok"), err


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into a chmod 555 folder")
def test_sweep_out_in_read_only_folder_refused(tmp_path, capsys, no_work):
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o555)
    try:
        code, out, err = run([*SWEEP, "--out", str(folder / "m.nc")], capsys)
    finally:
        folder.chmod(0o755)
    assert_one_line(code, out, err, str(folder))
    assert list(folder.iterdir()) == []


def test_first_call_says_once_that_it_compiles(monkeypatch, capsys):
    cli_main = importlib.import_module("slipgait.cli.main")  # the module, not the function

    monkeypatch.setattr(cli_main, "kernels_cached", lambda: False)
    assert cli_main.main(["step", "W", "--r", "0.98", "--vy", "0.2", "--alpha", "68"]) == 0
    err = capsys.readouterr().err
    assert err.count("compiling the numba kernels") == 1 and "once" in err
    monkeypatch.setattr(cli_main, "kernels_cached", lambda: True)
    cli_main.main(["step", "W", "--r", "0.98", "--vy", "0.2", "--alpha", "68"])
    assert "compiling" not in capsys.readouterr().err


def test_kernel_cache_is_found_after_a_call():
    cli_main = importlib.import_module("slipgait.cli.main")  # the module, not the function

    cli_main.main(["step", "W", "--r", "0.98", "--vy", "0.2", "--alpha", "68"])
    assert cli_main.kernels_cached()


def test_sigint_stops_a_long_sweep_promptly_and_writes_nothing(tmp_path):
    """Issue 13: a job must stop on SIGINT. The sweep returns to Python between chunks."""
    exe = str(Path(sys.executable).with_name("slipgait"))
    out = tmp_path / "maps.nc"
    argv = [exe, "sweep", "--energy", "820", "--points", "20000", "--alphas", "400", "--out"]
    proc = subprocess.Popen(
        [*argv, str(out)],
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    time.sleep(8.0)  # imports, kernel cache, the mesh: then well inside the sweep
    assert proc.poll() is None, "the sweep ended before it could be interrupted"
    start = time.monotonic()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert time.monotonic() - start < 15.0
    assert "interrupted" in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []
