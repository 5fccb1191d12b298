"""Provenance: the one writer and reader of the settings, version, commit and time."""

import datetime as dt
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import slipgait
from slipgait import Params, Tolerances
from slipgait.data import io as sio
from slipgait.data import provenance as prov


def _dataset():
    return xr.Dataset(
        {"R_step_time": (("alpha", "point"), np.array([[0.5, np.nan], [0.25, 1.0]]))},
        coords={"alpha": ("alpha", [60.0, 70.0])},
        attrs={"title": "test"},
    )


def test_provenance_attrs_fields():
    p = Params(energy=830.0)
    tol = Tolerances(rtol=1e-9, atol=1e-11, t_max=4.0)
    attrs = prov.provenance_attrs(p, tol)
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
    commit = prov.git_commit()
    assert commit.split("-")[0] == head


def test_git_commit_unknown_outside_checkout(tmp_path, monkeypatch):
    monkeypatch.setenv("GIT_CEILING_DIRECTORIES", str(tmp_path.parent))
    assert prov.git_commit(tmp_path) == "unknown"
    monkeypatch.setenv("PATH", str(tmp_path))  # no git executable at all
    assert prov.git_commit() == "unknown"


def test_provenance_in_written_file(tmp_path):
    p, tol = Params(), Tolerances()
    ds = _dataset()
    ds.attrs.update(prov.provenance_attrs(p, tol))
    sio.write_netcdf(ds, tmp_path / "x.nc")
    back = sio.open_dataset(tmp_path / "x.nc")
    assert back.attrs["param_energy"] == 820.0
    assert back.attrs["git_commit"] == ds.attrs["git_commit"]
    assert os.path.getsize(tmp_path / "x.nc") > 0


def test_with_provenance_keeps_and_overrides():
    p, tol = Params(energy=800.0), Tolerances()
    ds = _dataset()
    ds.attrs["param_energy"] = 1.0  # stale, must be replaced
    out = prov.with_provenance(ds, p, tol, max_steps=np.int32(25))
    assert out.attrs["title"] == "test" and out.attrs["max_steps"] == 25
    assert out.attrs["param_energy"] == 800.0
    assert ds.attrs["param_energy"] == 1.0  # input untouched
    assert prov.params_from_attrs(out) == p
    assert prov.tolerances_from_attrs(dict(out.attrs)) == tol
    keys = list(prov.provenance_attrs(p, tol))
    assert keys[0] == "Conventions" and keys[-3:] == ["slipgait_version", "git_commit", "created"]


def test_readers_reject_incomplete_attrs():
    with pytest.raises(ValueError, match="parameter set"):
        prov.params_from_attrs({"param_bogus": 1.0})
    with pytest.raises(ValueError, match="tolerances"):
        prov.tolerances_from_attrs({"tolerance_bogus": 1.0})


def test_settings_differences_and_commits():
    a = prov.provenance_attrs(Params(), Tolerances())
    b = prov.provenance_attrs(Params(energy=790.0), Tolerances(rtol=1e-9))
    assert set(prov.recorded_settings(a)) == {
        k for k in a if k.startswith(("param_", "tolerance_"))
    }
    assert prov.settings_differences(a, a) == []
    assert prov.settings_differences(a, b) == ["param_energy", "tolerance_rtol"]
    assert prov.settings_differences(a, b, ignore=["param_energy"]) == ["tolerance_rtol"]
    assert prov.source_commits(
        [{"git_commit": "b"}, {"git_commit": "a"}, {}, {"git_commit": "a"}]
    ) == [
        "a",
        "b",
        "unknown",
    ]
