"""The energy study's files: summaries with provenance joined, settings checked, CF described."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

import slipgait
from slipgait.analyses import energy_study
from slipgait.data import attrs
from slipgait.data.energy_study import join_energy_summaries, join_study
from slipgait.data.io import write_netcdf
from slipgait.data.provenance import with_provenance
from slipgait.vocabulary import GAITS, TRANSITION_PAIRS


def test_registry_holds_every_energy_study_variable():
    for name in ("energy", *attrs.DATASET_VARIABLES["energy_study"]):
        entry = attrs.cf_attrs(name)
        assert entry["long_name"], name
        assert ("units" in entry) != ("flag_values" in entry), name


def test_registry_holds_every_study_axis():
    for name in energy_study.STUDY_PARAMS:
        entry = attrs.cf_attrs(name)
        assert entry["long_name"] and entry["units"], name


def _summary(
    energy: float, w_steps: list[int], w_r_transition: bool, k: float = 15000.0
) -> xr.Dataset:
    """A summary of the unit square mesh as the workflow writes it (with provenance)."""
    p = slipgait.Params(energy=energy, k=k)
    tol = slipgait.Tolerances()
    mesh = xr.Dataset(
        {"triangles": (("triangle", "corner"), np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int32))},
        coords={
            "r_hat": ("point", np.array([0.0, 1.0, 1.0, 0.0])),
            "vy_hat": ("point", np.array([0.0, 0.0, 1.0, 1.0])),
        },
    )
    n = 4
    pairs = [pair.label for pair in TRANSITION_PAIRS]
    transition = np.full((len(pairs), n), np.nan)
    if w_r_transition:
        transition[pairs.index("W->R"), 0] = 60.0
    steps = np.zeros((len(GAITS), n), dtype=np.int64)
    steps[GAITS.index("W")] = w_steps
    regions = xr.Dataset(
        {
            "steps": (("gait", "point"), steps),
            "viability": (("gait", "point"), np.full((len(GAITS), n), np.nan)),
            "alpha_to_stable": (("gait", "point"), np.full((len(GAITS), n), np.nan)),
            "transition_alpha": (("pair", "point"), transition),
        },
        coords={
            "gait": list(GAITS),
            "pair": pairs,
            "r_hat": mesh["r_hat"],
            "vy_hat": mesh["vy_hat"],
        },
        attrs={"max_steps": np.int32(25)},
    )
    maps = xr.Dataset(
        coords={
            "alpha": ("alpha", np.array([60.0, 70.0])),
            "r": ("point", np.array([0.95, 0.97, 0.99, 0.96])),
            "vy": ("point", np.zeros(n)),
        }
    )
    return with_provenance(energy_study.summarize_energy(regions, mesh, maps, p, tol), p, tol)


def test_join_reads_files_checks_settings_and_records_them(tmp_path):
    a = _summary(840.0, [24, 0, 0, 0], False)
    b = _summary(800.0, [0, 0, 0, 0], True)
    path = write_netcdf(a, tmp_path / "E840_summary.nc")
    study = join_energy_summaries([path, b])
    np.testing.assert_array_equal(study["energy"].values, [800.0, 840.0])
    np.testing.assert_allclose(study["frac_at_least_one_step"].sel(gait="W").values, [0.0, 1 / 3])
    assert study["energy"].attrs["units"] == "J"
    assert "param_energy" not in study.attrs and study.attrs["param_m"] == 80.0
    assert study.attrs["Conventions"] == "CF-1.10"
    assert int(study.attrs["max_steps"]) == 25
    assert {"slipgait_version", "git_commit", "created", "energy_git_commits"} <= set(study.attrs)
    with pytest.raises(ValueError, match="more than once"):
        join_energy_summaries([a, a])
    with pytest.raises(ValueError, match="no energy summaries"):
        join_energy_summaries([])
    other = a.copy()
    other.attrs = {**a.attrs, "param_k": 20000.0}
    with pytest.raises(ValueError, match="param_k"):
        join_energy_summaries([b, other])
    other = a.copy()
    other.attrs = {**a.attrs, "max_steps": np.int32(10)}
    with pytest.raises(ValueError, match="max_steps"):
        join_energy_summaries([b, other])


def test_join_study_keys_the_sets_by_their_recorded_parameters(tmp_path):
    # a 2 x 2 study over (energy, k): each summary's place comes from its provenance
    sets = {
        (800.0, 12000.0): _summary(800.0, [24, 0, 0, 0], False, k=12000.0),
        (800.0, 18000.0): _summary(800.0, [3, 3, 0, 0], False, k=18000.0),
        (840.0, 12000.0): _summary(840.0, [0, 0, 0, 0], True, k=12000.0),
        (840.0, 18000.0): _summary(840.0, [1, 1, 1, 1], True, k=18000.0),
    }
    files = [
        write_netcdf(ds, tmp_path / f"E{e:g}_k{k:g}.nc") for (e, k), ds in reversed(sets.items())
    ]
    study = join_study(files, ("energy", "k"))
    assert study["frac_at_least_one_step"].dims == ("energy", "k", "gait")
    np.testing.assert_array_equal(study["k"].values, [12000.0, 18000.0])
    assert study["k"].attrs["units"] == "N m-1" and study["energy"].attrs["units"] == "J"
    for (e, k), ds in sets.items():
        got = study["frac_at_least_one_step"].sel(energy=e, k=k).values
        np.testing.assert_array_equal(got, ds["frac_at_least_one_step"].values)
    assert "param_k" not in study.attrs and "param_energy" not in study.attrs
    assert study.attrs["param_m"] == 80.0
    # a study over k at one energy holds the energy as a shared setting
    one = join_study([sets[(800.0, 12000.0)], sets[(800.0, 18000.0)]], ["k"])
    assert dict(one["frac_finite_stable"].sizes) == {"k": 2, "gait": 3}
    assert "energy" not in one.coords and one.attrs["param_energy"] == 800.0
    assert "param_k" not in one.attrs
    # sets that differ in a parameter that is not an axis do not form a study
    with pytest.raises(ValueError, match="m = 80 was computed with other settings: param_k"):
        join_study([sets[(800.0, 12000.0)], sets[(800.0, 18000.0)]], ["m"])
    with pytest.raises(ValueError, match="param_energy"):
        join_study([sets[(800.0, 12000.0)], sets[(840.0, 18000.0)]], ["k"])
    with pytest.raises(ValueError, match="do not fill the grid"):
        join_study(list(sets.values())[:3], ("energy", "k"))
