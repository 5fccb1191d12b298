"""Issue 11 item 5 and issue 9 item 4: the command line as a researcher meets it.

Progress of ``sweep`` (tqdm, in points, with elapsed time and ETA), ``--threads``, the mesh
triangles in its file, the outcome's description of a failed step, the numbers' precision,
the warning of an angle that looks like radians, and the light imports of ``step``.
"""

import importlib
import json
import re
import subprocess
import sys

import matplotlib
import numpy as np
import pytest
import xarray as xr

import slipgait
from slipgait import Params
from slipgait.cli import main
from slipgait.cli import sweep as sweep_cli
from slipgait.cli.common import fmt, fmt_angle
from slipgait.data import open_maps
from slipgait.mesh import disk_mesh
from slipgait.vocabulary import Outcome

matplotlib.use("Agg")

SWEEP = ["sweep", "--energy", "820", "--points", "60", "--alphas", "3"]
STEP_W = ["step", "W", "--r", "0.98", "--vy", "0.2", "--alpha", "68"]


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


# --- sweep: blocks, progress, threads, triangles ----------------------------------------


def test_blocks_give_the_numbers_of_one_call():
    mesh = disk_mesh(Params(), 150)
    r, vy = mesh["r"].values, mesh["vy"].values
    alphas = np.array([60.0, 68.0, 76.0, 84.0])
    whole = slipgait.sweep(r, vy, alphas, Params(), slipgait.Tolerances())
    counts = []
    blocks = sweep_cli.sweep_blocks(
        r, vy, alphas, Params(), slipgait.Tolerances(), block_points=37, on_block=counts.append
    )
    assert counts == [37, 37, 37, 37, r.size - 4 * 37]  # uneven last block
    assert set(blocks) == set(whole)
    for key, values in whole.items():
        assert blocks[key].dtype == values.dtype, key
        np.testing.assert_array_equal(blocks[key], values, err_msg=key)  # NaN == NaN here
    assert (whole["R_outcome"] == Outcome.SUCCESS).any() and (whole["D_outcome"] == 0).any()


def test_progress_counts_points_with_elapsed_time_and_eta(tmp_path, capsys):
    code, out, err = run([*SWEEP, "--out", str(tmp_path / "m.nc"), "--progress"], capsys)
    assert code == 0, err
    assert "60/60" in err and "point" in err
    assert re.search(r"\[\d\d:\d\d<\d\d:\d\d", err), err  # tqdm's [elapsed<remaining
    assert out.startswith("wrote ")


def test_no_progress_when_stderr_is_no_terminal_or_when_asked(tmp_path, capsys):
    # capsys's stderr is no terminal: no bar by default
    code, _, err = run([*SWEEP, "--out", str(tmp_path / "a.nc")], capsys)
    assert code == 0 and err == ""
    code, _, err = run([*SWEEP, "--out", str(tmp_path / "b.nc"), "--no-progress"], capsys)
    assert code == 0 and err == ""


@pytest.mark.parametrize(
    ("value", "words"),
    [("0", ["--threads", "'0'"]), ("x", ["--threads", "'x'"]), ("999", ["999", "NUMBA"])],
)
def test_bad_threads_is_one_line_before_any_work(value, words, tmp_path, capsys, monkeypatch):
    def forbidden(*args, **kwargs):
        raise AssertionError("the computation started before --threads was checked")

    monkeypatch.setattr(sweep_cli, "disk_mesh", forbidden)
    code, out, err = run([*SWEEP, "--out", str(tmp_path / "m.nc"), "--threads", value], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1, err
    assert err.startswith("slipgait: error:") and "Traceback" not in err
    for word in words:
        assert word in err, err
    assert list(tmp_path.iterdir()) == []


def test_threads_reach_the_kernels_and_keep_the_numbers(tmp_path, capsys, monkeypatch):
    asked = []
    real = sweep_cli.numba_threads

    def spy(threads):
        asked.append(threads)
        return real(threads)

    monkeypatch.setattr(sweep_cli, "numba_threads", spy)
    one, default = tmp_path / "one.nc", tmp_path / "default.nc"
    assert run([*SWEEP, "--out", str(one), "--threads", "1"], capsys)[0] == 0
    assert run([*SWEEP, "--out", str(default)], capsys)[0] == 0
    assert asked == [1, None]
    with xr.open_dataset(one) as a, xr.open_dataset(default) as b:
        xr.testing.assert_identical(a.drop_attrs(), b.drop_attrs())


def test_sweep_file_has_the_mesh_and_draws_alone(tmp_path, capsys):
    from slipgait.plots.section import plot_region

    target = tmp_path / "maps.nc"
    code, out, err = run([*SWEEP, "--out", str(target)], capsys)
    assert code == 0, err
    mesh = disk_mesh(Params(), 60)
    with xr.open_dataset(target) as ds:
        assert ds["triangles"].dims == ("triangle", "corner")
        np.testing.assert_array_equal(ds["triangles"].values, mesh["triangles"].values)
        for name in ("r", "vy", "r_hat", "vy_hat"):
            np.testing.assert_array_equal(ds[name].values, mesh[name].values)
        assert f"{mesh.sizes['triangle']} triangles" in out
        # drawn from the file alone, no mesh file
        ok = (ds["R_outcome"].isel(alpha=2) == Outcome.SUCCESS).astype(float)
        ax = plot_region(ok, ds)
        assert len(ax.collections) >= 1
    walk = open_maps(target, gait="W")
    assert walk["outcome"].dims == ("alpha", "point") and "triangles" in walk


# --- step: failed outcome, precision, radians ---------------------------------------------


def test_failed_step_says_what_happened(capsys):
    code, out, err = run(["step", "GR", "--r", "0.98", "--vy", "0.2", "--alpha", "68"], capsys)
    assert code == 0 and err == "" and out.count("\n") == 1
    assert out.startswith("GR step failed (wrong_gait): ")
    assert Outcome.WRONG_GAIT.description in out and "a W step happened" in out
    code, out, _ = run(["step", "W", "--r", "0.98", "--vy", "0.2", "--alpha", "30"], capsys)
    res = slipgait.step("W", 0.98, 0.2, 30.0)
    assert not res.ok and Outcome(res.outcome).description in out


def test_step_numbers_to_six_significant_digits(capsys):
    code, out, _ = run(STEP_W, capsys)
    res = slipgait.step("W", 0.98, 0.2, 68.0)
    assert code == 0
    for name, value in (("r", res.r), ("vy", res.vy), ("vx", res.vx)):
        assert f"{name} = {value:.6g} " in out, out
    assert f"step time {res.step_time:.6g} s" in out and f"length {res.step_length:.6g} m" in out
    # no number of the line carries more than six significant digits
    for number in re.findall(r"-?\d[\d.]*(?:e-?\d+)?", out):
        digits = number.lstrip("-").split("e")[0].replace(".", "").lstrip("0")
        assert len(digits) <= 6, (number, out)


def test_angles_to_a_hundredth_of_a_degree_in_every_command(capsys):
    assert fmt_angle(68.0) == "68.00" and fmt_angle(70.8349) == "70.83"
    assert fmt(0.9762897750679743) == "0.97629" and fmt(-0.1207175) == "-0.120718"
    _, out, _ = run(["fixed-points", "W", "--alpha", "70"], capsys)
    assert out.startswith("W at alpha = 70.00 deg")
    assert "r* = 0.97629 m" in out, out  # 0.9762897750679743 to 6 significant digits
    _, out, _ = run(["plan", "--r", "0.982", "--vy", "0", "--from", "GR", "--to", "W"], capsys)
    rows = [line.split() for line in out.splitlines() if re.match(r"\s+\d+\s+(R|W|GR)\s", line)]
    assert rows, out
    for row in rows:
        assert re.fullmatch(r"\d+\.\d\d", row[2]), row  # alpha [deg]
    assert re.search(r"alpha\* = \d+\.\d\d deg", out) and "--json gives them in full" in out


def test_radian_like_angle_draws_one_warning(capsys):
    code, out, err = run(["step", "W", "--r", "0.98", "--vy", "0.2", "--alpha", "1.2"], capsys)
    assert code == 0 and out.count("\n") == 1  # the step is still computed, in degrees
    assert err.count("\n") == 1 and err.startswith("slipgait: warning: --alpha 1.2")
    assert "degrees" in err and "68.75" in err  # 1.2 rad
    _, _, err = run(STEP_W, capsys)
    assert err == ""


def test_radian_like_sweep_range_draws_one_warning(tmp_path, capsys):
    argv = ["sweep", "--energy", "820", "--points", "12", "--alphas", "2"]
    code, _, err = run(
        [*argv, "--alpha-min", "1.0", "--alpha-max", "1.5", "--out", str(tmp_path / "m.nc")],
        capsys,
    )
    assert code == 0 and err.count("\n") == 1 and "--alpha-min 1 is read in degrees" in err


# --- the fixed cost of a call --------------------------------------------------------------

HEAVY = ("xarray", "pandas", "scipy.optimize", "scipy.spatial", "matplotlib", "netCDF4")


def test_step_imports_no_heavy_library():
    code = (
        "import sys, json; from slipgait.cli.main import main; "
        f"main({STEP_W!r} + ['--json']); "
        f"print(json.dumps([m for m in {HEAVY!r} if m in sys.modules]))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    *_, last = out.strip().splitlines()
    assert json.loads(last) == [], out


def test_compiling_notice_follows_numba_cache_dir(tmp_path, monkeypatch):
    cli_main = importlib.import_module("slipgait.cli.main")  # the module, not the function

    main(STEP_W)  # the kernels are in the default cache now
    assert cli_main.kernels_cached()
    # numba then looks only there: an empty folder means the next call compiles
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    assert not cli_main.kernels_cached()
    (tmp_path / "slipgait" / "core").mkdir(parents=True)
    (tmp_path / "slipgait" / "core" / "one_step.run_step-1.py311.nbi").write_bytes(b"x")
    assert cli_main.kernels_cached()
