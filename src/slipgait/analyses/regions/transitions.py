"""Transition regions: one step of the objective gait landing in its V(2 degree).

See :mod:`slipgait.analyses.regions` for the definition.
"""

from __future__ import annotations

import numba
import numpy as np

from slipgait.analyses.interpolation import TriangleLocator, interpolate_vertex_field
from slipgait.analyses.table import OneStepTable
from slipgait.analyses.terms import VIABILITY_THRESHOLD, is_viable
from slipgait.analyses.windows import viability_windows
from slipgait.maps import step_arrays
from slipgait.params import Params, Tolerances
from slipgait.vocabulary import is_success

__all__ = [
    "TRANSITION_CHECK_SAMPLE",
    "TRANSITION_MIN_STEPS",
    "check_transitions_directly",
    "transition_angles",
]

#: Smallest finite-stability count of the start point of a transition [-].
TRANSITION_MIN_STEPS = 1
#: Number of reported transitions per pair re-checked by direct simulation [-].
TRANSITION_CHECK_SAMPLE = 100


@numba.njit(parallel=True, cache=True)
def _best_transition_kernel(landing_viability, valid, threshold):
    n_alpha, n_point = valid.shape
    best_a = np.full(n_point, -1, dtype=np.int64)
    best_v = np.full(n_point, np.nan)
    for p in numba.prange(n_point):
        bv = -np.inf
        for a in range(n_alpha):
            if valid[a, p]:
                v = landing_viability[a, p]
                if v >= threshold and v > bv:
                    bv = v
                    best_a[p] = a
        if best_a[p] >= 0:
            best_v[p] = bv
    return best_a, best_v


def transition_angles(
    locator: TriangleLocator,
    start_ok: np.ndarray,
    alphas_deg: np.ndarray,
    success_j: np.ndarray,
    image_x_j: np.ndarray,
    image_y_j: np.ndarray,
    viability_j: np.ndarray,
    threshold: float = VIABILITY_THRESHOLD,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Angles of one objective-gait step landing in the objective gait's V(threshold).

    Parameters
    ----------
    locator : TriangleLocator
        Mesh index in the coordinates of ``image_x_j``, ``image_y_j`` (hat coordinates).
    start_ok : numpy.ndarray
        Bool, shape (n_point,): the point is in the start gait's region E_n, n >= 1.
    alphas_deg : numpy.ndarray
        Angle grid, shape (n_alpha,) [degree].
    success_j : numpy.ndarray
        One-step success of the objective gait, bool, shape (n_alpha, n_point).
    image_x_j, image_y_j : numpy.ndarray
        Images of that step, shape (n_alpha, n_point) [m, m hat coordinates].
    viability_j : numpy.ndarray
        Viability of the objective gait at the vertices [degree], NaN taken as 0.
    threshold : float, optional
        Viability the landing point must reach [degree].

    Returns
    -------
    alpha : numpy.ndarray
        Transition angle [degree], NaN where none; shape (n_point,).
    landing_viability : numpy.ndarray
        Interpolated viability at the landing point of that step [degree], NaN where none.
    alpha_index : numpy.ndarray
        Grid index of the angle, -1 where none.
    """
    alphas = np.asarray(alphas_deg, dtype=np.float64)
    n_alpha, n_point = success_j.shape
    field = np.nan_to_num(np.asarray(viability_j, dtype=np.float64), nan=0.0)
    valid = np.asarray(success_j, dtype=bool) & np.asarray(start_ok, dtype=bool)[None, :]
    landing = np.full((n_alpha, n_point), np.nan)
    a_idx, p_idx = np.nonzero(valid)
    if a_idx.size:
        landing[a_idx, p_idx] = interpolate_vertex_field(
            locator, field, image_x_j[a_idx, p_idx], image_y_j[a_idx, p_idx]
        )
    valid &= np.isfinite(landing)
    best_a, best_v = _best_transition_kernel(landing, valid, float(threshold))
    alpha = np.where(best_a >= 0, alphas[np.maximum(best_a, 0)], np.nan)
    return alpha, best_v, best_a


def check_transitions_directly(
    gait_j: str,
    r: np.ndarray,
    vy: np.ndarray,
    alpha: np.ndarray,
    alphas: np.ndarray,
    params: Params,
    tol: Tolerances,
    rng: np.random.Generator,
) -> tuple[int, int]:
    """Re-simulate a sample of transitions and the landing points' viability on the grid.

    Parameters
    ----------
    gait_j : str
        Objective gait.
    r, vy : numpy.ndarray
        Start points [m, m/s], shape (n_point,).
    alpha : numpy.ndarray
        Transition angle per point [degree], NaN where none.
    alphas : numpy.ndarray
        Angle grid of the landing point's viability [degree].
    params, tol : Params, Tolerances
        Model and integrator.
    rng : numpy.random.Generator
        Draws the sample of at most :data:`TRANSITION_CHECK_SAMPLE` points.

    Returns
    -------
    confirmed, sampled : int
        Transitions whose landing point is in V(2 degree) by direct simulation, and the sample
        size.
    """
    idx = np.flatnonzero(np.isfinite(alpha))
    if idx.size == 0:
        return 0, 0
    if idx.size > TRANSITION_CHECK_SAMPLE:
        idx = np.sort(rng.choice(idx, TRANSITION_CHECK_SAMPLE, replace=False))
    first = step_arrays(gait_j, r[idx], vy[idx], alpha[idx], params, tol)
    landed = is_success(first["outcome"])
    ry = np.asarray(first["r"])[landed]
    vyy = np.asarray(first["vy"])[landed]
    confirmed = 0
    if ry.size:
        table = OneStepTable.from_states(gait_j, ry, vyy, alphas, params, tol)
        width, _, _ = viability_windows(alphas, table.success)
        confirmed = int(np.sum(is_viable(width)))
    return confirmed, int(idx.size)
