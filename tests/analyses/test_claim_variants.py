"""Tests of the claims' variants (slipgait.analyses.claims.variants) on synthetic data.

Each variant's evaluation is checked on data built so that its answer is known. The
``paper_numerics`` variant is only a Tolerances (``Tolerances.paper_numerics()``); its sweep
against SciPy ``solve_ivp(method="RK45")`` at the same settings is tested in
tests/test_paper_numerics.py and not repeated here.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

import slipgait
from slipgait.analyses.claims import CLAIM_IDS, evaluate_claims
from slipgait.analyses.claims.common import MEAN_READINGS, mean_steps
from slipgait.analyses.claims.variants import (
    PAPER_FAILURE_RULES,
    VARIANTS,
    ChainCounts,
    chain_counts,
    describe,
    evaluate_resolution,
    evaluate_variant,
    failure_rule_regions,
    headline,
    summary_sentences,
    uncaught,
    variant_names,
)
from slipgait.analyses.terms import Verdict
from slipgait.mesh import disk_mesh
from slipgait.vocabulary import GAITS, TRANSITION_PAIRS, Gait, Outcome

CAP = 25
N_ALPHA = 5
PAIRS = [p.label for p in TRANSITION_PAIRS]
BY_NAME = {v.name: v for v in VARIANTS}


@pytest.fixture(scope="module")
def setup():
    params = slipgait.Params()
    mesh = disk_mesh(params, 200)
    n = mesh.sizes["point"]
    rh = mesh["r_hat"].values / params.L
    steps = {"R": np.where(rh > 0, 4, 0), "W": np.full(n, 12), "GR": np.full(n, 12)}
    interp = {"R": np.where(rh > 0, 10, 0), "W": np.full(n, 12), "GR": np.full(n, 12)}
    regions = xr.Dataset(
        {
            "steps": (("gait", "point"), np.stack([steps[g] for g in GAITS]).astype(np.int16)),
            "steps_interp": (
                ("gait", "point"),
                np.stack([interp[g] for g in GAITS]).astype(np.int16),
            ),
            "viability": (("gait", "point"), np.full((3, n), 3.0)),
            "alpha_to_stable": (("gait", "point"), np.full((3, n), 70.0)),
            "transition_alpha": (("pair", "point"), np.full((4, n), 65.0)),
        },
        coords={
            "gait": list(GAITS),
            "pair": PAIRS,
            **{k: ("point", mesh[k].values) for k in ("r", "vy", "r_hat", "vy_hat")},
        },
        attrs={"max_steps": CAP},
    )
    regions["transition_alpha"].attrs["direct_check_confirmed"] = np.array([1, 1, 1, 1])
    regions["transition_alpha"].attrs["direct_check_sampled"] = np.array([1, 1, 1, 1])
    alphas = np.linspace(60.0, 70.0, N_ALPHA)
    shape = (N_ALPHA, n)
    maps = xr.Dataset(
        {
            "R_r": (("alpha", "point"), np.full(shape, 0.95)),
            "R_vy": (("alpha", "point"), np.zeros(shape)),
            "R_outcome": (("alpha", "point"), np.zeros(shape, dtype=np.int8)),
            "D_r": (("alpha", "point"), np.full(shape, 0.95)),
            "D_vy": (("alpha", "point"), np.zeros(shape)),
            "D_outcome": (("alpha", "point"), np.zeros(shape, dtype=np.int8)),
            "D_gait": (("alpha", "point"), np.full(shape, Gait.W.code, dtype=np.int8)),
        },
        coords={"alpha": alphas},
    )
    return params, mesh, regions, maps


def _chains(regions, n_alpha=N_ALPHA, end=Outcome.MOVED_BACKWARDS):
    """Chains whose best count is the regions' count, every one ended by ``end``."""
    out = {}
    for g in GAITS:
        s = np.asarray(regions["steps"].sel(gait=g).values)
        steps = np.tile(s, (n_alpha, 1)).astype(np.int16)
        steps[1:] = np.minimum(steps[1:], 1)  # one angle gives the best, the others 1 or 0
        code = Gait.parse(g).code
        out[g] = ChainCounts(
            steps=steps,
            end=np.full(steps.shape, int(end), dtype=np.int8),
            end_gait=np.full(steps.shape, code, dtype=np.int8),
        )
    return out


def _same(a, b) -> bool:
    """Equal records, NaN equal to NaN (the JSON text of both)."""
    return json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)


def _by_id(records):
    return {r["id"]: r for r in records}


def test_variants_are_named_documented_switches():
    assert variant_names()[0] == "default"
    assert {"paper_numerics", "interpolated", "paper_failure_rules"} <= set(variant_names())
    assert {"mean_all_vertices", "mean_area_weighted", "mean_over_pairs"} <= set(variant_names())
    for v in VARIANTS[1:]:
        assert v.summary and v.paper, v.name  # every variant quotes the sentence it reads
        assert v.mean_reading in MEAN_READINGS
    assert set(describe()) == set(variant_names())
    # the numerics variant is a Tolerances, with the config's time limit
    base = slipgait.Tolerances(t_max=3.0)
    tol = BY_NAME["paper_numerics"].make_tolerances(base)
    assert tol.is_paper_numerics and tol.t_max == 3.0
    assert BY_NAME["interpolated"].make_tolerances(base) is None


def test_mean_readings_on_known_counts():
    steps = np.array([0, 0, 2, 4])
    weights = np.array([1.0, 1.0, 3.0, 1.0])
    per_alpha = np.array([[0, 0, 2, 4], [0, 1, 1, 0]])
    assert mean_steps(steps) == 3.0
    assert mean_steps(steps, "all") == 1.5
    assert mean_steps(steps, "reached_area", weights) == pytest.approx((2 * 3 + 4) / 4)
    assert mean_steps(steps, "pairs", per_alpha=per_alpha) == pytest.approx(8 / 4)
    assert np.isnan(mean_steps(np.zeros(3, dtype=int)))
    with pytest.raises(ValueError, match="per_alpha"):
        mean_steps(steps, "pairs")
    with pytest.raises(ValueError, match="mean reading"):
        mean_steps(steps, "median")


def test_default_variant_is_the_claims(setup):
    params, mesh, regions, maps = setup
    records, extra = evaluate_variant(BY_NAME["default"], maps, regions, params, mesh)
    assert _same(records, evaluate_claims(maps, regions, params, mesh)) and extra == {}
    assert [r["id"] for r in records] == list(CLAIM_IDS)
    assert all(isinstance(headline(r), str) for r in records)


def test_interpolated_reads_steps_interp(setup):
    params, mesh, regions, maps = setup
    base = _by_id(evaluate_claims(maps, regions, params, mesh))["running_mean_steps"]
    recs, _ = evaluate_variant(BY_NAME["interpolated"], maps, regions, params, mesh)
    got = _by_id(recs)["running_mean_steps"]
    assert base["measured"]["mean_steps_R"] == 4.0 and base["verdict"] == Verdict.NOT_REPRODUCED
    assert got["measured"]["mean_steps_R"] == 10.0 and got["verdict"] == Verdict.REPRODUCED


def test_mean_readings_change_the_mean_claims_only(setup):
    params, mesh, regions, maps = setup
    base = _by_id(evaluate_claims(maps, regions, params, mesh))
    chains = _chains(regions)
    share = float(np.mean(regions["steps"].sel(gait="R").values > 0))
    expect = {
        "mean_all_vertices": 4.0 * share,
        "mean_area_weighted": 4.0,
        # per vertex with R steps: one angle with 4, four with 1
        "mean_over_pairs": (4 + 4 * 1) / 5,
    }
    for name, mean in expect.items():
        recs = _by_id(
            evaluate_variant(BY_NAME[name], maps, regions, params, mesh, chains=chains)[0]
        )
        assert recs["running_mean_steps"]["measured"]["mean_steps_R"] == pytest.approx(mean)
        assert "variant reading" in recs["running_mean_steps"]["criterion"]
        assert "variant reading" in recs["running_hardest"]["criterion"]
        for cid in ("viability_range", "transitions_exist", "plateau_W_GR"):
            assert _same(recs[cid], base[cid])  # no other claim reads the mean
    with pytest.raises(ValueError, match="chains"):
        evaluate_variant(BY_NAME["mean_over_pairs"], maps, regions, params, mesh)


def test_failure_rules_map_every_failure():
    failures = [o for o in Outcome if o is not Outcome.SUCCESS]
    assert set(PAPER_FAILURE_RULES) == set(failures)
    states = {o: s for o, (s, _) in PAPER_FAILURE_RULES.items()}
    assert states[Outcome.FELL] == states[Outcome.MOVED_BACKWARDS] == "caught"
    assert states[Outcome.LIFTOFF_BEFORE_SECTION] == "uncaught"
    assert states[Outcome.FRONT_LIFTOFF_IN_DOUBLE_STANCE] == "uncaught"
    codes = np.array(
        [Outcome.FELL, Outcome.LIFTOFF_BEFORE_SECTION, Outcome.SECTION_IN_DOUBLE_STANCE]
    )
    assert uncaught(codes).tolist() == [False, True, True]
    # a double-support failure belongs to the gait of its touchdown label
    labels = np.array([Gait.W.code, Gait.W.code, Gait.GR.code])
    assert uncaught(codes, labels, "W").tolist() == [False, True, False]
    assert uncaught(codes, labels, "GR").tolist() == [False, False, True]


def test_failure_rule_bound_raises_counts_and_windows(setup):
    params, mesh, regions, maps = setup
    n = mesh.sizes["point"]
    chains = _chains(regions)
    # one R chain ends by liftoff before the section: the paper would have gone on
    chains["R"].end[2, 7] = Outcome.LIFTOFF_BEFORE_SECTION
    # the first step at angle 0 fails by that outcome on every point; the others succeed
    outcome = np.zeros((N_ALPHA, n), dtype=np.int8)
    outcome[0] = Outcome.LIFTOFF_BEFORE_SECTION
    m = maps.assign(R_outcome=(("alpha", "point"), outcome))
    new, shares = failure_rule_regions(regions, m, chains)
    steps = new["steps"].sel(gait="R").values
    assert steps[7] == CAP and shares["R"]["n_points_raised"] == 1
    assert np.array_equal(np.delete(steps, 7), np.delete(regions["steps"].sel(gait="R").values, 7))
    # with the uncaught first step counted, the window spans every angle
    assert new["viability"].sel(gait="R").values == pytest.approx(10.0)
    assert shares["R"]["share_first_steps_uncaught"] == pytest.approx(1 / N_ALPHA)
    recs = _by_id(
        evaluate_variant(BY_NAME["paper_failure_rules"], m, regions, params, mesh, chains=chains)[0]
    )
    assert recs["running_basin_invisible"]["measured"]["n_at_cap_R"] == 1
    # the smallest change: that step counts once more, the chain stops there
    v = int(np.argmax(regions["steps"].sel(gait="R").values == 4))
    chains = _chains(regions)
    chains["R"].end[0, v] = Outcome.LIFTOFF_BEFORE_SECTION  # the angle of the best count, 4
    one_more, _ = failure_rule_regions(regions, m, chains, "paper_one_more")
    assert one_more["steps"].sel(gait="R").values[v] == 5
    with pytest.raises(ValueError, match="mode"):
        failure_rule_regions(regions, m, chains, "ours")


def test_chain_counts_match_direct_simulation():
    params, tol = slipgait.Params(), slipgait.Tolerances()
    mesh = disk_mesh(params, 60)
    alphas = np.array([66.0, 68.0, 70.0])
    out = slipgait.sweep(mesh["r"].values, mesh["vy"].values, alphas, params=params, tol=tol)
    maps = xr.Dataset(
        {k: (("alpha", "point"), v) for k, v in out.items()},
        coords={
            "alpha": alphas,
            "r": ("point", mesh["r"].values),
            "vy": ("point", mesh["vy"].values),
        },
    )
    for g in GAITS:
        c = chain_counts(maps, g, params, tol, 4, threads=1)
        direct = slipgait.constant_alpha_steps(
            g, mesh["r"].values, mesh["vy"].values, alphas, 4, params, tol
        )
        assert np.array_equal(c.steps, direct), g
        ended = c.steps < 4
        assert np.all(c.end[ended] != Outcome.SUCCESS) and np.all(c.end[~ended] == Outcome.SUCCESS)


def test_evaluate_resolution_marks_what_was_not_computed(setup):
    params, mesh, regions, maps = setup
    tol = slipgait.Tolerances()
    res, _ = evaluate_resolution(maps, regions, params, mesh, tol, with_chains=False)
    assert res["paper_numerics"] is None and res["mean_over_pairs"] is None
    assert res["paper_failure_rules"] is None and res["paper_failure_rules_one_more"] is None
    assert set(res["interpolated"]) == set(CLAIM_IDS)
    rec = res["interpolated"]["running_mean_steps"]
    assert set(rec) == {"measured", "verdict", "reason", "headline"}
    # a numerics variant given its own maps and regions reads them in the claims' reading
    res2, _ = evaluate_resolution(
        maps, regions, params, mesh, tol, numerics={"paper_numerics": (maps, regions)},
        with_chains=False,
    )  # fmt: skip
    assert _same(res2["paper_numerics"], res2["default"])


def test_summary_sentences_name_the_variant_or_none():
    def rec(verdict):
        return {"verdict": verdict}

    nr, ok = Verdict.NOT_REPRODUCED.value, Verdict.REPRODUCED.value
    results = {
        name: {cid: {"default": rec(nr), "coarse": rec(nr)} for cid in CLAIM_IDS}
        for name in variant_names()
    }
    results["default"]["viability_range"]["default"] = rec(ok)
    results["interpolated"]["running_mean_steps"]["coarse"] = rec(ok)
    results["paper_failure_rules"]["running_hardest"]["default"] = rec(ok)
    results["paper_failure_rules_one_more"]["running_hardest"]["coarse"] = rec(ok)
    results["paper_numerics"]["plateau_W_GR"]["default"] = None  # not computed there
    out = summary_sentences(results)
    assert "viability_range" not in out and set(out) == set(CLAIM_IDS) - {"viability_range"}
    assert out["running_mean_steps"].endswith("reproduced under interpolated (coarse).")
    assert "paper_failure_rules (default, an upper bound)" in out["running_hardest"]
    assert "paper_failure_rules_one_more (coarse, the smallest change)" in out["running_hardest"]
    assert out["plateau_W_GR"].endswith("not reproduced under any variant tried.")
