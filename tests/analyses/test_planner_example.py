"""The planner on the paper's four transitions (rule ``planner``), checked by direct simulation.

The plans are replayed with :func:`slipgait.step` from the start states, step by step, and
must land where they say; the start states must be fixed points of their gaits; the result
must survive the JSON file the workflow writes.
"""

from __future__ import annotations

import inspect
import math

import pytest

from slipgait import Params, step
from slipgait.analyses.planner import GOAL_VY_TOL
from slipgait.analyses.planner import example as ex
from slipgait.data.io import read_json, write_json

#: Fewer noisy trials than the book's ten, to keep the test short; the plans are the same.
TRIALS = 2


@pytest.fixture(scope="module")
def result():
    lines = []
    out = ex.analyse(Params(), trials=TRIALS, log=lines.append)
    out["log"] = lines
    return out


def _same(a, b, where="") -> None:
    """``b`` (read back from JSON) holds ``a``: NaN as null, tuples as lists, floats exact."""
    if isinstance(a, float) and math.isnan(a):
        assert b is None, where
    elif isinstance(a, dict):
        assert isinstance(b, dict) and list(a) == list(b), where
        for key in a:
            _same(a[key], b[key], f"{where}/{key}")
    elif isinstance(a, (list, tuple)):
        assert isinstance(b, list) and len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _same(x, y, f"{where}[{i}]")
    else:
        assert type(a) is type(b) and a == b, (where, a, b)


def test_defaults_are_the_books():
    assert inspect.signature(ex.analyse).parameters["trials"].default == ex.TRIALS == 10
    assert (ex.MAX_STEPS, ex.SIGMA, ex.SEED) == (8, 0.05, 1)
    assert ex.PAIRS == (("R", "GR"), ("GR", "W"), ("W", "GR"), ("W", "R"))
    assert ex.START_ALPHA == {"R": 81.886, "GR": 63.0, "W": 70.0}


def test_json_round_trip(result, tmp_path):
    path = write_json(result, tmp_path / "planner.json")
    _same(result, read_json(path))


def test_settings_and_noise_are_recorded(result):
    s = result["planner"]
    assert (s["alpha_min"], s["alpha_max"], s["alpha_step"]) == (55.0, 90.0, 0.25)
    assert (s["beam_width"], s["hold_steps"], s["n_cells"]) == (20, 25, 30)
    assert s["goal_vy_tol"] == GOAL_VY_TOL and s["max_steps"] == ex.MAX_STEPS
    assert (result["sigma"], result["trials"], result["seed"]) == (ex.SIGMA, TRIALS, ex.SEED)
    assert [tuple(p) for p in result["pairs"]] == list(ex.PAIRS)


def test_start_states_are_fixed_points_of_their_gaits(result):
    # every start gait has a fixed point at 820 J, so every transition is planned
    assert set(result["starts"]) == set(ex.START_ALPHA)
    assert [(t["from"], t["to"]) for t in result["transitions"]] == list(ex.PAIRS)
    for gait, s in result["starts"].items():
        assert s["alpha"] == ex.START_ALPHA[gait] and s["vy"] == 0.0
        again = step(gait, s["r"], 0.0, s["alpha"])
        assert again.ok and again.gait == gait
        assert again.r == pytest.approx(s["r"], abs=1e-8) and abs(again.vy) < 1e-8
    # the walking fixed point at 70 deg is self-stable, the running one at 81.886 deg not
    assert result["starts"]["W"]["stable"] is True
    assert result["starts"]["R"]["stable"] is False


def test_plans_chain_from_their_start(result):
    for t in result["transitions"]:
        plan, start = t["plan"], result["starts"][t["from"]]
        assert plan["ok"] and plan["verified"], (t["from"], t["to"], plan["reason"])
        assert plan["start"] == {"r": start["r"], "vy": start["vy"]}
        x = (start["r"], start["vy"])
        for s in plan["steps"]:
            assert (s["r_before"], s["vy_before"]) == x
            x = (s["r"], s["vy"])
        assert plan["gaits"] == [s["gait"] for s in plan["steps"]]
        assert plan["alphas"] == [s["alpha"] for s in plan["steps"]]
        assert plan["min_margin"] == min(s["margin"] for s in plan["steps"])
        assert len(plan["steps"]) <= ex.MAX_STEPS
        # a transition: steps of the start gait, then of the target gait only
        gaits = plan["gaits"]
        k = gaits.index(t["to"]) if t["from"] != t["to"] else 0
        assert set(gaits[:k]) <= {t["from"]} and set(gaits[k:]) == {t["to"]}


def test_plans_replayed_by_direct_simulation_land_where_they_say(result):
    for t in result["transitions"]:
        plan, start = t["plan"], result["starts"][t["from"]]
        r, vy = start["r"], start["vy"]
        for s in plan["steps"]:
            sim = step(s["gait"], r, vy, s["alpha"])
            assert sim.ok and sim.gait == s["gait"], (t["from"], t["to"], s)
            assert sim.r == pytest.approx(s["r"], abs=1e-9)
            assert sim.vy == pytest.approx(s["vy"], abs=1e-9)
            lo, hi = s["window"]
            assert lo <= s["alpha"] <= hi
            r, vy = sim.r, sim.vy
        assert plan["steps"][-1]["landing"] and abs(vy) < GOAL_VY_TOL
        goal = plan["goal"]
        assert goal["gait"] == t["to"] and goal["r"] == pytest.approx(r, abs=1e-12)
        # the landing point is a fixed point of the target gait at alpha*: one step there
        # returns to it; hold_steps steps at alpha* all succeed (on an unstable fixed point
        # the tiny landing error grows by the spectral radius each step, so only the first
        # is compared)
        assert goal["hold_steps"] == result["planner"]["hold_steps"]
        for k in range(goal["hold_steps"]):
            sim = step(t["to"], r, vy, goal["alpha"])
            assert sim.ok and sim.gait == t["to"], (t["from"], t["to"], k)
            if k == 0:
                assert sim.r == pytest.approx(goal["r"], abs=1e-8) and abs(sim.vy) < 1e-8
            r, vy = sim.r, sim.vy


def test_monte_carlo_counts_add_up(result):
    for t in result["transitions"]:
        mc = t["monte_carlo"]
        assert (mc["sigma"], mc["trials"], mc["seed"]) == (ex.SIGMA, TRIALS, ex.SEED)
        assert sum(mc["outcomes"].values()) == TRIALS
        assert mc["successes"] == mc["outcomes"].get("success", 0)
        assert mc["success_rate"] == mc["successes"] / TRIALS
        assert math.isnan(mc["mean_steps"]) == (mc["successes"] == 0)
    assert len(result["log"]) == len(result["transitions"])


def test_target_sets_hold_the_goals(result):
    params = Params()
    assert list(result["target_r"]) == list(ex.FIGURE_GAITS)
    for gait, radii in result["target_r"].items():
        assert radii and all(math.isfinite(r) and 0.0 < r <= params.r0 for r in radii), gait
    for t in result["transitions"]:
        radii, goal = result["target_r"][t["to"]], t["plan"]["goal"]
        # the goal's r* lies on the target gait's fixed-point curve, between grid fixed points
        assert min(radii) <= goal["r"] <= max(radii)
        # a gait without a stable fixed point is reached on an unstable one
        if t["to"] in result["no_stable"]:
            assert goal["stable"] is False
    # walking has self-stable fixed points at 820 J (the start at 70 deg is one)
    assert "W" not in result["no_stable"]
