"""Tests of the claims check on regions built so that each answer is known."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import slipgait
from slipgait.analyses import terms
from slipgait.analyses.claims import CLAIM_IDS, evaluate_claims
from slipgait.data.io import write_json
from slipgait.mesh import disk_mesh
from slipgait.vocabulary import GAITS, TRANSITION_PAIRS

CAP = 25
PAIRS = [p.label for p in TRANSITION_PAIRS]


def _regions(mesh: xr.Dataset, steps: dict, viability: dict, stable: dict, trans: dict):
    n = mesh.sizes["point"]
    gaits = list(GAITS)
    pairs = PAIRS
    ds = xr.Dataset(
        {
            "steps": (("gait", "point"), np.stack([steps[g] for g in gaits]).astype(np.int16)),
            "steps_interp": (
                ("gait", "point"),
                np.stack([steps[g] for g in gaits]).astype(np.int16),
            ),
            "viability": (("gait", "point"), np.stack([viability[g] for g in gaits])),
            "alpha_to_stable": (("gait", "point"), np.stack([stable[g] for g in gaits])),
            "transition_alpha": (("pair", "point"), np.stack([trans[p] for p in pairs])),
        },
        coords={
            "gait": gaits,
            "pair": pairs,
            "r": ("point", mesh["r"].values),
            "vy": ("point", mesh["vy"].values),
            "r_hat": ("point", mesh["r_hat"].values),
            "vy_hat": ("point", mesh["vy_hat"].values),
        },
        attrs={"max_steps": CAP},
    )
    ds["transition_alpha"].attrs["direct_check_confirmed"] = np.array([1, 2, 3, 4])
    ds["transition_alpha"].attrs["direct_check_sampled"] = np.array([2, 2, 3, 4])
    assert all(v.shape == (n,) for v in steps.values())
    return ds


@pytest.fixture(scope="module")
def setup():
    params = slipgait.Params()
    mesh = disk_mesh(params, 400)
    rh = mesh["r_hat"].values / params.L
    vh = mesh["vy_hat"].values / params.L
    rho = np.hypot(rh, vh)
    maps = xr.Dataset(coords={"alpha": np.linspace(55.0, 90.0, 400)})
    return params, mesh, rh, rho, maps


def _by_id(claims):
    return {c["id"]: c for c in claims}


def test_claims_all_reproduced_by_construction(setup, tmp_path: Path):
    params, mesh, rh, rho, maps = setup
    n = rh.size
    a, b = rho < 0.4, rh > 0.5  # disjoint patches
    steps = {
        "R": np.where(rh > 0, 12, 8),
        "W": np.where(a, CAP, 15),
        "GR": np.where(b, CAP, 15),
    }
    viability = {g: 9.5 * steps[g] / CAP for g in steps}
    stable = {g: np.full(n, 70.0) for g in steps}
    trans = {p: np.where(rho < 0.5, 65.0, np.nan) for p in PAIRS}
    claims = evaluate_claims(maps, _regions(mesh, steps, viability, stable, trans), params, mesh)
    assert [c["id"] for c in claims] == list(CLAIM_IDS)
    for c in claims:
        assert set(c) == {
            "id",
            "section",
            "statement",
            "criterion",
            "measured",
            "reproduced",
            "sentence",
        }
        assert isinstance(c["reproduced"], bool) and c["sentence"].endswith(".")
    bad = [c["id"] for c in claims if not c["reproduced"]]
    assert bad == []
    got = _by_id(claims)
    assert got["running_mean_steps"]["measured"]["mean_steps_R"] == pytest.approx(10.0, abs=0.5)
    assert got["plateau_W_GR"]["measured"]["W"]["n_points_at_cap"] == int(a.sum())
    assert got["transitions_exist"]["measured"]["direct_check"]["R->GR"] == {
        "confirmed": 1,
        "sampled": 2,
    }
    # JSON-ready
    path = write_json(claims, tmp_path / "claims.json")
    assert json.loads(path.read_text())[0]["id"] == "running_mean_steps"


def test_claims_not_reproduced_are_reported_with_numbers(setup):
    params, mesh, rh, rho, maps = setup
    n = rh.size
    a = rho < 0.4
    steps = {
        "R": np.where(rho < 0.8, 4, 0),  # mean 4, not 10
        "W": np.where(a, CAP, 3),
        "GR": np.where(a, CAP, 1),  # same plateau as W: E_inf intersect
    }
    viability = {g: np.where(steps[g] > 0, 20.0 * (1 - rho), np.nan) for g in steps}
    stable = {"R": np.full(n, 80.0), "W": np.full(n, np.nan), "GR": np.full(n, np.nan)}
    trans = {p: np.full(n, np.nan) for p in PAIRS}
    trans["GR->W"][a] = 70.0
    regions = _regions(mesh, steps, viability, stable, trans)
    got = _by_id(evaluate_claims(maps, regions, params, mesh))
    assert not got["running_mean_steps"]["reproduced"]
    assert "4.0" in got["running_mean_steps"]["sentence"]
    assert not got["einf_disjoint"]["reproduced"]
    assert got["einf_disjoint"]["measured"]["intersections"]["W&GR"] == int(a.sum())
    assert not got["viability_range"]["reproduced"]
    assert not got["one_step_extended_region"]["reproduced"]
    assert not got["transitions_exist"]["reproduced"]
    assert got["transitions_exist"]["measured"]["n_start_points"]["R->GR"] == 0
    # R has no cap points, so the running basin is (as in the paper) not visible
    assert got["running_basin_invisible"]["reproduced"]
    # running is not the hardest here: GR takes fewer steps on average outside its plateau
    assert got["running_hardest"]["measured"]["mean_steps_R"] == pytest.approx(4.0)


def test_claims_reject_incomplete_regions(setup):
    params, mesh, rh, rho, maps = setup
    n = rh.size
    z = {g: np.zeros(n) for g in GAITS}
    ds = _regions(mesh, z, z, z, {p: np.zeros(n) for p in PAIRS})
    with pytest.raises(ValueError, match="steps"):
        evaluate_claims(maps, ds.drop_vars("steps"), params, mesh)
    with pytest.raises(ValueError, match="triangles"):
        evaluate_claims(maps, ds, params, mesh.drop_vars("triangles"))
    with pytest.raises(ValueError, match="vertices"):
        evaluate_claims(maps, ds, params, disk_mesh(params, 200))


def test_fractions_of_the_disk_are_area_weighted(setup):
    # the claims measure the disk as the energy study does: terms.disk_fraction on the mesh,
    # not the share of vertices (the boundary circle's vertices are denser than the interior's)
    params, mesh, rh, rho, maps = setup
    n = rh.size
    outer = rho > 0.7
    steps = {"R": np.full(n, 3), "W": np.where(outer, CAP, 3), "GR": np.full(n, 3)}
    viability = {g: np.full(n, 5.0) for g in GAITS}
    stable = {g: np.where(outer, 70.0, np.nan) for g in GAITS}
    trans = {p: np.full(n, 65.0) for p in PAIRS}
    got = _by_id(
        evaluate_claims(maps, _regions(mesh, steps, viability, stable, trans), params, mesh)
    )
    w = terms.vertex_areas(mesh["r_hat"].values, mesh["vy_hat"].values, mesh["triangles"].values)
    area = terms.disk_fraction(outer, w)
    assert abs(area - outer.mean()) > 1e-3  # the two definitions differ on this mesh
    plateau = got["plateau_W_GR"]["measured"]["W"]
    assert plateau["fraction_at_cap"] == pytest.approx(area, rel=1e-12)
    assert plateau["n_points_at_cap"] == int(outer.sum())
    measured = got["one_step_extended_region"]["measured"]
    assert all(measured[f"fraction_{g}"] == pytest.approx(area, rel=1e-12) for g in GAITS)
    assert got["one_step_almost_any_point"]["measured"]["fraction_union_disk"] == pytest.approx(
        area, rel=1e-12
    )
