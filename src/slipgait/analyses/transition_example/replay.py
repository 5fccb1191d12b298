"""Replay of a path by direct simulation, and how far it drifts from a reference path.

Drift
    For step k: the distance between the reference (e.g. interpolated) state and the directly
    simulated state after k steps from the same initial condition, as |dr| [m], |dvy| [m/s]
    and the hat-coordinate distance relative to the disk radius L. The *one-step error* of
    step k is the same distance between the reference state after k steps and the directly
    simulated step from the reference state after k - 1 steps (the error the method makes in
    one step).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from slipgait.analyses.transition_example.sequence import gait_labels
from slipgait.maps import StepResult, iterate, step_arrays
from slipgait.params import Params, Tolerances
from slipgait.vocabulary import Gait, Outcome, is_success

__all__ = ["hat_distance", "replay", "replay_many", "simulate_rows"]


def hat_distance(params: Params, a: NDArray, b: NDArray) -> NDArray:
    """Distance of states ``a`` and ``b`` ([..., (r [m], vy [m/s])]) in hat coordinates / L."""
    ra, va = params.to_hat(a[..., 0], a[..., 1])
    rb, vb = params.to_hat(b[..., 0], b[..., 1])
    return np.hypot(ra - rb, va - vb) / params.L


def _distance(params: Params, sim: NDArray, ref: NDArray) -> dict[str, float]:
    return {
        "dr": float(abs(sim[0] - ref[0])),
        "dvy": float(abs(sim[1] - ref[1])),
        "distance_over_L": float(hat_distance(params, sim, ref)),
    }


def _failure(res: list[StepResult], labels: list[str], completed: int) -> dict[str, Any]:
    bad = res[-1]
    return {
        "step": completed + 1,
        "outcome": bad.outcome_name,
        "gait_requested": labels[completed],
        "gait_happened": bad.gait,
    }


def _one_step_error(r0, vy0, ref, labels, alphas, params, tol) -> list[dict[str, Any]]:
    """Direct step from each reference state against the reference's next state."""
    prev = np.vstack([[r0, vy0], ref[:-1]])
    one = []
    for k in range(ref.shape[0]):
        d = step_arrays(labels[k], prev[k : k + 1, 0], prev[k : k + 1, 1], alphas[k], params, tol)
        code = int(d["outcome"][0])
        entry: dict[str, Any] = {"step": k + 1, "direct_outcome": Outcome(code).label}
        if is_success(code):
            sim = np.array([float(d["r"][0]), float(d["vy"][0])])
            entry.update(_distance(params, sim, ref[k]))
        one.append(entry)
    return one


def replay(
    r0: float,
    vy0: float,
    alphas_deg: Sequence[float],
    gaits: Sequence[str],
    params: Params,
    tol: Tolerances,
    reference_states: NDArray | None = None,
) -> dict[str, Any]:
    """Replay a sequence by direct simulation and compare with a reference path.

    Parameters
    ----------
    r0, vy0 : float
        Initial condition on S [m, m/s].
    alphas_deg, gaits : sequence
        Angle [degree] and gait of each step (as long as each other).
    params, tol : Params, Tolerances
        Model and integrator.
    reference_states : numpy.ndarray, optional
        States of the reference (e.g. interpolated) path after each step [m, m/s], (n, 2);
        gives the drift and the one-step error (see the module notes).

    Returns
    -------
    dict
        ``completed_steps``, ``failure`` (None or step number, outcome name and the gait label
        the simulation produced), ``states`` (direct, None after the failure), ``steps``
        (:meth:`StepResult.as_dict` of each step taken), and with a reference: ``drift`` and
        ``one_step_error`` (per step: ``dr`` [m], ``dvy`` [m/s], ``distance_over_L``).
    """
    labels = gait_labels(gaits)
    alphas = [float(a) for a in alphas_deg]
    if len(labels) != len(alphas):
        raise ValueError(f"got {len(labels)} gaits for {len(alphas)} angles")
    res: list[StepResult] = iterate(labels, r0, vy0, alphas, params, tol)
    ok = [s for s in res if s.ok]
    completed = len(ok)
    states: list[list[float] | None] = [[s.r, s.vy] for s in ok]
    states += [None] * (len(alphas) - completed)
    out: dict[str, Any] = {
        "completed_steps": completed,
        "failure": _failure(res, labels, completed) if completed < len(alphas) else None,
        "states": states,
        "steps": [s.as_dict() for s in res],
    }
    if reference_states is not None:
        ref = np.asarray(reference_states, dtype=np.float64)
        out["drift"] = [
            {"step": k + 1, **_distance(params, np.array([ok[k].r, ok[k].vy]), ref[k])}
            for k in range(min(completed, ref.shape[0]))
        ]
        out["one_step_error"] = _one_step_error(r0, vy0, ref, labels, alphas, params, tol)
    return out


def simulate_rows(
    r0: NDArray,
    vy0: NDArray,
    alphas: NDArray,
    gait_codes: NDArray,
    params: Params,
    tol: Tolerances,
) -> NDArray:
    """Steps completed by direct simulation, one angle and gait sequence per row.

    Parameters
    ----------
    r0, vy0 : numpy.ndarray
        Initial conditions [m, m/s], shape (n,).
    alphas : numpy.ndarray
        Angle of each step [degree], shape (n, n_steps) or broadcastable to it.
    gait_codes : numpy.ndarray
        Gait codes (:class:`slipgait.vocabulary.Gait` values), shape (n, n_steps).
    params, tol : Params, Tolerances
        Model and integrator.

    Returns
    -------
    numpy.ndarray
        Completed steps per row (int16).
    """
    r = np.asarray(r0, dtype=np.float64).copy()
    vy = np.asarray(vy0, dtype=np.float64).copy()
    codes = np.asarray(gait_codes)
    a = np.broadcast_to(np.asarray(alphas, dtype=np.float64), codes.shape)
    alive = np.ones(r.size, dtype=bool)
    done = np.zeros(r.size, dtype=np.int16)
    for k in range(codes.shape[1]):
        for gait in Gait:
            sel = np.flatnonzero(alive & (codes[:, k] == gait.code))
            if sel.size == 0:
                continue
            res = step_arrays(gait.name, r[sel], vy[sel], a[sel, k], params, tol)
            ok = is_success(res["outcome"])
            r[sel[ok]] = res["r"][ok]
            vy[sel[ok]] = res["vy"][ok]
            alive[sel[~ok]] = False
        done[alive] = k + 1
    return done


def replay_many(
    r0: NDArray,
    vy0: NDArray,
    alphas_deg: Sequence[float],
    gait_codes: NDArray,
    params: Params,
    tol: Tolerances,
) -> NDArray:
    """Steps completed by direct simulation for many (initial condition, gait row) pairs.

    Parameters
    ----------
    r0, vy0 : numpy.ndarray
        Initial conditions [m, m/s], shape (n,).
    alphas_deg : sequence of float
        The angles, the same for every row [degree].
    gait_codes : numpy.ndarray
        Gait codes (:class:`slipgait.vocabulary.Gait` values), shape (n, n_steps).
    params, tol : Params, Tolerances
        Model and integrator.

    Returns
    -------
    numpy.ndarray
        Completed steps per row (int16).
    """
    alphas = np.asarray([float(a) for a in alphas_deg], dtype=np.float64)[None, :]
    return simulate_rows(r0, vy0, alphas, gait_codes, params, tol)
