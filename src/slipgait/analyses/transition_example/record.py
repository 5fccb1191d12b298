"""The JSON record of one example: numbers and labels only (the book writes the sentences).

Every record has ``name`` (``paper_printed``, ``paper_corrected``, ``paper_corrected_direct``
or ``constructed``), ``method`` (``interpolation`` or ``simulation``), the model energy
[J], the initial condition ``r0`` [m], ``vy0`` [m/s], the ``alphas`` [degree], ``gaits`` and
``states`` of the method (None past its last step), ``method_steps``, ``transitions``,
``n_transitions``, and the direct replay: ``completed_steps``, ``failure``,
``simulated_states`` and ``step_results``. Interpolated records add ``drift`` and
``one_step_error``, ``mesh`` and ``search``, and either ``gait_assignments`` with
``direct_replay_of_all_completions`` or ``deepest_attempt``; completed direct records add
``windows``, ``margins``, ``window_position``, ``min_margin`` and ``robustness``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from slipgait.analyses.transition_example.branches import Branches, deepest_branch
from slipgait.analyses.transition_example.margins import viable_windows
from slipgait.analyses.transition_example.refine import SearchResult, choose_solution, medoid
from slipgait.analyses.transition_example.replay import replay, replay_many
from slipgait.analyses.transition_example.robustness import (
    ROBUSTNESS_SIGMAS,
    open_loop_robustness,
)
from slipgait.analyses.transition_example.sequence import count_transitions, transitions
from slipgait.analyses.transition_example.steps import StepFn
from slipgait.maps import step_arrays
from slipgait.params import Params, Tolerances
from slipgait.vocabulary import GAITS, Outcome, is_success

__all__ = [
    "NO_GAIT_SUCCEEDS",
    "build_record",
    "direct_details",
    "interpolated_record",
    "subsample",
]

#: ``failure["outcome"]`` when the replay took every step the method took and no gait can
#: take the next one.
NO_GAIT_SUCCEEDS = "no gait succeeds"


def _as_list(states: NDArray | None) -> list[list[float] | None]:
    if states is None:
        return []
    return [[float(s[0]), float(s[1])] for s in np.asarray(states)]


def _pad(values: list, n: int) -> list:
    return list(values) + [None] * (n - len(values))


def subsample(b: Branches, limit: int) -> Branches:
    """At most ``limit`` branches of ``b``, evenly spaced."""
    if b.size <= limit:
        return b
    return b.select(np.linspace(0, b.size - 1, limit).astype(np.int64))


def build_record(
    name: str,
    method: str,
    r0: float,
    vy0: float,
    alphas: Sequence[float],
    gaits: Sequence[str | None],
    states: list,
    rep: dict[str, Any],
    params: Params,
    **extra: Any,
) -> dict[str, Any]:
    """The record of one example (see the module notes).

    Parameters
    ----------
    name, method : str
        Name of the example and ``"interpolation"`` or ``"simulation"``.
    r0, vy0 : float
        Initial condition [m, m/s].
    alphas, gaits : sequence
        Angle [degree] and gait of each step (gaits may stop early).
    states : list
        States of the method after each step it took [m, m/s].
    rep : dict
        :func:`~.replay.replay` of the example.
    params : Params
        Model parameters.
    **extra
        Further entries.

    Returns
    -------
    dict
        JSON-ready.
    """
    n = len(alphas)
    known = [g for g in gaits if g is not None]
    rec = {
        "name": name,
        "method": method,
        "energy": params.energy,
        "r0": float(r0),
        "vy0": float(vy0),
        "alphas": [float(a) for a in alphas],
        "gaits": _pad(known, n),
        "states": _pad(states, n),
        "method_steps": len(states),
        "transitions": transitions(known),
        "n_transitions": count_transitions(known),
        "completed_steps": rep["completed_steps"],
        "failure": rep["failure"],
        "simulated_states": _pad(rep["states"], n)[:n],
        "step_results": rep["steps"],
    }
    for key in ("drift", "one_step_error"):
        if key in rep:
            rec[key] = rep[key]
    rec.update(extra)
    return rec


def direct_details(rec: dict[str, Any], params: Params, tol: Tolerances) -> None:
    """Add viable windows, margins and open-loop robustness of a completed direct example."""
    n_ok = rec["completed_steps"]
    if n_ok == 0:
        return
    prev = [[rec["r0"], rec["vy0"]]] + rec["simulated_states"][: n_ok - 1]
    prev_a = np.asarray(prev, dtype=np.float64)
    alphas = np.asarray(rec["alphas"][:n_ok])
    lo, hi = viable_windows(rec["gaits"][:n_ok], prev_a[:, 0], prev_a[:, 1], alphas, params, tol)
    margin = np.minimum(alphas - lo, hi - alphas)
    rec["windows"] = [[float(a), float(b)] for a, b in zip(lo, hi, strict=True)]
    rec["margins"] = [float(m) for m in margin]
    rec["window_position"] = [
        float((a - x) / (y - x)) if y > x else 0.5 for a, x, y in zip(alphas, lo, hi, strict=True)
    ]
    rec["min_margin"] = float(np.min(margin))
    if n_ok == len(rec["alphas"]):
        rec["robustness"] = [
            open_loop_robustness(
                rec["r0"], rec["vy0"], rec["alphas"], rec["gaits"], params, tol, sigma=s
            )
            for s in ROBUSTNESS_SIGMAS
        ]


def _next_step_blocked(rep, r0, vy0, seq, n_taken, params, tol) -> None:
    """Where the replay took every step the method took: does any gait take the next one?"""
    last = rep["states"][n_taken - 1] if n_taken else [r0, vy0]
    outcomes = {}
    for g in GAITS:
        d = step_arrays(g, last[0], last[1], seq[n_taken], params, tol)
        outcomes[g] = int(np.asarray(d["outcome"]).ravel()[0])
    if not any(is_success(code) for code in outcomes.values()):
        rep["failure"] = {
            "step": n_taken + 1,
            "outcome": NO_GAIT_SUCCEEDS,
            "gait_requested": None,
            "gait_happened": None,
            "outcomes_by_gait": {g: Outcome(code).label for g, code in outcomes.items()},
        }


def _deepest_attempt(res: SearchResult, seq, interp: StepFn, params, n_transitions):
    """The deepest branch of the medoid of the deepest initial conditions."""
    deepest = np.flatnonzero(res.depth == res.depth.max())
    rh, vh = params.to_hat(res.r0[deepest], res.vy0[deepest])
    s0 = int(deepest[medoid(np.stack([rh, vh], 1))])
    r0, vy0 = float(res.r0[s0]), float(res.vy0[s0])
    gaits, states = deepest_branch(seq, r0, vy0, interp, n_transitions)
    return r0, vy0, gaits, states, {"steps": len(gaits), "failing_step": len(gaits) + 1}


def interpolated_record(
    name: str,
    seq: list[float],
    res: SearchResult,
    interp: StepFn,
    params: Params,
    tol: Tolerances,
    n_transitions: int,
    mesh_info: dict[str, Any],
    **extra: Any,
) -> dict[str, Any]:
    """The record of a search by the paper's method: its chosen solution, replayed.

    Without a completion the record is the deepest attempt (``deepest_attempt``: ``steps``
    it takes and the ``failing_step``).
    """
    chosen = choose_solution(res, params)
    n = len(seq)
    info: dict[str, Any] = {"mesh": mesh_info, "search": res.summary()}
    if chosen is not None:
        i, gaits, states, counts = chosen
        s0 = int(res.completions.start[i])
        r0, vy0 = float(res.r0[s0]), float(res.vy0[s0])
        info["gait_assignments"] = counts
        comp = res.completions
        done = replay_many(res.r0[comp.start], res.vy0[comp.start], seq, comp.gaits, params, tol)
        info["direct_replay_of_all_completions"] = {
            "count": int(done.size),
            "completed_all": int(np.sum(done == n)),
            "completed_steps_histogram": np.bincount(done, minlength=n + 1).tolist(),
        }
    else:
        r0, vy0, gaits, states, info["deepest_attempt"] = _deepest_attempt(
            res, seq, interp, params, n_transitions
        )
    rep = replay(r0, vy0, seq[: len(gaits)], gaits, params, tol, states)
    if chosen is None and rep["failure"] is None and len(gaits) < n:
        _next_step_blocked(rep, r0, vy0, seq, len(gaits), params, tol)
    return build_record(
        name, "interpolation", r0, vy0, seq, gaits, _as_list(states), rep, params, **info, **extra
    )
