"""The command line contract: JSON fields, readable lines, one-line errors with exit 2."""

import json
import subprocess
import sys

import pytest

import slipgait
from slipgait.cli import main
from slipgait.cli.main import COMMANDS, build_parser
from slipgait.data.integrity import checksum_path


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_step_json_contract(capsys):
    code, out, err = run(
        ["step", "W", "--r", "0.98", "--vy", "0.2", "--alpha", "68", "--json"], capsys
    )
    assert code == 0 and err == ""
    d = json.loads(out)
    for key in ("ok", "outcome", "gait", "r", "vy", "vx", "step_time", "energy_error"):
        assert key in d
    expected = slipgait.step("W", 0.98, 0.2, 68.0)
    assert d["ok"] is True and d["gait"] == "W" and d["outcome"] == "success"
    assert d["r"] == expected.r and d["vy"] == expected.vy and d["vx"] == expected.vx


def test_step_json_failure_has_nulls(capsys):
    code, out, _ = run(
        ["step", "GR", "--r", "0.98", "--vy", "0.2", "--alpha", "68", "--json"], capsys
    )
    d = json.loads(out)
    assert code == 0 and d["ok"] is False and d["outcome"] == "wrong_gait" and d["gait"] == "W"
    assert d["r"] is None and d["vy"] is None and d["vx"] is None


def test_step_text_line(capsys):
    code, out, _ = run(["step", "W", "--r", "0.98", "--vy", "0.2", "--alpha", "68"], capsys)
    assert code == 0 and out.startswith("W step ok") and out.count("\n") == 1


@pytest.mark.parametrize(
    ("args", "word"),
    [
        (["step", "W", "--r", "1.5", "--vy", "0", "--alpha", "70"], "r=1.5"),
        (["step", "W", "--r", "0.95", "--vy", "0", "--alpha", "95"], "95"),
        (["step", "W", "--r", "0.95", "--vy", "0", "--alpha", "0"], "alpha"),
        (["step", "W", "--r", "0.95", "--vy", "0", "--alpha", "70", "--energy", "700"], "700"),
        (["step", "Q", "--r", "0.95", "--vy", "0", "--alpha", "70"], "'Q'"),
        (["step", "W", "--r", "nan", "--vy", "0", "--alpha", "70"], "nan"),
        (["step", "W", "--r", "0.95", "--vy", "0", "--alpha", "70", "--k", "-3"], "-3"),
        (["step", "W", "--r", "0.95", "--vy", "0", "--alpha", "70", "--m", "0"], "m must"),
        (
            [
                "sweep",
                "--energy",
                "820",
                "--points",
                "10",
                "--alphas",
                "3",
                "--out",
                "/no/such/folder/x.nc",
            ],
            "/no/such/folder",
        ),
        (["sweep", "--energy", "820", "--points", "0", "--alphas", "3", "--out", "x.nc"], "'0'"),
        (["frobnicate"], "frobnicate"),
    ],
)
def test_bad_input_one_line_exit_2(args, word, capsys):
    code, out, err = run(args, capsys)
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1 and err.startswith("slipgait: error:")
    assert word in err
    assert "Traceback" not in err


def test_sweep_writes_dataset(tmp_path, capsys):
    import xarray as xr

    target = tmp_path / "maps.nc"
    code, out, err = run(
        ["sweep", "--energy", "830", "--points", "60", "--alphas", "4", "--out", str(target)],
        capsys,
    )
    assert code == 0, err
    ds = xr.open_dataset(target)
    assert set(ds.dims) == {"alpha", "point", "triangle", "corner"} and ds.sizes["alpha"] == 4
    for name in ("r", "vy", "r_hat", "vy_hat"):
        assert ds[name].dims == ("point",)
    assert float(ds.attrs["param_energy"]) == 830.0
    assert ds["R_outcome"].attrs["flag_meanings"].split()[0] == "success"
    # nothing half-written beside it (the data layer's checksum file may be)
    assert set(tmp_path.iterdir()) - {checksum_path(target)} == {target}


def test_console_script_and_module_entry_point():
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "slipgait",
            "step",
            "R",
            "--r",
            "0.95",
            "--vy",
            "0",
            "--alpha",
            "70",
            "--json",
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0 and json.loads(proc.stdout)["outcome"] in slipgait.OUTCOME_NAMES
    bad = subprocess.run(
        [sys.executable, "-m", "slipgait", "step", "R", "--r", "2", "--vy", "0", "--alpha", "70"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert bad.returncode == 2 and bad.stdout == "" and "Traceback" not in bad.stderr


def test_command_table_builds_every_sub_command():
    assert list(COMMANDS) == ["step", "sweep", "fixed-points", "plan"]
    parser = build_parser()
    for name, command in COMMANDS.items():
        module = command.load()
        assert command.help and callable(module.add_arguments) and callable(module.run)
        assert name in parser.format_help()


def test_a_command_imports_only_its_own_module():
    code = (
        "import sys; from slipgait.cli.main import main; main(['step', 'W', '--r', '0.98', "
        "'--vy', '0.2', '--alpha', '68']); print(sorted(m for m in sys.modules "
        "if m.startswith('slipgait.cli.')))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert "slipgait.cli.step" in out, out
    for other in ("sweep", "fixed_points", "plan"):
        assert f"slipgait.cli.{other}'" not in out, out
