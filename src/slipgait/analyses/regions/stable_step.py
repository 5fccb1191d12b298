"""One step to the stable set: an angle that maps a point into |vy| < STABLE_VY_TOL.

See :mod:`slipgait.analyses.regions` for the definition (candidates on the grid, the choice in
the longest viable run, Illinois regula falsi refinement by direct simulation).
"""

from __future__ import annotations

import numba
import numpy as np

from slipgait.analyses.terms import STABLE_VY_TOL
from slipgait.analyses.windows import check_grid
from slipgait.maps import step_arrays
from slipgait.params import Params, Tolerances
from slipgait.vocabulary import is_success

__all__ = ["one_step_to_stable", "refine_stable_alpha", "select_stable_brackets"]

_REFINE_VY_TOL = 1e-9  # [m/s]
_REFINE_ALPHA_TOL = 1e-10  # [degree]
_REFINE_MAX_ITER = 60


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
    check_grid(alphas)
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
    params: Params,
    tol: Tolerances,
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
        ok = is_success(res["outcome"]) & np.isfinite(fc)
        better = ok & (np.abs(fc) < np.abs(best_vy[idx]))
        best_alpha[idx[better]] = c[better]
        best_vy[idx[better]] = fc[better]
        # failed trial: stop refining this point
        active[idx[~ok]] = False
        new_a, new_fa, new_b, new_fb, side[idx] = _illinois_update(
            ok, c, fc, ai, fai, bi, fbi, side[idx]
        )
        a[idx], fa[idx], b[idx], fb[idx] = new_a, new_fa, new_b, new_fb
        done = (np.abs(best_vy[idx]) <= _REFINE_VY_TOL) | (new_b - new_a <= _REFINE_ALPHA_TOL)
        active[idx[done]] = False
    keep = np.abs(best_vy) < vy_tol
    return np.where(keep, best_alpha, np.nan), np.where(keep, best_vy, np.nan)


def _illinois_update(ok, c, fc, ai, fai, bi, fbi, s):
    """New bracket [a, b], end values and kept side after a trial at c (Illinois rule)."""
    same_as_a = ok & ((fc > 0) == (fai > 0))
    new_a = np.where(same_as_a, c, ai)
    new_fa = np.where(same_as_a, fc, fai)
    new_b = np.where(ok & ~same_as_a, c, bi)
    new_fb = np.where(ok & ~same_as_a, fc, fbi)
    # Illinois modification: halve the retained end's value when it is kept twice
    keep_b_twice = ok & same_as_a & (s == 1)
    keep_a_twice = ok & ~same_as_a & (s == -1)
    new_fb = np.where(keep_b_twice, 0.5 * new_fb, new_fb)
    new_fa = np.where(keep_a_twice, 0.5 * new_fa, new_fa)
    side = np.where(ok, np.where(same_as_a, 1, -1), s).astype(np.int8)
    return new_a, new_fa, new_b, new_fb, side


def one_step_to_stable(
    gait: str,
    r: np.ndarray,
    vy: np.ndarray,
    alphas_deg: np.ndarray,
    success: np.ndarray,
    vy_image: np.ndarray,
    params: Params,
    tol: Tolerances,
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
