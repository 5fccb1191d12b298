"""Gait-transition planner: plans verified by direct simulation, margins, infeasibility, noise."""

import math

import numpy as np
import pytest

from slipgait import Params, iterate, step
from slipgait.analyses.planner import GOAL_VY_TOL, Planner
from slipgait.analyses.planner.beam import planner_bytes
from slipgait.memory import MemoryRequestError

W_FIXED = (0.9762897750679743, 0.0)  # the stable walking fixed point at alpha = 70 deg


@pytest.fixture(scope="module")
def planner():
    return Planner()


@pytest.fixture(scope="module")
def w_to_gr(planner):
    return planner.plan(*W_FIXED, to="GR", from_gait="W", max_steps=4)


def test_plan_succeeds_under_direct_simulation(planner, w_to_gr):
    plan = w_to_gr
    assert plan.ok and plan.verified, plan.reason
    assert plan.gaits[-1] == "GR" and plan.steps[-1].landing
    # a transition: steps of W, then of GR only
    first_gr = plan.gaits.index("GR")
    assert set(plan.gaits[first_gr:]) == {"GR"} and set(plan.gaits[:first_gr]) <= {"W"}
    goal = plan.goal
    hold = [goal["alpha"]] * planner.hold_steps
    sim = iterate(plan.gaits + ["GR"] * len(hold), *W_FIXED, plan.alphas + hold)
    assert len(sim) == len(plan.alphas) + len(hold) and all(s.ok for s in sim)
    landed = sim[len(plan.alphas) - 1]
    assert abs(landed.vy) < 1e-9
    assert landed.r == pytest.approx(goal["r"], abs=1e-12)
    assert [s.gait for s in sim] == plan.gaits + ["GR"] * len(hold)
    # the landing point is a fixed point of GR at alpha*
    again = step("GR", goal["r"], 0.0, goal["alpha"])
    assert abs(again.r - goal["r"]) < 1e-8 and abs(again.vy) < 1e-8
    # GR has no self-stable fixed point at 820 J: the plan says so
    assert goal["stable"] is False and goal["spectral_radius"] > 1.0


def test_margins_are_the_distances_to_the_window_ends(planner, w_to_gr):
    x = W_FIXED
    for s in w_to_gr.steps:
        lo, hi = s.window
        assert lo <= s.alpha <= hi
        assert s.margin == pytest.approx(min(s.alpha - lo, hi - s.alpha))
        for a in (lo + 1e-3, s.alpha - 0.9 * s.margin, s.alpha + 0.9 * s.margin, hi - 1e-3):
            assert step(s.gait, *x, a).ok, (s.gait, a)
        for end, outside in ((lo, lo - 1e-3), (hi, hi + 1e-3)):
            if planner.alpha_min < end < planner.alpha_max:
                assert not step(s.gait, *x, outside).ok, (s.gait, outside)
        x = (s.r, s.vy)


def test_plan_to_a_stable_walking_fixed_point(planner):
    plan = planner.plan(0.982, 0.0, to="W", from_gait="GR", max_steps=4)
    assert plan.ok and plan.verified
    assert plan.goal["stable"] is True and plan.goal["spectral_radius"] < 1.0
    assert 68.3 < plan.goal["alpha"] < 71.3  # W's self-stable range at 820 J
    assert plan.goal["hold_steps"] == planner.hold_steps


def test_running_landing_is_the_fixed_point_of_its_own_angle(planner):
    # the running map has rank 1: a step landing on vy = 0 lands on the fixed point of its angle
    plan = planner.plan(0.885, 0.05, to="R", from_gait="R", max_steps=2)
    assert plan.ok
    assert plan.goal["alpha"] == pytest.approx(plan.alphas[-1], abs=1e-6)


def test_infeasible_requests_say_so(planner):
    too_short = planner.plan(*W_FIXED, to="R", from_gait="W", max_steps=1)
    assert not too_short.ok and "at most 1 step" in too_short.reason
    assert too_short.steps == [] and not too_short.verified
    strict = Planner(require_stable=True)
    no_stable = strict.plan(*W_FIXED, to="GR")
    assert not no_stable.ok and "no self-stable fixed point" in no_stable.reason
    d = no_stable.as_dict()
    assert d["ok"] is False and d["steps"] == []


def test_bad_input(planner):
    with pytest.raises(ValueError, match="unknown gait"):
        planner.plan(*W_FIXED, to="X")
    with pytest.raises(ValueError, match="unknown gait"):
        planner.plan(*W_FIXED, to="W", from_gait="walk")
    with pytest.raises(ValueError, match="outside the energy disk"):
        planner.plan(0.7, 0.0, to="W")
    with pytest.raises(ValueError, match="rest length"):
        planner.plan(1.01, 0.0, to="W")
    with pytest.raises(ValueError, match="max_steps"):
        planner.plan(*W_FIXED, to="W", max_steps=0)
    with pytest.raises(ValueError, match="alpha_max"):
        Planner(alpha_max=95.0)
    with pytest.raises(ValueError, match="alpha_step"):
        Planner(alpha_step=0.0)
    with pytest.raises(ValueError, match="too low"):
        Planner(Params(energy=700.0))
    with pytest.raises(ValueError, match="sigma"):
        planner.monte_carlo(*W_FIXED, to="GR", sigma=-1.0, trials=2)


def test_monte_carlo_without_noise_always_succeeds(planner, w_to_gr):
    mc = planner.monte_carlo(
        *W_FIXED, to="GR", sigma=0.0, trials=3, from_gait="W", max_steps=4, plan=w_to_gr
    )
    assert mc.success_rate == 1.0 and mc.outcomes == {"success": 3}
    assert mc.mean_steps == len(w_to_gr.steps)


def test_monte_carlo_with_noise_reaches_the_goal_band(planner):
    plan = planner.plan(0.982, 0.0, to="W", from_gait="GR", max_steps=4)
    mc = planner.monte_carlo(
        0.982, 0.0, to="W", sigma=0.05, trials=4, from_gait="GR", max_steps=4, seed=7, plan=plan
    )
    assert mc.trials == 4 and sum(mc.outcomes.values()) == 4
    assert 0.0 <= mc.success_rate <= 1.0
    assert mc.successes >= 1  # small noise on a stable target: the band is reached
    assert not math.isnan(mc.mean_steps)
    assert planner.in_goal_band("W", plan.goal["r"], 0.5 * GOAL_VY_TOL)
    assert not planner.in_goal_band("W", plan.goal["r"], 2.0 * GOAL_VY_TOL)
    assert not planner.in_goal_band("W", 0.90, 0.0)
    assert np.isfinite(plan.min_margin)


def test_tiny_alpha_step_refused_with_estimate_before_allocating():
    # alpha_step 1e-9 asked for a 261 GiB angle grid, then for far more
    with pytest.raises(MemoryRequestError, match=r"35000000001 angles .*needs ~.*GiB"):
        Planner(alpha_step=1e-9)


def test_planner_bytes_of_the_defaults_is_small():
    assert planner_bytes(141, 401, 30, 20) < 2**27


@pytest.mark.parametrize("seed", [-1, 1.5, "3", None, True])
def test_bad_seed_refused_before_planning(seed, monkeypatch):
    p = Planner()

    def forbidden(*args, **kwargs):
        raise AssertionError("planned before the seed was checked")

    monkeypatch.setattr(p, "plan", forbidden)
    with pytest.raises(ValueError, match="seed must be a non-negative integer"):
        p.monte_carlo(*W_FIXED, to="GR", sigma=0.1, trials=2, seed=seed)
