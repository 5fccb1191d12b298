"""Region analyses of the paper's Results: finite stability, viability, one step to the stable set
and transition regions.

Every quantity is computed per gait (R, W, GR) and per mesh vertex of the section S, from the
one-step maps tabulated on the mesh (``maps``, dims ``alpha`` x ``point``) and, where the paper's
interpolation would only approximate it, by direct simulation with the public API.

Definitions (the exact choices; the book repeats them)
------------------------------------------------------
Finite stability, ``steps`` (gait, point)
    For every angle alpha of the maps' grid, the number of consecutive successful steps of the
    gait under the constant angle alpha, counted by *direct simulation*
    (:func:`slipgait.constant_alpha_steps`) and capped at ``max_steps``; ``steps`` is the largest
    count over the grid. A point has ``steps = n`` iff it is in the paper's E_n (n >= 1); E_0
    (``steps = 0``) are the points where every angle fails the first step; ``steps = max_steps``
    is this package's stand-in for E_inf. Pairs (alpha, point) whose tabulated first step failed
    are not re-simulated (their count is 0); points already at the cap are not re-simulated at
    further angles (the maximum cannot grow).
Finite stability by interpolation, ``steps_interp`` (gait, point)
    The same maximum, but the steps after the first are taken with the paper's linear
    interpolation of the tabulated one-step map inside the mesh triangles
    (:func:`slipgait.analyses.interpolation.iterate_constant_alpha`): a point whose triangle has a
    vertex
    that failed at that angle fails (conservative rule). The agreement with ``steps`` is stored in
    the attributes of ``steps_interp`` (fraction of points equal, within one step, mean signed
    difference, per gait).
Viability, ``viability`` (gait, point) [degree]
    The longest run of *consecutive* grid angles whose one-step map succeeds; its width is
    ``alpha_last - alpha_first`` of the run, i.e. (n - 1) * d_alpha for a run of n grid points
    on a uniform grid (the length of the real interval known to be viable, the paper's
    ||I_alpha||). A single successful angle has width 0; points with no successful angle have
    NaN width and window ends. Ties: the run with the smallest angles. ``viability_alpha_min``
    and ``viability_alpha_max`` are the run's end angles [degree]. V(d) is ``viability >= d``.
One step to the stable set, ``alpha_to_stable`` (gait, point) [degree]
    An angle alpha with a successful step whose image has |vy| < ``STABLE_VY_TOL`` = 1e-3 m/s
    (the paper's neighbourhood of E_inf). Candidates are grid angles with |vy'| < tol and
    brackets of two consecutive successful grid angles where vy' changes sign. Choice: the
    candidate in the longest viable run; ties by the largest distance to that run's ends (the
    most robust angle). The chosen bracket is refined by vectorised Illinois regula falsi in
    alpha with :func:`slipgait.step_arrays` to |vy'| <= 1e-9 m/s or a bracket below 1e-10 degree
    (at most 60 iterations). If the refinement leaves the successful set (a failing angle
    inside the bracket) the better bracket end is kept when it satisfies the tolerance. NaN
    where no candidate satisfies |vy'| < tol. ``vy_after_stable_step`` [m/s] is the image's vy.
Transitions, ``transition_alpha`` (pair, point) [degree]
    For a pair i -> j, a start point x must be in E_n^i with n >= ``TRANSITION_MIN_STEPS`` = 1
    (``steps`` of gait i >= 1: gait i can be walked/run at x). The *transition step* is one step
    of the objective gait j taken from x, y = J_alpha(x), at a grid angle alpha (the first step
    of the new gait is the transition). It counts if it succeeds and the landing point y is in
    V^j(2 degree): the viability of gait j, linearly interpolated on the mesh triangles at y
    (vertices with no successful angle enter with width 0), is >= ``TRANSITION_VIABILITY`` = 2
    degree. Among the valid angles the one with the largest landing viability is reported (ties:
    the smallest angle); NaN where there is none. A sample of reported transitions is checked by
    direct simulation of the landing point's viability; the fraction confirmed is stored in the
    attributes of ``transition_alpha``.
"""

from __future__ import annotations

import numba
import numpy as np
import xarray as xr

from slipgait.analyses.interpolation import (
    TriangleLocator,
    build_locator,
    interpolate_vertex_field,
    iterate_constant_alpha,
)
from slipgait.maps import numba_threads

__all__ = [
    "GAITS",
    "PAIRS",
    "STABLE_VY_TOL",
    "TRANSITION_MIN_STEPS",
    "TRANSITION_VIABILITY",
    "compute_regions",
    "max_consecutive_steps_direct",
    "one_step_to_stable",
    "refine_stable_alpha",
    "select_stable_brackets",
    "transition_angles",
    "viability_windows",
]

#: Gaits analysed, in dataset order.
GAITS: tuple[str, ...] = ("R", "W", "GR")
#: Transition pairs (start gait, objective gait) of the paper's Fig. TransRegion.
PAIRS: tuple[tuple[str, str], ...] = (("R", "GR"), ("GR", "W"), ("W", "GR"), ("W", "R"))
#: Neighbourhood of the stable set: |vy| below this after one step [m/s].
STABLE_VY_TOL = 1e-3
#: Viability a transition must land in [degree].
TRANSITION_VIABILITY = 2.0
#: Smallest finite-stability count of the start point of a transition [-].
TRANSITION_MIN_STEPS = 1
#: Number of reported transitions per pair re-checked by direct simulation [-].
TRANSITION_CHECK_SAMPLE = 100

_REFINE_VY_TOL = 1e-9  # [m/s]
_REFINE_ALPHA_TOL = 1e-10  # [degree]
_REFINE_MAX_ITER = 60


def pair_name(pair: tuple[str, str]) -> str:
    """Label of a transition pair, e.g. ``"R->GR"``."""
    return f"{pair[0]}->{pair[1]}"


# --------------------------------------------------------------------------------------------
# viability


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


def viability_windows(
    alphas_deg: np.ndarray, success: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Longest contiguous window of successful grid angles, per point.

    Parameters
    ----------
    alphas_deg : numpy.ndarray
        Strictly increasing angle grid, shape (n_alpha,) [degree].
    success : numpy.ndarray
        One-step success, bool, shape (n_alpha, n_point).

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
    _check_grid(alphas)
    if success.ndim != 2 or success.shape[0] != alphas.size:
        raise ValueError(f"success must have shape ({alphas.size}, n_point), got {success.shape}")
    start, length = _runs_kernel(success)
    found = length > 0
    i0 = np.where(found, start, 0)
    i1 = np.where(found, start + length - 1, 0)
    amin = np.where(found, alphas[i0], np.nan)
    amax = np.where(found, alphas[i1], np.nan)
    return amax - amin, amin, amax


def _check_grid(alphas: np.ndarray) -> None:
    if alphas.ndim != 1 or alphas.size < 1 or not np.all(np.isfinite(alphas)):
        raise ValueError(f"alpha grid must be a finite 1-D array, got shape {alphas.shape}")
    if alphas.size > 1 and not np.all(np.diff(alphas) > 0):
        raise ValueError("alpha grid must be strictly increasing")


# --------------------------------------------------------------------------------------------
# one step to the stable set


@numba.njit(cache=True)
def _select_brackets_kernel(alphas, success, vy_img, tol):
    n_alpha, n_point = success.shape
    lo = np.full(n_point, -1, dtype=np.int64)
    hi = np.full(n_point, -1, dtype=np.int64)
    for p in range(n_point):
        best_len = -1.0
        best_margin = -1.0
        a = 0
        while a < n_alpha:
            if not success[a, p]:
                a += 1
                continue
            r0 = a
            while a + 1 < n_alpha and success[a + 1, p]:
                a += 1
            r1 = a
            a += 1
            run_len = alphas[r1] - alphas[r0]
            if run_len < best_len:
                continue
            for j in range(r0, r1 + 1):
                v = vy_img[j, p]
                cands = 0
                if j < r1 and (v > 0.0) != (vy_img[j + 1, p] > 0.0):
                    cands = 2
                elif abs(v) < tol:
                    cands = 1
                if cands == 0:
                    continue
                if cands == 1:
                    mid = alphas[j]
                else:
                    mid = 0.5 * (alphas[j] + alphas[j + 1])
                margin = min(mid - alphas[r0], alphas[r1] - mid)
                if run_len > best_len or margin > best_margin:
                    best_len = run_len
                    best_margin = margin
                    lo[p] = j
                    hi[p] = j if cands == 1 else j + 1
    return lo, hi


def select_stable_brackets(
    alphas_deg: np.ndarray, success: np.ndarray, vy_image: np.ndarray, tol: float = STABLE_VY_TOL
) -> tuple[np.ndarray, np.ndarray]:
    """Choose, per point, the grid bracket of an angle that maps into |vy| < tol.

    Candidates are a successful grid angle with |vy'| < tol (bracket ``(j, j)``) and two
    consecutive successful grid angles with a sign change of vy' (bracket ``(j, j + 1)``). The
    chosen candidate lies in the longest viable run (width ``alpha_last - alpha_first``); ties are
    broken by the largest distance of the candidate (the bracket's midpoint) to the ends of its
    run, then by the smallest angle.

    Parameters
    ----------
    alphas_deg : numpy.ndarray
        Strictly increasing angle grid, shape (n_alpha,) [degree].
    success : numpy.ndarray
        One-step success, bool, shape (n_alpha, n_point).
    vy_image : numpy.ndarray
        vy of the one-step image, shape (n_alpha, n_point) [m/s]; ignored where not successful.
    tol : float, optional
        Half-width of the target band around vy = 0 [m/s].

    Returns
    -------
    lo, hi : numpy.ndarray
        Grid indices of the bracket ends, int64, shape (n_point,); -1 where there is no candidate.

    Raises
    ------
    ValueError
        On a bad grid, mismatched shapes or a non-positive ``tol``.
    """
    alphas = np.asarray(alphas_deg, dtype=np.float64)
    _check_grid(alphas)
    success = np.ascontiguousarray(success, dtype=np.bool_)
    vy_image = np.ascontiguousarray(vy_image, dtype=np.float64)
    if success.shape != vy_image.shape or success.shape[0] != alphas.size:
        raise ValueError(
            f"success {success.shape} and vy_image {vy_image.shape} must be ({alphas.size}, n)"
        )
    if not tol > 0:
        raise ValueError(f"tol must be > 0, got {tol}")
    ok = success & np.isfinite(vy_image)
    return _select_brackets_kernel(alphas, ok, vy_image, float(tol))


def refine_stable_alpha(
    gait: str,
    r: np.ndarray,
    vy: np.ndarray,
    alpha_lo: np.ndarray,
    alpha_hi: np.ndarray,
    vy_lo: np.ndarray,
    vy_hi: np.ndarray,
    params,
    tol,
    vy_tol: float = STABLE_VY_TOL,
) -> tuple[np.ndarray, np.ndarray]:
    """Refine roots of vy'(alpha) = 0 inside brackets, all points at once.

    Vectorised Illinois regula falsi: each iteration evaluates one step per unconverged point with
    :func:`slipgait.step_arrays`. Stops per point when |vy'| <= 1e-9 m/s, when the bracket is
    narrower than 1e-10 degree, or after 60 iterations. If a trial angle fails (a failure inside
    the bracket) the refinement of that point stops. The returned angle is the best evaluated one
    (smallest |vy'|); it is kept only if |vy'| < ``vy_tol``.

    Parameters
    ----------
    gait : str
        "R", "W" or "GR".
    r, vy : numpy.ndarray
        Start points on S, shape (n,) [m, m/s].
    alpha_lo, alpha_hi : numpy.ndarray
        Bracket ends, shape (n,) [degree]; equal ends mean a grid hit (no refinement).
    vy_lo, vy_hi : numpy.ndarray
        vy' at the bracket ends, shape (n,) [m/s].
    params : slipgait.Params
        Model parameters.
    tol : slipgait.Tolerances
        Integrator tolerances.
    vy_tol : float, optional
        Acceptance band |vy'| < vy_tol [m/s].

    Returns
    -------
    alpha : numpy.ndarray
        Refined angle [degree], NaN where no angle meets the band; shape (n,).
    vy_after : numpy.ndarray
        vy of the image at that angle [m/s], NaN likewise.
    """
    from slipgait import step_arrays

    r = np.asarray(r, dtype=np.float64)
    vy = np.asarray(vy, dtype=np.float64)
    a = np.array(alpha_lo, dtype=np.float64)
    b = np.array(alpha_hi, dtype=np.float64)
    fa = np.array(vy_lo, dtype=np.float64)
    fb = np.array(vy_hi, dtype=np.float64)
    best_alpha = np.where(np.abs(fa) <= np.abs(fb), a, b)
    best_vy = np.where(np.abs(fa) <= np.abs(fb), fa, fb)
    active = (b > a) & (np.abs(best_vy) > _REFINE_VY_TOL)
    side = np.zeros(r.size, dtype=np.int8)  # Illinois: which end was kept last time
    for _ in range(_REFINE_MAX_ITER):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        ai, bi, fai, fbi = a[idx], b[idx], fa[idx], fb[idx]
        c = (ai * fbi - bi * fai) / (fbi - fai)
        bad = ~np.isfinite(c) | (c <= ai) | (c >= bi)
        c = np.where(bad, 0.5 * (ai + bi), c)
        res = step_arrays(gait, r[idx], vy[idx], c, params, tol)
        fc = np.asarray(res["vy"], dtype=np.float64)
        ok = (np.asarray(res["outcome"]) == 0) & np.isfinite(fc)
        better = ok & (np.abs(fc) < np.abs(best_vy[idx]))
        best_alpha[idx[better]] = c[better]
        best_vy[idx[better]] = fc[better]
        # failed trial: stop refining this point
        active[idx[~ok]] = False
        same_as_a = ok & ((fc > 0) == (fai > 0))
        new_a = np.where(same_as_a, c, ai)
        new_fa = np.where(same_as_a, fc, fai)
        new_b = np.where(ok & ~same_as_a, c, bi)
        new_fb = np.where(ok & ~same_as_a, fc, fbi)
        # Illinois modification: halve the retained end's value when it is kept twice
        s = side[idx]
        keep_b_twice = ok & same_as_a & (s == 1)
        keep_a_twice = ok & ~same_as_a & (s == -1)
        new_fb = np.where(keep_b_twice, 0.5 * new_fb, new_fb)
        new_fa = np.where(keep_a_twice, 0.5 * new_fa, new_fa)
        side[idx] = np.where(ok, np.where(same_as_a, 1, -1), s).astype(np.int8)
        a[idx], fa[idx], b[idx], fb[idx] = new_a, new_fa, new_b, new_fb
        done = (np.abs(best_vy[idx]) <= _REFINE_VY_TOL) | (new_b - new_a <= _REFINE_ALPHA_TOL)
        active[idx[done]] = False
    keep = np.abs(best_vy) < vy_tol
    return np.where(keep, best_alpha, np.nan), np.where(keep, best_vy, np.nan)


def one_step_to_stable(
    gait: str,
    r: np.ndarray,
    vy: np.ndarray,
    alphas_deg: np.ndarray,
    success: np.ndarray,
    vy_image: np.ndarray,
    params,
    tol,
    vy_tol: float = STABLE_VY_TOL,
) -> tuple[np.ndarray, np.ndarray]:
    """Angle mapping each point into |vy| < vy_tol in one step (see the module definitions).

    Parameters
    ----------
    gait : str
        "R", "W" or "GR".
    r, vy : numpy.ndarray
        Mesh points on S, shape (n_point,) [m, m/s].
    alphas_deg : numpy.ndarray
        Angle grid, shape (n_alpha,) [degree].
    success : numpy.ndarray
        Tabulated one-step success, bool, shape (n_alpha, n_point).
    vy_image : numpy.ndarray
        Tabulated vy of the image, shape (n_alpha, n_point) [m/s].
    params : slipgait.Params
        Model parameters.
    tol : slipgait.Tolerances
        Integrator tolerances.
    vy_tol : float, optional
        Target band [m/s].

    Returns
    -------
    alpha : numpy.ndarray
        Chosen angle [degree], NaN where none; shape (n_point,).
    vy_after : numpy.ndarray
        vy after that step [m/s], NaN where none.
    """
    alphas = np.asarray(alphas_deg, dtype=np.float64)
    lo, hi = select_stable_brackets(alphas, success, vy_image, vy_tol)
    n = lo.size
    alpha_out = np.full(n, np.nan)
    vy_out = np.full(n, np.nan)
    idx = np.flatnonzero(lo >= 0)
    if idx.size:
        al, ah = alphas[lo[idx]], alphas[hi[idx]]
        fl = vy_image[lo[idx], idx]
        fh = vy_image[hi[idx], idx]
        aa, vv = refine_stable_alpha(
            gait, np.asarray(r)[idx], np.asarray(vy)[idx], al, ah, fl, fh, params, tol, vy_tol
        )
        alpha_out[idx] = aa
        vy_out[idx] = vv
    return alpha_out, vy_out


# --------------------------------------------------------------------------------------------
# finite stability


def max_consecutive_steps_direct(
    gait: str,
    r: np.ndarray,
    vy: np.ndarray,
    alphas_deg: np.ndarray,
    first_success: np.ndarray,
    max_steps: int,
    params,
    tol,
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
    from slipgait import constant_alpha_steps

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


# --------------------------------------------------------------------------------------------
# transitions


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
    threshold: float = TRANSITION_VIABILITY,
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


# --------------------------------------------------------------------------------------------
# dataset layer


def gait_tables(maps: xr.Dataset, gait: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One-step success and image of one gait from a maps dataset.

    Parameters
    ----------
    maps : xarray.Dataset
        Maps dataset (dims ``alpha``, ``point``) with the running family ``R_*`` and the
        double-support family ``D_*`` (``D_gait`` gives the label of a D step).
    gait : str
        "R", "W" or "GR".

    Returns
    -------
    success : numpy.ndarray
        bool (n_alpha, n_point): the step of that gait succeeded (for W/GR: a successful D step
        with that label).
    r_image, vy_image : numpy.ndarray
        Image on S [m, m/s], NaN where not successful.

    Raises
    ------
    ValueError
        If the gait is unknown or the dataset lacks the variables.
    """
    if gait not in GAITS:
        raise ValueError(f"gait must be one of {GAITS}, got {gait!r}")
    fam = "R" if gait == "R" else "D"
    need = [f"{fam}_r", f"{fam}_vy", f"{fam}_outcome"] + ([] if fam == "R" else ["D_gait"])
    missing = [v for v in need if v not in maps]
    if missing:
        raise ValueError(f"maps dataset lacks variables {missing} needed for gait {gait}")
    sub = maps[need].transpose("alpha", "point")
    success = sub[f"{fam}_outcome"].values == 0
    if fam == "D":
        label = {"W": 2, "GR": 3}[gait]
        success &= sub["D_gait"].values == label
    r_img = np.where(success, sub[f"{fam}_r"].values, np.nan)
    vy_img = np.where(success, sub[f"{fam}_vy"].values, np.nan)
    success &= np.isfinite(r_img) & np.isfinite(vy_img)
    return success, r_img, vy_img


def _agreement(direct: np.ndarray, interp: np.ndarray) -> dict[str, float]:
    d = interp.astype(np.int32) - direct.astype(np.int32)
    return {
        "equal_fraction": float(np.mean(d == 0)),
        "within_one_fraction": float(np.mean(np.abs(d) <= 1)),
        "mean_difference": float(np.mean(d)),
    }


def _check_transitions_directly(
    gait_j: str,
    r: np.ndarray,
    vy: np.ndarray,
    alpha: np.ndarray,
    alphas: np.ndarray,
    params,
    tol,
    rng: np.random.Generator,
) -> tuple[int, int]:
    """Re-simulate a sample of transitions and the landing points' viability on the grid."""
    from slipgait import step_arrays

    idx = np.flatnonzero(np.isfinite(alpha))
    if idx.size == 0:
        return 0, 0
    if idx.size > TRANSITION_CHECK_SAMPLE:
        idx = np.sort(rng.choice(idx, TRANSITION_CHECK_SAMPLE, replace=False))
    first = step_arrays(gait_j, r[idx], vy[idx], alpha[idx], params, tol)
    landed = np.asarray(first["outcome"]) == 0
    ry = np.asarray(first["r"])[landed]
    vyy = np.asarray(first["vy"])[landed]
    confirmed = 0
    if ry.size:
        n_a = alphas.size
        res = step_arrays(
            gait_j,
            np.repeat(ry, n_a),
            np.repeat(vyy, n_a),
            np.tile(alphas, ry.size),
            params,
            tol,
        )
        ok = (np.asarray(res["outcome"]) == 0).reshape(ry.size, n_a).T
        width, _, _ = viability_windows(alphas, ok)
        confirmed = int(np.sum(np.nan_to_num(width, nan=0.0) >= TRANSITION_VIABILITY))
    return confirmed, int(idx.size)


def compute_regions(
    maps: xr.Dataset,
    mesh: xr.Dataset,
    params,
    tol,
    max_steps: int,
    threads: int,
) -> xr.Dataset:
    """Finite stability, viability, one step to the stable set and transitions on the mesh.

    See the module docstring for the exact definitions.

    Parameters
    ----------
    maps : xarray.Dataset
        One-step maps on the mesh vertices, dims ``alpha`` [degree] and ``point``.
    mesh : xarray.Dataset
        The mesh (:func:`slipgait.mesh.disk_mesh`): ``triangles`` (triangle, corner) and point
        coordinates ``r``, ``vy``, ``r_hat``, ``vy_hat``.
    params : slipgait.Params
        Model parameters (the maps' energy).
    tol : slipgait.Tolerances
        Integrator tolerances for the direct simulations.
    max_steps : int
        Cap of the finite-stability count (the paper: 25) [-].
    threads : int
        Number of numba threads to use [-].

    Returns
    -------
    xarray.Dataset
        Dims ``gait`` (R, W, GR), ``pair`` (R->GR, GR->W, W->GR, W->R) and ``point``; variables
        ``steps``, ``steps_interp``, ``viability``, ``viability_alpha_min``,
        ``viability_alpha_max``, ``alpha_to_stable``, ``vy_after_stable_step``,
        ``transition_alpha``, with CF attributes from :mod:`slipgait.data.attrs`.

    Raises
    ------
    ValueError
        If ``max_steps`` or ``threads`` is out of range, or maps and mesh do not match.
    """
    from slipgait.data.attrs import apply_cf_attrs

    max_steps = int(max_steps)
    if not 1 <= max_steps <= np.iinfo(np.int16).max:
        raise ValueError(f"max_steps must be in [1, 32767], got {max_steps}")
    n_point = mesh.sizes.get("point", -1)
    if maps.sizes.get("point") != n_point:
        raise ValueError(
            f"maps has {maps.sizes.get('point')} points but the mesh has {n_point} vertices"
        )
    r = np.asarray(mesh["r"].values, dtype=np.float64)
    vy = np.asarray(mesh["vy"].values, dtype=np.float64)
    if "r" in maps.coords and not np.allclose(maps["r"].values, r, rtol=0, atol=1e-12):
        raise ValueError("maps point coordinate r does not match the mesh vertices")
    if "vy" in maps.coords and not np.allclose(maps["vy"].values, vy, rtol=0, atol=1e-12):
        raise ValueError("maps point coordinate vy does not match the mesh vertices")
    alphas = np.asarray(maps["alpha"].values, dtype=np.float64)
    _check_grid(alphas)
    locator = build_locator(mesh["r_hat"].values, mesh["vy_hat"].values, mesh["triangles"].values)

    n_gait = len(GAITS)
    steps = np.zeros((n_gait, n_point), dtype=np.int16)
    steps_interp = np.zeros((n_gait, n_point), dtype=np.int16)
    width = np.full((n_gait, n_point), np.nan)
    wmin = np.full((n_gait, n_point), np.nan)
    wmax = np.full((n_gait, n_point), np.nan)
    a_stable = np.full((n_gait, n_point), np.nan)
    vy_stable = np.full((n_gait, n_point), np.nan)
    trans = np.full((len(PAIRS), n_point), np.nan)
    tables = {}
    agreement = {}
    with numba_threads(threads):
        for g, gait in enumerate(GAITS):
            success, r_img, vy_img = gait_tables(maps, gait)
            rh_img, vyh_img = params.to_hat(r_img, vy_img)
            rh_img = np.asarray(rh_img, dtype=np.float64)
            vyh_img = np.asarray(vyh_img, dtype=np.float64)
            tables[gait] = (success, rh_img, vyh_img)
            width[g], wmin[g], wmax[g] = viability_windows(alphas, success)
            steps[g] = max_consecutive_steps_direct(
                gait, r, vy, alphas, success, max_steps, params, tol
            )
            per_alpha = iterate_constant_alpha(locator, rh_img, vyh_img, success, max_steps)
            steps_interp[g] = per_alpha.max(axis=0) if per_alpha.size else 0
            agreement[gait] = _agreement(steps[g], steps_interp[g])
            a_stable[g], vy_stable[g] = one_step_to_stable(
                gait, r, vy, alphas, success, vy_img, params, tol
            )
        rng = np.random.default_rng(20110101)
        checks = {}
        for k, (gi, gj) in enumerate(PAIRS):
            start_ok = steps[GAITS.index(gi)] >= TRANSITION_MIN_STEPS
            success_j, rh_j, vyh_j = tables[gj]
            trans[k], _, _ = transition_angles(
                locator, start_ok, alphas, success_j, rh_j, vyh_j, width[GAITS.index(gj)]
            )
            checks[pair_name((gi, gj))] = _check_transitions_directly(
                gj, r, vy, trans[k], alphas, params, tol, rng
            )

    ds = xr.Dataset(
        data_vars={
            "steps": (("gait", "point"), steps),
            "steps_interp": (("gait", "point"), steps_interp),
            "viability": (("gait", "point"), width),
            "viability_alpha_min": (("gait", "point"), wmin),
            "viability_alpha_max": (("gait", "point"), wmax),
            "alpha_to_stable": (("gait", "point"), a_stable),
            "vy_after_stable_step": (("gait", "point"), vy_stable),
            "transition_alpha": (("pair", "point"), trans),
        },
        coords={
            "gait": ("gait", list(GAITS)),
            "pair": ("pair", [pair_name(p) for p in PAIRS]),
            "r": ("point", r),
            "vy": ("point", vy),
            "r_hat": ("point", np.asarray(mesh["r_hat"].values, dtype=np.float64)),
            "vy_hat": ("point", np.asarray(mesh["vy_hat"].values, dtype=np.float64)),
        },
        attrs={
            "title": "Region analyses of the section S (finite stability, viability, transitions)",
            "max_steps": np.int32(max_steps),
            "stable_vy_tol": STABLE_VY_TOL,
            "transition_viability": TRANSITION_VIABILITY,
            "transition_min_steps": np.int32(TRANSITION_MIN_STEPS),
            "alpha_min": float(alphas[0]),
            "alpha_max": float(alphas[-1]),
            "n_alpha": np.int32(alphas.size),
        },
    )
    ds = apply_cf_attrs(ds)
    for key in ("equal_fraction", "within_one_fraction", "mean_difference"):
        ds["steps_interp"].attrs[f"agreement_{key}"] = np.array(
            [agreement[g][key] for g in GAITS], dtype=np.float64
        )
    ds["transition_alpha"].attrs["direct_check_confirmed"] = np.array(
        [checks[pair_name(p)][0] for p in PAIRS], dtype=np.int32
    )
    ds["transition_alpha"].attrs["direct_check_sampled"] = np.array(
        [checks[pair_name(p)][1] for p in PAIRS], dtype=np.int32
    )
    return ds
