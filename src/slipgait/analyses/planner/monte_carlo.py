"""Monte Carlo of a plan: angle noise and feedback re-planning (see the package notes)."""

from __future__ import annotations

import math
import numbers
from typing import TYPE_CHECKING

import numpy as np

from slipgait.analyses.planner.constants import GOAL_VY_TOL
from slipgait.analyses.planner.results import MonteCarloResult, Plan
from slipgait.maps import step
from slipgait.params import check_gait

if TYPE_CHECKING:  # the planner calls these functions with itself
    from slipgait.analyses.planner.beam import Planner

__all__ = ["in_goal_band", "monte_carlo"]


def in_goal_band(planner: Planner, to: str, r: float, vy: float) -> bool:
    """Whether (r, vy) is in the goal band: |vy| < GOAL_VY_TOL at a fixed-point r of ``to``.

    With ``require_stable`` only the stable part of the fixed-point curve counts.
    """
    if abs(vy) >= GOAL_VY_TOL:
        return False
    return bool(planner.target_set(to).contains(r, planner.require_stable)[0])


def monte_carlo(
    planner: Planner,
    r: float,
    vy: float,
    to: str,
    sigma: float,
    trials: int,
    from_gait: str | None = None,
    max_steps: int = 6,
    seed: int = 0,
    plan: Plan | None = None,
) -> MonteCarloResult:
    """Success rate of the plan executed with angle noise and feedback re-planning.

    Parameters
    ----------
    r, vy : float
        Start on S [m, m/s].
    to : {"R", "W", "GR"}
        Target gait.
    sigma : float
        Standard deviation of the angle noise [degree], >= 0.
    trials : int
        Number of trials [-].
    from_gait : str, optional
        As for :meth:`plan`.
    max_steps : int, optional
        As for :meth:`plan`; a trial may take up to ``2 * max_steps`` steps.
    seed : int, optional
        Seed of the noise generator, a non-negative integer (checked before planning).
    plan : Plan, optional
        The nominal plan from (r, vy) (computed if not given).

    Returns
    -------
    MonteCarloResult

    Raises
    ------
    ValueError
        On a negative sigma, a bad trial count or seed, or as :meth:`plan`.
    """
    sigma = float(sigma)
    if not (math.isfinite(sigma) and sigma >= 0.0):
        raise ValueError(f"noise sigma must be a non-negative number of degrees, got {sigma!r}")
    if int(trials) != trials or trials < 1:
        raise ValueError(f"trials must be a positive integer, got {trials!r}")
    # checked before planning: a bad seed used to fail after the whole plan, in numpy's words
    bad_seed = isinstance(seed, bool) or not isinstance(seed, numbers.Integral)
    if bad_seed or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    to = check_gait(to)
    nominal = plan if plan is not None else planner.plan(r, vy, to, from_gait, max_steps)
    rng = np.random.default_rng(int(seed))
    budget = 2 * int(max_steps)
    outcomes: dict[str, int] = {}
    n_steps = []
    for _ in range(int(trials)):
        end, used = _trial(planner, r, vy, to, from_gait, max_steps, nominal, sigma, rng, budget)
        outcomes[end] = outcomes.get(end, 0) + 1
        if end == "success":
            n_steps.append(used)
    return MonteCarloResult(
        sigma=sigma,
        trials=int(trials),
        successes=outcomes.get("success", 0),
        outcomes=outcomes,
        mean_steps=float(np.mean(n_steps)) if n_steps else math.nan,
        seed=int(seed),
    )


def _trial(planner: Planner, r, vy, to, from_gait, max_steps, nominal, sigma, rng, budget):
    if not nominal.ok:
        return "no_plan", 0
    queue = [(s.gait, s.alpha) for s in nominal.steps]
    x = (r, vy)
    current = from_gait
    used = 0
    while used < budget:
        if not queue:
            left = min(int(max_steps), budget - used)
            p = planner.plan(
                x[0],
                x[1],
                to,
                current,
                left,
                extra_depth=0,
                beam_width=max(1, planner.beam_width // 2),
            )
            if not p.ok:
                return "no_plan", used
            queue = [(s.gait, s.alpha) for s in p.steps]
        g, a = queue.pop(0)
        a_noisy = float(np.clip(a + sigma * rng.standard_normal(), 1e-6, 90.0))
        res = step(g, x[0], x[1], a_noisy, planner.params, planner.tol)
        used += 1
        if not res.ok:
            return res.outcome_name, used
        x = (float(res.r), float(res.vy))
        if g == to:
            current = to if current is not None else None
        if g == to and in_goal_band(planner, to, x[0], x[1]):
            return "success", used
        queue = []  # feedback: re-plan from the state reached
    return "step_budget", used
