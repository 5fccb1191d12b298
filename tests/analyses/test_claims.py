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
from slipgait.analyses.terms import Verdict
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
            "part",
            "statement",
            "criterion",
            "measured",
            "verdict",
            "reason",
            "reproduced",
            "sentence",
        }
        assert isinstance(c["reproduced"], bool) and c["sentence"].endswith(".")
        assert c["verdict"] in {v.value for v in Verdict} and c["reason"]
        assert c["reproduced"] == (c["verdict"] == Verdict.REPRODUCED)
    bad = [c["id"] for c in claims if not c["reproduced"]]
    # R has no cap set here (its basin is not visible), so there is nothing to intersect it
    # with; and without the fixed points the running basin's explanation cannot be judged
    assert bad == ["einf_disjoint", "running_basin_explained"]
    assert all(_by_id(claims)[cid]["verdict"] == Verdict.NOT_TESTABLE for cid in bad)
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
    assert got["einf_disjoint"]["verdict"] == Verdict.NOT_REPRODUCED
    assert got["einf_disjoint"]["measured"]["intersections"]["W&GR"] == int(a.sum())
    assert not got["viability_range"]["reproduced"]
    assert not got["one_step_extended_region"]["reproduced"]
    assert not got["transitions_exist"]["reproduced"]
    assert got["transitions_exist"]["verdict"] == Verdict.NOT_REPRODUCED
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


# --- three-state verdicts, on synthetic data -------------------------------------------------


def _base(setup, **override):
    """Regions where every claim is reproduced (as in the first test), with overrides."""
    params, mesh, rh, rho, maps = setup
    n = rh.size
    a, b, c = rho < 0.3, rh > 0.5, (rh < -0.5) & (rho > 0.6)  # three disjoint patches
    steps = {"R": np.where(c, CAP, np.where(rh > 0, 12, 8)), "W": np.where(a, CAP, 15)}
    steps["GR"] = np.where(b, CAP, 15)
    steps.update(override.pop("steps", {}))
    viability = {g: 9.5 * steps[g] / CAP for g in GAITS}
    stable = {g: np.full(n, 70.0) for g in GAITS}
    trans = {p: np.where(rho < 0.5, 65.0, np.nan) for p in PAIRS}
    trans.update(override.pop("trans", {}))
    regions = _regions(mesh, steps, viability, stable, trans)
    for key, value in override.pop("check", {}).items():
        regions["transition_alpha"].attrs[f"direct_check_{key}"] = np.asarray(value)
    if "cap" in override:
        regions.attrs["max_steps"] = override.pop("cap")
    assert not override
    return maps, regions, params, mesh


def _fixed_points(stable_r: bool) -> xr.Dataset:
    """A continuation with one R branch, stable at one angle or nowhere."""
    alphas = np.linspace(55.0, 90.0, 5)
    stable = np.zeros((3, 1, alphas.size), dtype=np.int8)
    if stable_r:
        stable[0, 0, 3] = 1
    return xr.Dataset(
        {
            "stable": (("gait", "branch", "alpha"), stable),
            "n_fixed_points": (("gait", "alpha"), np.ones((3, alphas.size), dtype=np.int16)),
        },
        coords={"gait": list(GAITS), "alpha": alphas},
        attrs={
            "self_stable_ranges_R": json.dumps([[80.0, 81.0]] if stable_r else []),
            "min_spectral_radius_R": 0.9 if stable_r else 2.06,
            "min_spectral_radius_alpha_R": 81.0 if stable_r else 89.8,
        },
    )


def _orbits(n_stable_r: int) -> dict:
    kinds = {"symmetric": 3, "asymmetric": 1, "period-2": 1}
    summary = {
        g: {
            "n_orbits": 5,
            "n_orbits_by_kind": kinds,
            "n_stable": n_stable_r if g == "R" else 1,
            "min_spectral_radius": 0.8 if n_stable_r else 1.7,
            "min_spectral_radius_alpha": 85.0,
        }
        for g in GAITS
    }
    return {"n_alpha": 8, "d_alpha_deg": 5.0, "settings": {"periods": [1, 2]},
            "summary": summary, "orbits": []}  # fmt: skip


def _verdict(claims, cid):
    return _by_id(claims)[cid]["verdict"]


def test_running_basin_explanation_takes_three_states(setup):
    maps, regions, params, mesh = _base(setup)
    got = evaluate_claims(maps, regions, params, mesh)
    assert _verdict(got, "running_basin_explained") == Verdict.NOT_TESTABLE
    # refuted: no stable R orbit in the continuation nor in the 2-D search
    got = _by_id(evaluate_claims(maps, regions, params, mesh, _fixed_points(False), _orbits(0)))
    e = got["running_basin_explained"]
    assert e["verdict"] == Verdict.NOT_REPRODUCED and e["part"] == "explanation"
    assert e["measured"]["search"]["n_stable_R"] == 0
    assert e["measured"]["continuation"]["min_spectral_radius_R"] == pytest.approx(2.06)
    assert "1.7" in e["reason"] and "no finer angle grid" in e["sentence"]
    # either source of a stable R orbit supports the explanation
    for fp, orb in ((_fixed_points(True), _orbits(0)), (_fixed_points(False), _orbits(2))):
        got = evaluate_claims(maps, regions, params, mesh, fp, orb)
        assert _verdict(got, "running_basin_explained") == Verdict.REPRODUCED
    # the continuation alone is evidence too (symmetric fixed points only, said so)
    got = _by_id(evaluate_claims(maps, regions, params, mesh, _fixed_points(False)))
    assert got["running_basin_explained"]["verdict"] == Verdict.NOT_REPRODUCED
    assert "were not searched" in got["running_basin_explained"]["sentence"]


def test_running_basin_observation_takes_three_states(setup):
    maps, regions, params, mesh = _base(setup)  # R reaches the cap on patch c
    obs = _by_id(evaluate_claims(maps, regions, params, mesh))["running_basin_invisible"]
    assert obs["verdict"] == Verdict.NOT_REPRODUCED and obs["part"] == "observation"
    assert obs["measured"]["n_at_cap_R"] > 0
    n = regions.sizes["point"]
    maps, regions, params, mesh = _base(setup, steps={"R": np.full(n, 7)})
    got = evaluate_claims(maps, regions, params, mesh)
    assert _verdict(got, "running_basin_invisible") == Verdict.REPRODUCED
    # at a cap below the paper's, reaching it says nothing about 25 steps
    maps, regions, params, mesh = _base(setup, steps={"R": np.full(n, 3)}, cap=3)
    got = evaluate_claims(maps, regions, params, mesh)
    assert _verdict(got, "running_basin_invisible") == Verdict.NOT_TESTABLE


def test_einf_disjoint_is_not_testable_with_an_empty_cap_set(setup):
    maps, regions, params, mesh = _base(setup)  # three non-empty, disjoint cap sets
    got = _by_id(evaluate_claims(maps, regions, params, mesh))
    assert got["einf_disjoint"]["verdict"] == Verdict.REPRODUCED
    n = regions.sizes["point"]
    # R and GR never reach the cap (as at 820 J): nothing to intersect
    maps, regions, params, mesh = _base(setup, steps={"R": np.full(n, 5), "GR": np.full(n, 2)})
    e = _by_id(evaluate_claims(maps, regions, params, mesh))["einf_disjoint"]
    assert e["verdict"] == Verdict.NOT_TESTABLE and not e["reproduced"]
    assert "R, GR" in e["reason"] and "0 of 3" in e["reason"]
    # an intersection is a refutation even where another set is empty
    w = np.asarray(regions["steps"].sel(gait="W").values)
    maps, regions, params, mesh = _base(setup, steps={"R": np.full(n, 5), "GR": w.copy()})
    got = evaluate_claims(maps, regions, params, mesh)
    assert _verdict(got, "einf_disjoint") == Verdict.NOT_REPRODUCED


def test_transitions_count_only_where_direct_simulation_confirms(setup):
    maps, regions, params, mesh = _base(setup, check={"confirmed": [12, 98, 98, 100],
                                                      "sampled": [18, 100, 100, 100]})  # fmt: skip
    t = _by_id(evaluate_claims(maps, regions, params, mesh))["transitions_exist"]
    assert t["verdict"] == Verdict.REPRODUCED
    assert t["measured"]["confirmed_fraction"]["R->GR"] == pytest.approx(12 / 18)
    n_start = t["measured"]["n_start_points"]["R->GR"]
    assert t["measured"]["n_start_points_confirmed_estimate"]["R->GR"] == pytest.approx(
        n_start * 12 / 18
    )
    assert "12/18 confirmed" in t["reason"]
    # a pair none of whose sampled transitions is confirmed does not exist
    maps, regions, params, mesh = _base(setup, check={"confirmed": [0, 98, 98, 100]})
    t = _by_id(evaluate_claims(maps, regions, params, mesh))["transitions_exist"]
    assert t["verdict"] == Verdict.NOT_REPRODUCED
    assert t["measured"]["pair_verdict"]["R->GR"] == Verdict.NOT_REPRODUCED
    # start points, but nothing re-simulated: cannot tell
    maps, regions, params, mesh = _base(setup, check={"sampled": [0, 100, 100, 100],
                                                      "confirmed": [0, 98, 98, 100]})  # fmt: skip
    t = _by_id(evaluate_claims(maps, regions, params, mesh))["transitions_exist"]
    assert t["verdict"] == Verdict.NOT_TESTABLE
    del regions["transition_alpha"].attrs["direct_check_sampled"]
    t = _by_id(evaluate_claims(maps, regions, params, mesh))["transitions_exist"]
    assert t["verdict"] == Verdict.NOT_TESTABLE and t["measured"]["direct_check"] == {}


def test_cap_claims_are_not_testable_below_the_papers_cap(setup):
    n = setup[1].sizes["point"]
    maps, regions, params, mesh = _base(setup, steps={g: np.full(n, 3) for g in GAITS}, cap=3)
    got = _by_id(evaluate_claims(maps, regions, params, mesh))
    for cid in ("plateau_W_GR", "einf_disjoint", "viability_encloses_einf"):
        assert got[cid]["verdict"] == Verdict.NOT_TESTABLE, cid
        assert "max_steps = 3" in got[cid]["reason"], cid


def test_claims_without_data_are_not_testable(setup):
    n = setup[1].sizes["point"]
    zero = {g: np.zeros(n, dtype=int) for g in GAITS}
    maps, regions, params, mesh = _base(setup, steps=zero)
    regions["viability"][:] = np.nan
    got = _by_id(evaluate_claims(maps, regions, params, mesh))
    for cid in ("running_mean_steps", "running_hardest", "viability_range",
                "stability_implies_viability", "viability_encloses_einf"):  # fmt: skip
        assert got[cid]["verdict"] == Verdict.NOT_TESTABLE, cid
        assert got[cid]["reason"], cid


def test_claims_reject_incomplete_evidence(setup):
    maps, regions, params, mesh = _base(setup)
    with pytest.raises(ValueError, match="stable"):
        evaluate_claims(maps, regions, params, mesh, _fixed_points(False).drop_vars("stable"))
    with pytest.raises(ValueError, match="summary"):
        evaluate_claims(maps, regions, params, mesh, None, {"orbits": [], "n_alpha": 1})
