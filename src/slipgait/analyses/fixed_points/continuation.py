"""Continuation of the symmetric fixed points over a grid of angles, and the stable ranges.

:func:`fixed_point_curves` repeats the root search (:mod:`.roots`) on a grid of angles and
joins the fixed points of neighbouring angles into branches (nearest predicted r). On each
branch the angle where stability changes is refined by bisection in alpha (to
:data:`ALPHA_BISECTION_TOL`), using a local root search around the branch; where a stable
stretch ends because the branch ends (the fixed point ceases to exist), the end of existence
is bisected instead. A local minimum of rho on a branch with rho < 1 +
:data:`SUBGRID_RHO_MARGIN` that is not stable on the grid is searched between the grid angles
for a stable window narrower than the grid spacing.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import minimize_scalar

from slipgait.analyses.fixed_points.jacobian import JACOBIAN_TOL, spectral_radius
from slipgait.analyses.fixed_points.roots import (
    FixedPoint,
    diameter_grid,
    local_fixed_point,
    make_fixed_point,
    roots_on_grid,
)
from slipgait.maps import step_arrays
from slipgait.params import Params, Tolerances, check_alpha_deg, check_gait
from slipgait.vocabulary import GAITS

__all__ = [
    "ALPHA_BISECTION_TOL",
    "SUBGRID_RHO_MARGIN",
    "FixedPointCurves",
    "StableRange",
    "fixed_point_curves",
]

#: Bisection in alpha of a change of stability stops at this bracket width [degree].
ALPHA_BISECTION_TOL = 1e-9
#: A grid-local minimum of the spectral radius below 1 + this is searched for a sub-grid
#: stable window [-].
SUBGRID_RHO_MARGIN = 0.2


@dataclass(frozen=True)
class StableRange:
    """An interval of angles on which a gait has a linearly stable symmetric fixed point.

    Attributes
    ----------
    gait : str
        Gait.
    branch : int
        Branch index in :class:`FixedPointCurves`.
    alpha_min, alpha_max : float
        Ends of the interval [degree], refined by bisection.
    end_kinds : tuple of str
        How each end was found: ``"eigenvalue"`` (an eigenvalue crosses the unit circle),
        ``"existence"`` (the fixed point ceases to exist), ``"grid"`` (the end of the angle
        grid; the interval may continue beyond).
    """

    gait: str
    branch: int
    alpha_min: float
    alpha_max: float
    end_kinds: tuple[str, str]

    @property
    def width(self) -> float:
        """alpha_max - alpha_min [degree]."""
        return self.alpha_max - self.alpha_min

    def as_dict(self) -> dict:
        """Plain dict (numbers, strings and lists)."""
        return {
            "gait": self.gait,
            "branch": self.branch,
            "alpha_min": self.alpha_min,
            "alpha_max": self.alpha_max,
            "width": self.width,
            "end_kinds": list(self.end_kinds),
        }


@dataclass
class FixedPointCurves:
    """Fixed points of the gait maps over a grid of angles, joined into branches.

    Attributes
    ----------
    alphas : numpy.ndarray
        Angle grid (n_alpha,) [degree].
    gaits : tuple of str
        Gaits, in the order of the first axis of the arrays.
    r : numpy.ndarray
        r* (gait, branch, alpha) [m]; NaN where the branch has no fixed point.
    eigenvalues : numpy.ndarray
        complex (gait, branch, alpha, 2), largest modulus first.
    stable : numpy.ndarray
        bool (gait, branch, alpha).
    n_fixed_points : numpy.ndarray
        int (gait, alpha): fixed points found at each angle.
    ranges : dict
        gait -> list of :class:`StableRange`.
    min_spectral_radius : dict
        gait -> (rho_min, alpha) over all grid fixed points (NaN, NaN if there is none).
    n_grid : int
        Points of the diameter scanned per angle.
    """

    alphas: NDArray
    gaits: tuple[str, ...]
    r: NDArray
    eigenvalues: NDArray
    stable: NDArray
    n_fixed_points: NDArray
    ranges: dict
    min_spectral_radius: dict
    n_grid: int

    def spectral_radius(self) -> NDArray:
        """rho (gait, branch, alpha) [-]."""
        return spectral_radius(self.eigenvalues)

    def summary(self) -> dict:
        """Self-stable ranges and the smallest spectral radius per gait (NaN where none)."""
        out = {}
        for g in self.gaits:
            rho, at = self.min_spectral_radius[g]
            rs = self.ranges[g]
            out[g] = {
                "stable_ranges": [x.as_dict() for x in rs],
                "stable_width": float(sum(x.width for x in rs)),
                "min_spectral_radius": rho,
                "min_spectral_radius_alpha": at,
                "alpha_with_fixed_points": _span(
                    self.alphas, self.n_fixed_points[self.gaits.index(g)]
                ),
            }
        return out


def _span(alphas: NDArray, counts: NDArray) -> list[float] | None:
    idx = np.flatnonzero(counts > 0)
    if idx.size == 0:
        return None
    return [float(alphas[idx[0]]), float(alphas[idx[-1]])]


def _scan_many(gait, alphas, r, params, tol, chunk=400_000):
    """vy' and outcome on the grid (n_alpha, n_r), in chunks of angles."""
    n_a, n_r = alphas.size, r.size
    vy = np.empty((n_a, n_r))
    outcome = np.empty((n_a, n_r), dtype=np.int8)
    per = max(1, chunk // max(n_r, 1))
    for start in range(0, n_a, per):
        stop = min(start + per, n_a)
        aa = np.repeat(alphas[start:stop], n_r)
        rr = np.tile(r, stop - start)
        res = step_arrays(gait, rr, np.zeros_like(rr), aa, params, tol)
        vy[start:stop] = res["vy"].reshape(stop - start, n_r)
        outcome[start:stop] = res["outcome"].reshape(stop - start, n_r)
    return vy, outcome


def _track_branches(alphas, points_per_alpha, match_tol):
    """Assign the fixed points of each angle to branches; returns list of {alpha_index: fp}."""
    branches: list[dict[int, FixedPoint]] = []
    open_branches: list[int] = []
    for i in range(alphas.size):
        pts = points_per_alpha[i]
        predictions = []
        for b in open_branches:
            hist = branches[b]
            r1 = hist[i - 1].r
            # linear extrapolation from the last two angles where the branch has both
            r_pred = 2.0 * r1 - hist[i - 2].r if (i - 2) in hist else r1
            predictions.append((b, r_pred))
        pairs = sorted(
            (abs(fp.r - r_pred), k, b)
            for k, fp in enumerate(pts)
            for b, r_pred in predictions
            if abs(fp.r - r_pred) < match_tol
        )
        used_pts, used_br = set(), set()
        new_open = []
        for _, k, b in pairs:
            if k in used_pts or b in used_br:
                continue
            branches[b][i] = pts[k]
            used_pts.add(k)
            used_br.add(b)
            new_open.append(b)
        for k, fp in enumerate(pts):
            if k not in used_pts:
                branches.append({i: fp})
                new_open.append(len(branches) - 1)
        open_branches = new_open
    return branches


def _bisect_change(gait, a_in, fp_in, a_out, fp_out, params, tol, jac_tol):
    """Bisect between a stable fixed point at a_in and an unstable or absent one at a_out.

    Returns the last angle [degree] found stable next to the change, and the kind of the change
    at the closest angle found outside: "eigenvalue" (an unstable fixed point) or "existence"
    (no fixed point near the branch).
    """
    kind = "existence" if fp_out is None else "eigenvalue"
    half_width = max(4.0 * abs(fp_in.r - fp_out.r) if fp_out is not None else 0.0, 2e-3)
    lo, hi, fp_lo = a_in, a_out, fp_in
    while abs(hi - lo) > ALPHA_BISECTION_TOL:
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break
        fp = local_fixed_point(gait, mid, fp_lo.r, half_width, params, tol, jac_tol)
        if fp is not None and fp.stable:
            lo, fp_lo = mid, fp
        else:
            hi = mid
            kind = "existence" if fp is None else "eigenvalue"
        half_width = max(min(half_width, 10.0 * abs(hi - lo)), 1e-6)
    return lo, kind


def _neighbours(idx: list[int], k: int) -> tuple[int | None, int | None]:
    """Grid neighbours of the k-th angle index of a branch (None where the branch skips)."""
    i = idx[k]
    left = idx[k - 1] if k > 0 and idx[k - 1] == i - 1 else None
    right = idx[k + 1] if k + 1 < len(idx) and idx[k + 1] == i + 1 else None
    return left, right


def _subgrid_windows(gait, alphas, fps, rho, params, tol, jac_tol):
    """Stable windows narrower than the grid next to grid-local minima of rho below 1 + margin."""
    idx = sorted(fps)
    found = []
    for k, i in enumerate(idx):
        if fps[i].stable or not rho[i] < 1.0 + SUBGRID_RHO_MARGIN:
            continue
        left, right = _neighbours(idx, k)
        if (left is not None and rho[left] < rho[i]) or (right is not None and rho[right] < rho[i]):
            continue
        a_lo = alphas[left] if left is not None else alphas[i]
        a_hi = alphas[right] if right is not None else alphas[i]
        if a_hi <= a_lo:
            continue
        r_ref = fps[i].r

        def rho_at(a, r_ref=r_ref):
            fp = local_fixed_point(gait, a, r_ref, 2e-3, params, tol, jac_tol)
            return (fp.spectral_radius if fp is not None else np.inf), fp

        opt = minimize_scalar(
            lambda a: rho_at(a)[0],
            bounds=(a_lo, a_hi),
            method="bounded",
            options={"xatol": 1e-9},
        )
        _, fp = rho_at(float(opt.x))
        if fp is not None and fp.stable:
            found.append((float(opt.x), fp, a_lo, a_hi))
    return found


def _ranges_of_branch(gait, b, alphas, fps, params, tol, jac_tol):
    """Stable intervals of one branch with refined ends."""
    out = []
    idx = sorted(fps)
    i = 0
    while i < len(idx):
        if not fps[idx[i]].stable:
            i += 1
            continue
        j = i
        while j + 1 < len(idx) and idx[j + 1] == idx[j] + 1 and fps[idx[j + 1]].stable:
            j += 1
        ends = []
        for end, step_dir in ((idx[i], -1), (idx[j], +1)):
            nb = end + step_dir
            if nb < 0 or nb >= alphas.size:
                ends.append((float(alphas[end]), "grid"))
                continue
            ends.append(
                _bisect_change(
                    gait,
                    float(alphas[end]),
                    fps[end],
                    float(alphas[nb]),
                    fps.get(nb),
                    params,
                    tol,
                    jac_tol,
                )
            )
        out.append(StableRange(gait, b, ends[0][0], ends[1][0], (ends[0][1], ends[1][1])))
        i = j + 1
    return out


def _runs(idx: list[int]) -> list[list[int]]:
    runs: list[list[int]] = []
    for i in idx:
        if runs and runs[-1][-1] == i - 1:
            runs[-1].append(i)
        else:
            runs.append([i])
    return runs


def _check_alphas(alphas_deg: Sequence[float] | NDArray) -> NDArray:
    alphas = np.asarray(alphas_deg, dtype=float)
    if alphas.ndim != 1 or alphas.size < 1:
        raise ValueError(f"alphas must be a non-empty 1-D grid, got shape {alphas.shape}")
    for a in alphas:
        check_alpha_deg(a)
    if alphas.size > 1 and not np.all(np.diff(alphas) > 0):
        raise ValueError("alphas must be strictly increasing")
    return alphas


def _gait_branches(g, alphas, r_grid, params, tol, jac_tol, match_tol):
    """Fixed points of one gait at every grid angle, joined into branches; counts per angle."""
    vy, outcome = _scan_many(g, alphas, r_grid, params, tol)
    pts = []
    counts = np.zeros(alphas.size, dtype=np.int16)
    for i, a in enumerate(alphas):
        roots = roots_on_grid(g, float(a), r_grid, outcome[i], vy[i], params, tol)
        fps = [make_fixed_point(g, float(a), x, params, tol, jac_tol) for x in roots]
        fps = sorted((fp for fp in fps if fp is not None), key=lambda fp: fp.r)
        pts.append(fps)
        counts[i] = len(fps)
    return _track_branches(alphas, pts, match_tol), counts


def _gait_ranges(g, alphas, branches, refine, params, tol, jac_tol):
    """Stable ranges of one gait's branches and its smallest spectral radius (rho, alpha)."""
    rg: list[StableRange] = []
    best = (math.nan, math.nan)
    for b, fps in enumerate(branches):
        rho = {i: fp.spectral_radius for i, fp in fps.items()}
        for i, value in rho.items():
            if np.isfinite(value) and not (value >= best[0]):
                best = (float(value), float(alphas[i]))
        if not refine:
            idx = sorted(i for i, fp in fps.items() if fp.stable)
            for run in _runs(idx):
                a_lo, a_hi = float(alphas[run[0]]), float(alphas[run[-1]])
                rg.append(StableRange(g, b, a_lo, a_hi, ("grid", "grid")))
            continue
        rg.extend(_ranges_of_branch(g, b, alphas, fps, params, tol, jac_tol))
        for a_min, fp, a_lo, a_hi in _subgrid_windows(g, alphas, fps, rho, params, tol, jac_tol):
            lo, k_lo = _bisect_change(g, a_min, fp, a_lo, None, params, tol, jac_tol)
            hi, k_hi = _bisect_change(g, a_min, fp, a_hi, None, params, tol, jac_tol)
            rg.append(StableRange(g, b, lo, hi, (k_lo, k_hi)))
            if fp.spectral_radius < best[0]:
                best = (fp.spectral_radius, a_min)
    return sorted(rg, key=lambda x: x.alpha_min), best


def _curve_arrays(per_gait, n_alpha: int):
    """r*, eigenvalues and stability (gait, branch, alpha[, eig]) of the branches."""
    n_gait = len(per_gait)
    n_branch = max([len(b) for b in per_gait] + [1])
    r = np.full((n_gait, n_branch, n_alpha), np.nan)
    eig = np.full((n_gait, n_branch, n_alpha, 2), np.nan + 0j)
    stable = np.zeros((n_gait, n_branch, n_alpha), dtype=bool)
    for gi, branches in enumerate(per_gait):
        for b, fps in enumerate(branches):
            for i, fp in fps.items():
                r[gi, b, i] = fp.r
                eig[gi, b, i] = fp.eigenvalues
                stable[gi, b, i] = fp.stable
    return r, eig, stable


def fixed_point_curves(
    alphas_deg: Sequence[float] | NDArray,
    gaits: Sequence[str] = GAITS,
    params: Params | None = None,
    tol: Tolerances | None = None,
    n_grid: int = 1001,
    jacobian_tol: Tolerances | None = None,
    refine: bool = True,
) -> FixedPointCurves:
    """Continuation of the symmetric fixed points of each gait over a grid of angles.

    Parameters
    ----------
    alphas_deg : array_like
        Strictly increasing angle grid [degree], in (0, 90].
    gaits : sequence of {"R", "W", "GR"}
        Gaits to follow.
    params : Params, optional
        Model parameters and energy.
    tol : Tolerances, optional
        Integrator tolerances of the root search.
    n_grid : int, optional
        Points of the diameter scanned per angle [-].
    jacobian_tol : Tolerances, optional
        Tolerances of the Jacobian's steps.
    refine : bool, optional
        Refine the ends of the stable ranges by bisection and search sub-grid stable windows
        (otherwise the ranges are the grid angles where the fixed point is stable).

    Returns
    -------
    FixedPointCurves

    Raises
    ------
    ValueError
        On a bad grid or gait.
    """
    params = params or Params()
    tol = tol or Tolerances()
    jac_tol = jacobian_tol or JACOBIAN_TOL
    alphas = _check_alphas(alphas_deg)
    gaits = tuple(check_gait(g) for g in gaits)
    r_grid = diameter_grid(params, n_grid)
    # two fixed points of neighbouring angles join a branch if this close [m]
    match_tol = max(20.0 * float(np.max(np.diff(r_grid))), 2e-3)
    per_gait = []
    ranges: dict[str, list[StableRange]] = {}
    min_rho: dict[str, tuple[float, float]] = {}
    counts = np.zeros((len(gaits), alphas.size), dtype=np.int16)
    for gi, g in enumerate(gaits):
        branches, counts[gi] = _gait_branches(g, alphas, r_grid, params, tol, jac_tol, match_tol)
        per_gait.append(branches)
        ranges[g], min_rho[g] = _gait_ranges(g, alphas, branches, refine, params, tol, jac_tol)
    r, eig, stable = _curve_arrays(per_gait, alphas.size)
    return FixedPointCurves(
        alphas=alphas,
        gaits=gaits,
        r=r,
        eigenvalues=eig,
        stable=stable,
        n_fixed_points=counts,
        ranges=ranges,
        min_spectral_radius=min_rho,
        n_grid=int(n_grid),
    )
