"""Direct analyses of the printed sequence: where it is blocked, and which angle unblocks it."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from slipgait.analyses.transition_example.branches import (
    Branches,
    advance,
    completed,
    direct_branches,
)
from slipgait.analyses.transition_example.steps import direct_step_fn
from slipgait.params import Params, Tolerances, check_alpha_deg

__all__ = ["find_obstruction", "scan_step_angle", "window_check"]


def window_check(
    alphas_deg: Sequence[float],
    first_step: int,
    r: NDArray,
    vy: NDArray,
    params: Params,
    tol: Tolerances,
) -> dict[str, Any]:
    """Which start points survive a window of consecutive steps, with any gaits, by simulation.

    Parameters
    ----------
    alphas_deg : sequence of float
        Angles of the window's steps [degree].
    first_step : int
        Number of the window's first step in the whole sequence [-].
    r, vy : numpy.ndarray
        Start points on S [m, m/s] (e.g. the vertices of a fine mesh).
    params, tol : Params, Tolerances
        Model and integrator.

    Returns
    -------
    dict
        ``steps`` (numbers), ``alphas``, ``start_points``, ``survivors`` after each step
        (branches with any gait assignment and any number of transitions).
    """
    b = direct_branches(alphas_deg, r, vy, direct_step_fn(params, tol), None, first_step=first_step)
    return {
        "steps": list(range(first_step, first_step + len(alphas_deg))),
        "alphas": [float(a) for a in alphas_deg],
        "start_points": int(np.asarray(r).size),
        "survivors": [int(s) for s in b.survivors],
    }


def find_obstruction(
    alphas_deg: Sequence[float],
    r: NDArray,
    vy: NDArray,
    params: Params,
    tol: Tolerances,
    n_transitions: int,
) -> dict[str, Any]:
    """First step that no start point passes, and the shortest window ending there that fails.

    Parameters
    ----------
    alphas_deg : sequence of float
        The sequence [degree].
    r, vy : numpy.ndarray
        Start points on S [m, m/s].
    params, tol : Params, Tolerances
        Model and integrator.
    n_transitions : int
        Transition limit of the forward pass [-].

    Returns
    -------
    dict
        ``forward_survivors`` (branches alive after each step from the start points, at most
        ``n_transitions`` transitions), ``first_dead_step`` (None if some branch completes) and
        ``window`` (:func:`window_check` of the shortest window, any gaits, any transitions,
        that ends at the first dead step and has no survivor; None if none).
    """
    fn = direct_step_fn(params, tol)
    fwd = direct_branches(alphas_deg, r, vy, fn, n_transitions)
    surv = [int(s) for s in fwd.survivors]
    dead = next((k + 1 for k, s in enumerate(surv) if s == 0), None)
    window = None
    if dead is not None:
        for first in range(dead, 0, -1):
            w = window_check(alphas_deg[first - 1 : dead], first, r, vy, params, tol)
            if w["survivors"][-1] == 0:
                window = w
                break
    return {
        "start_points": int(np.asarray(r).size),
        "forward_survivors": surv,
        "first_dead_step": dead,
        "window": window,
    }


def scan_step_angle(
    alphas_deg: Sequence[float],
    step: int,
    candidates: NDArray,
    prefix: Branches,
    params: Params,
    tol: Tolerances,
    n_transitions: int,
) -> dict[str, Any]:
    """Replace the angle of one step by each candidate and find which complete, by simulation.

    Parameters
    ----------
    alphas_deg : sequence of float
        The sequence [degree].
    step : int
        Number (1-based) of the step whose angle is replaced [-].
    candidates : numpy.ndarray
        Candidate angles [degree].
    prefix : Branches
        Branches that took steps 1 .. step - 1 of the sequence by direct simulation, states
        recorded (e.g. the completions of a :func:`~.refine.refine_search` of the prefix).
    params, tol : Params, Tolerances
        Model and integrator.
    n_transitions : int
        Transitions required at the end [-].

    Returns
    -------
    dict
        ``feasible_alphas`` (candidates completed by at least one prefix branch) and
        ``completions`` (count per feasible angle), JSON-ready, and ``branches``: the
        completing :class:`~.branches.Branches` (``extra["alpha"]`` holds the angle; not JSON).
    """
    n = len(alphas_deg)
    if not 1 <= step <= n:
        raise ValueError(f"step must be in 1..{n}, got {step}")
    if prefix.gaits.shape[1] != step - 1:
        raise ValueError(f"prefix branches took {prefix.gaits.shape[1]} steps, expected {step - 1}")
    cand = np.asarray([check_alpha_deg(a) for a in np.atleast_1d(candidates)], dtype=np.float64)
    fn = direct_step_fn(params, tol)
    reps = np.repeat(np.arange(prefix.size), cand.size)
    b = prefix.select(reps)
    b.extra["alpha"] = np.tile(cand, prefix.size)
    b = advance(b, fn, step, b.extra["alpha"], n_transitions)
    for j in range(step, n):
        if b.size == 0:
            break
        b = advance(b, fn, j + 1, float(alphas_deg[j]), n_transitions)
    c = b.select(completed(b, n, n_transitions))
    feasible, counts = np.unique(c.extra.get("alpha", np.zeros(0)), return_counts=True)
    return {
        "step": int(step),
        "printed_alpha": float(alphas_deg[step - 1]),
        "candidates": {"min": float(cand.min()), "max": float(cand.max()), "count": int(cand.size)},
        "prefix_branches": int(prefix.size),
        "feasible_alphas": [float(a) for a in feasible],
        "completions": [int(k) for k in counts],
        "branches": c,
    }
