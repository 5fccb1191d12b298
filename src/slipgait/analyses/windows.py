"""The one window module: viable runs of angles, margins to their edges, refined edges.

A *viable window* of a gait at a state is an interval of angles of attack on which the step
succeeds. On an angle grid it is a *run*: consecutive grid angles whose step succeeds.

Grid quantities (no simulation)
    :func:`viability_windows`
        Longest run per point, its width ``alpha_last - alpha_first`` [degree] (the paper's
        ||I_alpha||; V(d) is ``width >= d``) and its end angles; ties go to the smallest angles.
    :func:`grid_margins`
        Per successful grid angle, the distance to the first and last angle of its run, the
        nearer one [degree] (the edge is the last successful grid angle).
    :func:`grid_windows`
        Per successful grid angle of a uniform grid, the width of its run and a margin that puts
        the edge half a grid step beyond the last successful angle, from run counts.
    :func:`run_ends`
        First and last grid index of the run containing a given grid index.
Refined edges (direct simulation, :func:`slipgait.step_arrays` / :func:`slipgait.step`)
    :func:`bisect_edges`
        Vectorised bisection between a successful and a failing angle.
    :func:`refined_windows`
        Window around each step's angle: a grid scan, then both edges bisected.
    :func:`window_around`
        One state: walk outwards in grid steps to the first failure, then bisect.
"""

from __future__ import annotations

from collections.abc import Sequence

import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray

from slipgait.maps import step, step_arrays
from slipgait.params import Params, Tolerances, check_gait
from slipgait.vocabulary import is_success

__all__ = [
    "bisect_edges",
    "check_grid",
    "grid_margins",
    "grid_windows",
    "longest_runs",
    "refined_windows",
    "run_ends",
    "viability_windows",
    "window_around",
]


def check_grid(alphas: NDArray) -> None:
    """Raise ValueError unless ``alphas`` is a finite, strictly increasing 1-D grid."""
    if alphas.ndim != 1 or alphas.size < 1 or not np.all(np.isfinite(alphas)):
        raise ValueError(f"alpha grid must be a finite 1-D array, got shape {alphas.shape}")
    if alphas.size > 1 and not np.all(np.diff(alphas) > 0):
        raise ValueError("alpha grid must be strictly increasing")


# --------------------------------------------------------------------------------------------
# runs on a grid


@numba.njit(cache=True)
def _runs_kernel(success):
    n_alpha, n_point = success.shape
    start = np.full(n_point, -1, dtype=np.int64)
    length = np.zeros(n_point, dtype=np.int64)
    for p in range(n_point):
        run = 0
        for a in range(n_alpha):
            if success[a, p]:
                run += 1
                if run > length[p]:
                    length[p] = run
                    start[p] = a - run + 1
            else:
                run = 0
    return start, length


def longest_runs(success: ArrayLike) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """First grid index and length of the longest run of True per column.

    Parameters
    ----------
    success : array_like of bool
        Shape (n_alpha, n_point); runs are taken along the first axis.

    Returns
    -------
    start, length : numpy.ndarray
        int64, shape (n_point,); start -1 and length 0 where no angle succeeds. Ties: the run
        with the smallest indices.
    """
    return _runs_kernel(np.ascontiguousarray(success, dtype=np.bool_))


def viability_windows(
    alphas_deg: ArrayLike, success: ArrayLike
) -> tuple[NDArray, NDArray, NDArray]:
    """Longest contiguous window of successful grid angles, per point.

    Parameters
    ----------
    alphas_deg : array_like
        Strictly increasing angle grid, shape (n_alpha,) [degree].
    success : array_like of bool
        One-step success, shape (n_alpha, n_point).

    Returns
    -------
    width : numpy.ndarray
        ``alpha_max - alpha_min`` of the longest run [degree] ((n - 1) * d_alpha on a uniform
        grid), NaN where no angle succeeds; shape (n_point,).
    alpha_min, alpha_max : numpy.ndarray
        End angles of that run [degree], NaN where no angle succeeds. Ties go to the run with
        the smallest angles.

    Raises
    ------
    ValueError
        If the grid is not strictly increasing or the shapes do not match.
    """
    alphas = np.asarray(alphas_deg, dtype=np.float64)
    success = np.ascontiguousarray(success, dtype=np.bool_)
    check_grid(alphas)
    if success.ndim != 2 or success.shape[0] != alphas.size:
        raise ValueError(f"success must have shape ({alphas.size}, n_point), got {success.shape}")
    start, length = _runs_kernel(success)
    found = length > 0
    i0 = np.where(found, start, 0)
    i1 = np.where(found, start + length - 1, 0)
    amin = np.where(found, alphas[i0], np.nan)
    amax = np.where(found, alphas[i1], np.nan)
    return amax - amin, amin, amax


def grid_margins(alphas_deg: ArrayLike, success: ArrayLike) -> NDArray:
    """Distance [degree] of each successful grid angle to the ends of its run (NaN where failing).

    ``success`` has shape (n_row, n_alpha); runs are taken along the last axis. The margin is
    ``min(alpha - alpha_first, alpha_last - alpha)`` over the run's first and last grid angles.
    """
    alphas = np.asarray(alphas_deg, dtype=np.float64)
    success = np.asarray(success, dtype=bool)
    n = success.shape[-1]
    idx = np.arange(n)
    # index of the first angle of the current run (from the left) and of its last one
    start = np.where(success, -1, idx)
    start = np.maximum.accumulate(start, axis=-1) + 1
    end_r = np.where(success[..., ::-1], -1, idx)
    end_r = np.maximum.accumulate(end_r, axis=-1) + 1
    end = (n - 1) - end_r[..., ::-1]
    lo = alphas[np.clip(start, 0, n - 1)]
    hi = alphas[np.clip(end, 0, n - 1)]
    out = np.minimum(alphas - lo, hi - alphas)
    return np.where(success, out, np.nan)


def grid_windows(ok: ArrayLike, d_alpha: float) -> tuple[NDArray, NDArray]:
    """Width of the run through each grid angle and its half-step grid margin [degree].

    Parameters
    ----------
    ok : array_like of bool
        Success on a uniform grid of spacing ``d_alpha``, shape (n_row, n_alpha).
    d_alpha : float
        Grid spacing [degree].

    Returns
    -------
    width : numpy.ndarray
        ``(n - 1) * d_alpha`` of the run of n successes through the angle; -1 where failing.
    margin : numpy.ndarray
        ``(min(left, right) - 0.5) * d_alpha`` with ``left``/``right`` the successes counted
        from the angle to the run's ends (the angle included): the edge is taken midway to the
        first failing grid angle; -1 where failing.
    """
    ok = np.asarray(ok, dtype=bool)
    n, m = ok.shape
    left = np.zeros((n, m), dtype=np.int64)
    right = np.zeros((n, m), dtype=np.int64)
    for j in range(m):
        left[:, j] = np.where(ok[:, j], (left[:, j - 1] if j else 0) + 1, 0)
    for j in range(m - 1, -1, -1):
        right[:, j] = np.where(ok[:, j], (right[:, j + 1] if j < m - 1 else 0) + 1, 0)
    width = np.where(ok, (left + right - 2) * d_alpha, -1.0)
    margin = np.where(ok, (np.minimum(left, right) - 0.5) * d_alpha, -1.0)
    return width, margin


def run_ends(ok: ArrayLike, j: ArrayLike) -> tuple[NDArray, NDArray]:
    """First and last index of the run of True in each row of ``ok`` containing column ``j[i]``."""
    ok = np.asarray(ok, dtype=bool)
    j = np.asarray(j)
    n, m = ok.shape
    lo = j.copy()
    hi = j.copy()
    for i in range(n):
        a = int(j[i])
        while a > 0 and ok[i, a - 1]:
            a -= 1
        b = int(j[i])
        while b < m - 1 and ok[i, b + 1]:
            b += 1
        lo[i], hi[i] = a, b
    return lo, hi


# --------------------------------------------------------------------------------------------
# refined edges (direct simulation)


def bisect_edges(
    gait: str,
    r: NDArray,
    vy: NDArray,
    inner: NDArray,
    outer: NDArray,
    params: Params,
    tol: Tolerances,
    bounds: tuple[float, float],
    xtol: float,
) -> NDArray:
    """Bisect each window edge between a successful ``inner`` and a failing ``outer`` angle.

    An ``outer`` at or beyond a bound of the angle range is first tried itself: if the step
    succeeds there, the edge is the bound. Otherwise the interval is halved with
    :func:`slipgait.step_arrays` (all points at once) until it is at most ``xtol`` wide.

    Parameters
    ----------
    gait : str
        "R", "W" or "GR".
    r, vy : numpy.ndarray
        States [m, m/s], shape (n,).
    inner, outer : numpy.ndarray
        Successful and failing angles [degree], shape (n,).
    params, tol : Params, Tolerances
        Model and integrator.
    bounds : tuple of float
        The angle range (alpha_min, alpha_max) [degree].
    xtol : float
        Width at which bisection stops [degree].

    Returns
    -------
    numpy.ndarray
        The last successful angle of each interval [degree], shape (n,).
    """
    a_min, a_max = bounds
    inner = np.array(inner, dtype=np.float64)
    outer = np.array(outer, dtype=np.float64)
    at_end = (outer <= a_min) | (outer >= a_max)
    if at_end.any():
        res = step_arrays(gait, r[at_end], vy[at_end], outer[at_end], params, tol)
        ok_end = is_success(res["outcome"])
        sel = np.flatnonzero(at_end)
        inner[sel[ok_end]] = outer[sel[ok_end]]
    while True:
        open_ = np.abs(outer - inner) > xtol
        if not open_.any():
            break
        sel = np.flatnonzero(open_)
        mid = 0.5 * (inner[sel] + outer[sel])
        res = step_arrays(gait, r[sel], vy[sel], mid, params, tol)
        ok = is_success(res["outcome"])
        inner[sel[ok]] = mid[ok]
        outer[sel[~ok]] = mid[~ok]
    return inner


def _scan_brackets(ok: NDArray, grid: NDArray, alpha: NDArray, step_deg: float, bounds) -> tuple:
    """Inner and outer angles of both edges of the grid run next to each alpha."""
    a_min, a_max = bounds
    m = grid.size
    rows = np.arange(alpha.size)
    # the grid point nearest alpha on the successful side
    j = np.clip(np.searchsorted(grid, alpha), 0, m - 1)
    j = np.where(ok[rows, j], j, np.clip(j - 1, 0, m - 1))
    has = ok[rows, j]
    # where neither neighbour succeeds on the grid, the window is narrower than the grid
    ja, jb = run_ends(ok, j)
    inner_lo = np.where(has, np.minimum(grid[ja], alpha), alpha)
    inner_hi = np.where(has, np.maximum(grid[jb], alpha), alpha)
    outer_lo = np.where(has & (ja > 0), grid[np.maximum(ja - 1, 0)], a_min)
    outer_hi = np.where(has & (jb < m - 1), grid[np.minimum(jb + 1, m - 1)], a_max)
    outer_lo = np.where(has, outer_lo, np.maximum(alpha - step_deg, a_min))
    outer_hi = np.where(has, outer_hi, np.minimum(alpha + step_deg, a_max))
    return inner_lo, outer_lo, inner_hi, outer_hi


def refined_windows(
    gaits: Sequence[str],
    r: ArrayLike,
    vy: ArrayLike,
    alphas_deg: ArrayLike,
    params: Params,
    tol: Tolerances,
    bounds: tuple[float, float],
    grid_step: float,
    xtol: float,
) -> tuple[NDArray, NDArray]:
    """Viable window of each step (gait g from state (r, vy)) around its angle alpha.

    The angles of a ``grid_step`` grid over ``bounds`` are tried; the run of successful grid
    angles next to alpha is extended by bisection (:func:`bisect_edges`) to ``xtol`` on both
    sides (an edge at a bound of the range stays there).

    Parameters
    ----------
    gaits : sequence of str
        Gait of each step.
    r, vy : array_like
        State before each step [m, m/s], shape (n,).
    alphas_deg : array_like
        Angle of each step [degree]; the step must succeed at it.
    params, tol : Params, Tolerances
        Model and integrator.
    bounds : tuple of float
        The angle range (alpha_min, alpha_max) [degree].
    grid_step : float
        Spacing of the scan [degree].
    xtol : float
        Bisection tolerance of the edges [degree].

    Returns
    -------
    lo, hi : numpy.ndarray
        Window ends [degree]; NaN where the step at alpha itself fails.
    """
    labels = [check_gait(g) for g in gaits]
    r = np.asarray(r, dtype=np.float64)
    vy = np.asarray(vy, dtype=np.float64)
    alpha = np.asarray(alphas_deg, dtype=np.float64)
    lo = np.full(alpha.size, np.nan)
    hi = np.full(alpha.size, np.nan)
    grid = np.round(np.arange(bounds[0], bounds[1] + 1e-9, grid_step), 6)
    for gait in set(labels):
        idx = np.flatnonzero(np.asarray(labels) == gait)
        idx = idx[
            is_success(step_arrays(gait, r[idx], vy[idx], alpha[idx], params, tol)["outcome"])
        ]
        if idx.size == 0:
            continue
        m = grid.size
        res = step_arrays(
            gait, np.repeat(r[idx], m), np.repeat(vy[idx], m), np.tile(grid, idx.size), params, tol
        )
        ok = is_success(res["outcome"]).reshape(idx.size, m)
        in_lo, out_lo, in_hi, out_hi = _scan_brackets(ok, grid, alpha[idx], grid_step, bounds)
        lo[idx] = bisect_edges(gait, r[idx], vy[idx], in_lo, out_lo, params, tol, bounds, xtol)
        hi[idx] = bisect_edges(gait, r[idx], vy[idx], in_hi, out_hi, params, tol, bounds, xtol)
    return lo, hi


def window_around(
    gait: str,
    r: float,
    vy: float,
    alpha: float,
    params: Params,
    tol: Tolerances,
    bounds: tuple[float, float],
    grid_step: float,
    xtol: float,
) -> tuple[float, float]:
    """Viable window of one step of ``gait`` at (r, vy) around a successful alpha [degree].

    Walks outwards from alpha in ``grid_step`` steps to the first failing angle (or the range's
    end, which is tried itself) and bisects the last interval to ``xtol``, with
    :func:`slipgait.step`.

    Returns
    -------
    tuple of float
        (alpha_min, alpha_max) [degree].
    """

    def ok(a: float) -> bool:
        return step(gait, r, vy, a, params, tol).ok

    ends = []
    for direction, bound in ((-1.0, bounds[0]), (1.0, bounds[1])):
        inside, outside = alpha, None
        while True:
            a = inside + direction * grid_step
            if direction * (a - bound) > 0.0:
                if direction * (bound - inside) > 0.0:
                    if ok(bound):
                        inside = bound
                    else:
                        outside = bound
                break
            if ok(a):
                inside = a
            else:
                outside = a
                break
        if outside is not None:
            while abs(outside - inside) > xtol:
                mid = 0.5 * (inside + outside)
                if ok(mid):
                    inside = mid
                else:
                    outside = mid
        ends.append(inside)
    return ends[0], ends[1]
