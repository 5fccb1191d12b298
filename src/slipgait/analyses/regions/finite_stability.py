"""Finite stability: the largest number of constant-angle steps over the grid, per point.

See :mod:`slipgait.analyses.regions` for the definition (direct simulation, and the paper's
interpolation whose agreement with it is recorded).
"""

from __future__ import annotations

import numpy as np

from slipgait.maps import constant_alpha_steps
from slipgait.params import Params, Tolerances

__all__ = ["agreement", "max_consecutive_steps_direct"]


def max_consecutive_steps_direct(
    gait: str,
    r: np.ndarray,
    vy: np.ndarray,
    alphas_deg: np.ndarray,
    first_success: np.ndarray,
    max_steps: int,
    params: Params,
    tol: Tolerances,
) -> np.ndarray:
    """Largest number of constant-angle steps over the grid, by direct simulation.

    Uses :func:`slipgait.constant_alpha_steps` one angle at a time on the points whose tabulated
    first step succeeded at that angle and which have not yet reached ``max_steps``.

    Parameters
    ----------
    gait : str
        "R", "W" or "GR".
    r, vy : numpy.ndarray
        Points on S, shape (n_point,) [m, m/s].
    alphas_deg : numpy.ndarray
        Angle grid, shape (n_alpha,) [degree].
    first_success : numpy.ndarray
        Tabulated one-step success, bool, shape (n_alpha, n_point).
    max_steps : int
        Cap [-].
    params : slipgait.Params
        Model parameters.
    tol : slipgait.Tolerances
        Integrator tolerances.

    Returns
    -------
    numpy.ndarray
        int16, shape (n_point,), in [0, max_steps].
    """
    r = np.asarray(r, dtype=np.float64)
    vy = np.asarray(vy, dtype=np.float64)
    best = np.zeros(r.size, dtype=np.int16)
    # angles with many first-step successes first: the cap is reached early and prunes later work
    order = np.argsort(-first_success.sum(axis=1), kind="stable")
    # points in a fixed shuffled order, so that long chains (plateaus, which are contiguous in
    # the mesh's vertex order) are spread over the threads of the parallel kernel
    shuffled = np.random.default_rng(0).permutation(r.size)
    for a in order:
        idx = shuffled[first_success[a][shuffled] & (best[shuffled] < max_steps)]
        if idx.size == 0:
            continue
        n = constant_alpha_steps(
            gait, r[idx], vy[idx], np.array([alphas_deg[a]]), max_steps, params, tol
        )
        best[idx] = np.maximum(best[idx], np.asarray(n)[0].astype(np.int16))
    return best


def agreement(direct: np.ndarray, interp: np.ndarray) -> dict[str, float]:
    """Agreement of the interpolated step counts with the direct ones.

    Returns the fraction of points equal, within one step, and the mean signed difference
    ``interp - direct`` [-].
    """
    d = interp.astype(np.int32) - direct.astype(np.int32)
    return {
        "equal_fraction": float(np.mean(d == 0)),
        "within_one_fraction": float(np.mean(np.abs(d) <= 1)),
        "mean_difference": float(np.mean(d)),
    }
