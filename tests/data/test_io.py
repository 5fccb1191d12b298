"""Atomic writes of netCDF, JSON and figures; CF attributes applied on write."""

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import xarray as xr  # noqa: E402

from slipgait.data import io as sio  # noqa: E402
from slipgait.data.attrs import apply_cf_attrs, cf_attrs  # noqa: E402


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
    # the writer adds the registered CF attributes, nothing else
    xr.testing.assert_identical(back, apply_cf_attrs(_dataset()))
    assert _leftovers(path.parent) == []
    # the loaded dataset does not keep the file open: it can be replaced at once
    sio.write_netcdf(_dataset() * 2, path)
    assert float(sio.open_dataset(path)["R_step_time"][0, 0]) == 1.0


def test_failed_write_leaves_old_file_and_no_temp(tmp_path):
    path = tmp_path / "maps.nc"
    sio.write_netcdf(_dataset(), path)
    before = path.read_bytes()
    bad = xr.Dataset({"R_step_time": ("n", np.array([object()], dtype=object))})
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


def test_write_netcdf_applies_cf_attrs_once(tmp_path):
    ds = _dataset()
    ds["R_outcome"] = (("alpha", "point"), np.zeros((2, 2), dtype=np.int8))
    sio.write_netcdf(ds, tmp_path / "a.nc")
    sio.write_netcdf(apply_cf_attrs(apply_cf_attrs(ds)), tmp_path / "b.nc")
    a, b = sio.open_dataset(tmp_path / "a.nc"), sio.open_dataset(tmp_path / "b.nc")
    xr.testing.assert_identical(a, b)
    assert a["R_step_time"].attrs["units"] == cf_attrs("R_step_time")["units"]
    assert a["alpha"].attrs["units"] == "degree"
    assert a["R_outcome"].attrs["flag_values"].dtype == np.int8
    assert ds["R_step_time"].attrs == {}  # the caller's dataset is not modified


def test_write_netcdf_refuses_unregistered_variable(tmp_path):
    bad = xr.Dataset({"not_registered": ("n", np.zeros(2))})
    with pytest.raises(ValueError, match="not_registered"):
        sio.write_netcdf(bad, tmp_path / "x.nc")
    assert list(tmp_path.iterdir()) == []


def test_nan_to_none_nested():
    doc = {"a": (1.0, float("inf")), 2: [np.float32("nan"), {"b": np.array([np.nan, 3.0])}]}
    assert sio.nan_to_none(doc) == {"a": [1.0, None], "2": [None, {"b": [None, 3.0]}]}


def test_open_dataset_only_reads_the_named_variables(tmp_path):
    path = tmp_path / "maps.nc"
    ds = _dataset().assign(R_step_length=lambda d: d["R_step_time"] * 3.0)
    sio.write_netcdf(ds, path)
    back = sio.open_dataset(path, only=["R_step_length"])
    assert list(back.data_vars) == ["R_step_length"]
    # every coordinate is kept, the values are those written
    assert list(back.coords) == ["alpha"]
    np.testing.assert_array_equal(back["R_step_length"].values, ds["R_step_length"].values)
    # no variable at all: the coordinates alone (e.g. the angle grid of a maps file)
    grid = sio.open_dataset(path, only=[])
    assert list(grid.data_vars) == [] and grid["alpha"].values.tolist() == [60.0, 70.0]
    # the file is closed: it can be replaced at once
    sio.write_netcdf(ds * 2, path)
    assert float(sio.open_dataset(path, only=["R_step_time"])["R_step_time"][0, 0]) == 1.0


def test_open_dataset_only_names_a_missing_variable(tmp_path):
    path = tmp_path / "maps.nc"
    sio.write_netcdf(_dataset(), path)
    with pytest.raises(ValueError, match=r"lacks the variables \['D_r'\]") as err:
        sio.open_dataset(path, only=["R_step_time", "D_r"])
    assert "\n" not in str(err.value)
    # a missing variable is not a damaged file: the file stays
    assert path.exists()
