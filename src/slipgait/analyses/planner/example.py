"""The planner on the paper's four transitions, as the book shows it (rule ``planner``).

From a fixed point of the start gait, :meth:`Planner.plan` searches each of the paper's
transitions R -> GR, GR -> W, W -> GR and W -> R, and :meth:`Planner.monte_carlo` executes
each plan with angle noise and feedback re-planning. :func:`analyse` returns everything the
book's planner chapter reads, JSON-ready.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from slipgait.analyses.fixed_points import find_fixed_points
from slipgait.analyses.planner.beam import Planner
from slipgait.analyses.planner.constants import GOAL_VY_TOL
from slipgait.params import Params, Tolerances

__all__ = ["MAX_STEPS", "PAIRS", "SEED", "SIGMA", "START_ALPHA", "TRIALS", "analyse"]

#: Most steps of a plan before its goal [-] (a noisy trial may take twice as many).
MAX_STEPS = 8
#: Standard deviation of the angle noise of the Monte Carlo [degree].
SIGMA = 0.05
#: Noisy trials per transition [-].
TRIALS = 10
#: Seed of the noise generator.
SEED = 1
#: The paper's four transitions, (start gait, target gait).
PAIRS = (("R", "GR"), ("GR", "W"), ("W", "GR"), ("W", "R"))
#: Angle [degree] of the start gait's fixed point each transition starts on: R at the paper's
#: first angle of its transition example, GR at 63 degree, W at 70 degree.
START_ALPHA = {"R": 81.886, "GR": 63.0, "W": 70.0}
#: The gaits whose target sets the book's figure draws, in its order.
FIGURE_GAITS = ("R", "W", "GR")


def _starts(params: Params, tol: Tolerances | None) -> dict[str, dict]:
    """The first (smallest-r) symmetric fixed point of each start gait at its START_ALPHA."""
    starts = {}
    for gait, alpha in START_ALPHA.items():
        fps = find_fixed_points(gait, alpha, params, tol)
        if fps:
            fp = fps[0]
            starts[gait] = {"r": float(fp.r), "vy": 0.0, "alpha": alpha, "stable": bool(fp.stable)}
    return starts


def _settings(planner: Planner) -> dict:
    """The planner's settings the book names."""
    return {
        "alpha_step": planner.alpha_step,
        "alpha_min": planner.alpha_min,
        "alpha_max": planner.alpha_max,
        "beam_width": planner.beam_width,
        "hold_steps": planner.hold_steps,
        "n_cells": planner.n_cells,
        "goal_vy_tol": GOAL_VY_TOL,
        "max_steps": MAX_STEPS,
    }


def analyse(
    params: Params | None = None,
    tol: Tolerances | None = None,
    trials: int = TRIALS,
    log: Callable[[str], None] | None = None,
) -> dict:
    """Plans and noisy executions of the paper's four transitions.

    Parameters
    ----------
    params : Params, optional
        Model parameters and energy (default: paper Table I at 820 J).
    tol : Tolerances, optional
        Integrator tolerances of the planner and the fixed-point search (default
        :class:`Tolerances`).
    trials : int, optional
        Noisy trials per transition [-] (the book's :data:`TRIALS`; fewer for a quick test).
    log : callable, optional
        Called with one line of text per transition.

    Returns
    -------
    dict
        - ``planner``: its settings ``alpha_step``, ``alpha_min``, ``alpha_max`` [degree],
          ``beam_width``, ``hold_steps``, ``n_cells``, ``goal_vy_tol`` [m/s], ``max_steps``;
        - ``sigma`` [degree], ``trials``, ``seed``, ``pairs`` (:data:`PAIRS`) and
          ``start_alpha`` [degree] (:data:`START_ALPHA`);
        - ``starts``: per start gait with a fixed point, ``r`` [m], ``vy`` [m/s], ``alpha``
          [degree] and ``stable``;
        - ``transitions``: per pair of :data:`PAIRS` whose start gait has a fixed point, in
          that order, ``from``, ``to``, ``plan`` (:meth:`Plan.as_dict`) and ``monte_carlo``
          (:meth:`MonteCarloResult.as_dict`);
        - ``no_stable``: the gaits without a stable fixed point on the planner's grid;
        - ``target_r``: per gait, the finite fixed-point radii of its target set over all
          grid angles [m].
    """
    params = params or Params()
    planner = Planner(params, tol)
    starts = _starts(params, tol)
    transitions = []
    for start_gait, target in PAIRS:
        if start_gait not in starts:
            continue
        r, vy = starts[start_gait]["r"], starts[start_gait]["vy"]
        plan = planner.plan(r, vy, target, start_gait, MAX_STEPS)
        mc = planner.monte_carlo(
            r, vy, target, SIGMA, trials, start_gait, MAX_STEPS, seed=SEED, plan=plan
        )
        if log is not None:
            log(
                f"{start_gait} -> {target}: "
                + (f"{len(plan.steps)} steps" if plan.ok else f"no plan ({plan.reason})")
                + f", {mc.successes}/{mc.trials} noisy trials succeed"
            )
        transitions.append(
            {"from": start_gait, "to": target, "plan": plan.as_dict(), "monte_carlo": mc.as_dict()}
        )
    target_r = {}
    for gait in FIGURE_GAITS:
        r_all = planner.target_set(gait).r
        target_r[gait] = r_all[np.isfinite(r_all)].tolist()
    return {
        "planner": _settings(planner),
        "sigma": SIGMA,
        "trials": int(trials),
        "seed": SEED,
        "pairs": [list(pair) for pair in PAIRS],
        "start_alpha": dict(START_ALPHA),
        "starts": starts,
        "transitions": transitions,
        "no_stable": [g for g in FIGURE_GAITS if not planner.target_set(g).has_stable],
        "target_r": target_r,
    }
