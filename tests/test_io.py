"""Atomic writes and provenance attributes."""

import datetime as dt
import json
import os
import subprocess
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import xarray as xr  # noqa: E402

import slipgait  # noqa: E402
from slipgait import Params, Tolerances  # noqa: E402
from slipgait.data import io as sio  # noqa: E402


def _dataset():
    return xr.Dataset(
        {"R_step_time": (("alpha", "point"), np.array([[0.5, np.nan], [0.25, 1.0]]))},
        coords={"alpha": ("alpha", [60.0, 70.0])},
        attrs={"title": "test"},
    )


def _leftovers(folder: Path):
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


def test_netcdf_round_trip_and_no_temp_left(tmp_path):
    path = tmp_path / "sub" / "maps.nc"
    assert sio.write_netcdf(_dataset(), path) == path
    back = sio.open_dataset(path)
    xr.testing.assert_identical(back, _dataset())
    assert _leftovers(path.parent) == []
    # the loaded dataset does not keep the file open: it can be replaced at once
    sio.write_netcdf(_dataset() * 2, path)
    assert float(sio.open_dataset(path)["R_step_time"][0, 0]) == 1.0


def test_failed_write_leaves_old_file_and_no_temp(tmp_path):
    path = tmp_path / "maps.nc"
    sio.write_netcdf(_dataset(), path)
    before = path.read_bytes()
    bad = xr.Dataset({"x": ("n", np.array([object()], dtype=object))})
    with pytest.raises(Exception):  # noqa: B017 - netCDF4 / xarray raise various types
        sio.write_netcdf(bad, path)
    assert path.read_bytes() == before
    assert _leftovers(tmp_path) == []


def test_failed_first_write_creates_nothing(tmp_path):
    path = tmp_path / "claims.json"
    with pytest.raises(TypeError):
        sio.write_json({"x": object()}, path)
    assert not path.exists()
    assert list(tmp_path.iterdir()) == []


def test_atomic_path_rename_only_on_success(tmp_path):
    path = tmp_path / "out.bin"
    with pytest.raises(RuntimeError), sio.atomic_path(path) as tmp:
        tmp.write_bytes(b"partial")
        assert tmp.parent == path.parent and tmp.name.startswith(".out.bin.")
        raise RuntimeError("killed")
    assert not path.exists() and _leftovers(tmp_path) == []
    with sio.atomic_path(path) as tmp:
        tmp.write_bytes(b"complete")
        assert not path.exists()  # nothing at the final name until the rename
    assert path.read_bytes() == b"complete"
    assert oct(path.stat().st_mode & 0o777) == oct(0o644)


def test_stale_temp_of_a_killed_writer_is_removed(tmp_path):
    path = tmp_path / "maps.nc"
    stale = tmp_path / ".maps.nc.abc123.tmp"
    stale.write_bytes(b"truncated")
    other = tmp_path / ".other.nc.abc123.tmp"
    other.write_bytes(b"another target's")
    sio.write_netcdf(_dataset(), path)
    assert not stale.exists()
    assert other.exists()


def test_json_nan_and_numpy(tmp_path):
    path = tmp_path / "a.json"
    doc = {
        "x": np.float64(1.5),
        "n": np.int16(3),
        "nan": float("nan"),
        "arr": np.array([1.0, np.nan]),
    }
    sio.write_json(doc, path)
    text = path.read_text()
    assert "NaN" not in text
    assert json.loads(text) == {"x": 1.5, "n": 3, "nan": None, "arr": [1.0, None]}
    assert sio.read_json(path) == json.loads(text)


def test_save_figure_png(tmp_path):
    fig, ax = plt.subplots(figsize=(2, 2))
    ax.plot([0, 1], [0, 1])
    path = sio.save_figure(fig, tmp_path / "f.png", dpi=50)
    plt.close(fig)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert _leftovers(tmp_path) == []


def test_provenance_attrs_fields():
    p = Params(energy=830.0)
    tol = Tolerances(rtol=1e-9, atol=1e-11, t_max=4.0)
    attrs = sio.provenance_attrs(p, tol)
    assert attrs["param_energy"] == 830.0
    assert attrs["param_m"] == 80.0 and attrs["param_k"] == 15000.0
    assert attrs["param_r0"] == 1.0 and attrs["param_g"] == 9.81
    assert attrs["tolerance_rtol"] == 1e-9 and attrs["tolerance_t_max"] == 4.0
    assert attrs["slipgait_version"] == slipgait.__version__
    created = dt.datetime.fromisoformat(attrs["created"])
    assert created.utcoffset() == dt.timedelta(0)
    assert abs((dt.datetime.now(dt.UTC) - created).total_seconds()) < 60
    # flat values only, so they fit netCDF attributes and JSON
    assert all(isinstance(v, int | float | str) for v in attrs.values())


def test_git_commit_matches_checkout():
    repo = Path(slipgait.__file__).resolve().parent
    head = subprocess.run(
        ["git", "rev-parse", "HEAD"], cwd=repo, capture_output=True, text=True, check=True
    ).stdout.strip()
    commit = sio.git_commit()
    assert commit.split("-")[0] == head


def test_git_commit_unknown_outside_checkout(tmp_path, monkeypatch):
    monkeypatch.setenv("GIT_CEILING_DIRECTORIES", str(tmp_path.parent))
    assert sio.git_commit(tmp_path) == "unknown"
    monkeypatch.setenv("PATH", str(tmp_path))  # no git executable at all
    assert sio.git_commit() == "unknown"


def test_provenance_in_written_file(tmp_path):
    p, tol = Params(), Tolerances()
    ds = _dataset()
    ds.attrs.update(sio.provenance_attrs(p, tol))
    sio.write_netcdf(ds, tmp_path / "x.nc")
    back = sio.open_dataset(tmp_path / "x.nc")
    assert back.attrs["param_energy"] == 820.0
    assert back.attrs["git_commit"] == ds.attrs["git_commit"]
    assert os.path.getsize(tmp_path / "x.nc") > 0
