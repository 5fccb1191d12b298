"""Symmetric fixed points of the one-step maps and their linear stability.

The maps R_alpha, W_alpha and GR_alpha act on the section S at fixed energy, a disk in
(r, vy). A trajectory through a point (r, 0) of S is symmetric under time reversal combined
with the mirror x -> -x, so a point (r, 0) whose image also has vy = 0 is either a fixed point
(image r' = r) or one point of a symmetric period-two orbit (r' != r). The *symmetric* fixed
points are therefore the roots r of vy'(r; alpha) = 0 on the diameter vy = 0 of the disk with
r' = r.

Method (the exact choices; the book repeats them)
-------------------------------------------------
Roots
    vy' is evaluated with :func:`slipgait.step_arrays` on ``n_grid`` points of the diameter,
    uniform in the stereographic coordinate u (below), which spaces them finer near the rim;
    points with r >= r0 are left out (no stance there). Every pair of neighbouring successful
    grid points with a sign change of vy' is refined with Brent's method
    (:func:`scipy.optimize.brentq`, xtol 1e-15 m) on single steps. A root whose image has
    |r' - r| > :data:`FIXED_POINT_R_TOL` is a period-two point and is not returned. Two fixed
    points closer than the grid spacing (next to a fold) can be missed.
Jacobian
    Central finite differences of the map in the *stereographic* chart of the energy
    hemisphere, (u, w) = L (r_hat, vy_hat) / (L + vx_hat): the hat coordinates (r_hat, vy_hat)
    have a square-root singularity at the rim of the disk (vx = 0), where the running fixed
    points lie for alpha near 90 degree; the stereographic chart is smooth up to and including
    the rim, and the eigenvalues of the linearised map do not depend on the chart. Step
    h = :data:`JACOBIAN_STEP` * L in u and w, steps at the tighter tolerances
    :data:`JACOBIAN_TOL`; where a perturbed step fails (a fixed point next to an outcome
    boundary) the derivative is the one-sided second-order difference on the side that
    succeeds, and NaN if neither side does. The Jacobian in (r, vy) is obtained from the
    stereographic one by the chain rule.
Stability
    ``stable``: every eigenvalue has modulus below 1 (the spectral radius rho < 1).
Continuation
    :func:`fixed_point_curves` repeats the root search on a grid of angles and joins the
    fixed points of neighbouring angles into branches (nearest predicted r). On each branch the
    angle where stability changes is refined by bisection in alpha (to
    :data:`ALPHA_BISECTION_TOL`), using a local root search around the branch; where a stable
    stretch ends because the branch ends (the fixed point ceases to exist), the end of
    existence is bisected instead. A local minimum of rho on a branch with rho < 1 +
    :data:`SUBGRID_RHO_MARGIN` that is not stable on the grid is searched between the grid
    angles for a stable window narrower than the grid spacing.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq, minimize_scalar

from slipgait.maps import step, step_arrays
from slipgait.params import GAITS, Params, Tolerances, check_alpha_deg, check_gait

__all__ = [
    "ALPHA_BISECTION_TOL",
    "DEFAULT_GRID",
    "FIXED_POINT_R_TOL",
    "JACOBIAN_STEP",
    "JACOBIAN_TOL",
    "FixedPoint",
    "FixedPointCurves",
    "StableRange",
    "find_fixed_points",
    "fixed_point_at_radius",
    "fixed_point_curves",
    "fixed_points_dataset",
    "map_jacobian",
    "plot_fixed_points",
    "section_from_stereo",
    "stereo_from_section",
]

#: Points on the diameter vy = 0 scanned for sign changes of vy' [-].
DEFAULT_GRID = 2001
#: Largest |r' - r| [m] of a root of vy' that counts as a fixed point (else: period two).
FIXED_POINT_R_TOL = 1e-7
#: Finite-difference step of the Jacobian, relative to the disk radius L [-].
JACOBIAN_STEP = 1e-5
#: Integrator tolerances of the steps that enter the Jacobian.
JACOBIAN_TOL = Tolerances(rtol=1e-12, atol=1e-14)
#: Bisection in alpha of a change of stability stops at this bracket width [degree].
ALPHA_BISECTION_TOL = 1e-9
#: A grid-local minimum of the spectral radius below 1 + this is searched for a sub-grid
#: stable window [-].
SUBGRID_RHO_MARGIN = 0.2

_XTOL = 1e-15  # [m]
_RTOL = 4.0 * np.finfo(float).eps


# --------------------------------------------------------------------------------------------
# stereographic chart of the energy hemisphere


def stereo_from_section(
    params: Params, r: NDArray | float, vy: NDArray | float
) -> tuple[NDArray, NDArray]:
    """Stereographic coordinates (u, w) [m] of section points (r [m], vy [m/s]).

    The section point is the point (r_hat, vy_hat, vx_hat) of the hemisphere of radius L with
    vx_hat >= 0; it is projected from the pole vx_hat = -L onto the disk of radius L:
    (u, w) = L (r_hat, vy_hat) / (L + vx_hat). The chart is smooth on the closed hemisphere.
    """
    r_hat, vy_hat = params.to_hat(r, vy)
    big_l = params.L
    q = np.sqrt(np.maximum(big_l**2 - r_hat**2 - vy_hat**2, 0.0))
    return big_l * r_hat / (big_l + q), big_l * vy_hat / (big_l + q)


def section_from_stereo(
    params: Params, u: NDArray | float, w: NDArray | float
) -> tuple[NDArray, NDArray]:
    """Section point (r [m], vy [m/s]) of the stereographic coordinates (u, w) [m]."""
    u = np.asarray(u, dtype=float)
    w = np.asarray(w, dtype=float)
    big_l2 = params.L**2
    s = u * u + w * w
    r_hat = 2.0 * big_l2 * u / (big_l2 + s)
    vy_hat = 2.0 * big_l2 * w / (big_l2 + s)
    return params.from_hat(r_hat, vy_hat)


def _stereo_derivative(params: Params, r: float, vy: float) -> NDArray:
    """d(u, w)/d(r, vy) at a section point (inf/NaN on the rim)."""
    r_hat, vy_hat = params.to_hat(r, vy)
    big_l = params.L
    q = math.sqrt(max(big_l**2 - float(r_hat) ** 2 - float(vy_hat) ** 2, 0.0))
    v = np.array([float(r_hat), float(vy_hat)])
    with np.errstate(divide="ignore", invalid="ignore"):
        a = big_l / (big_l + q) * np.eye(2) + big_l / (q * (big_l + q) ** 2) * np.outer(v, v)
    return a @ np.diag([1.0, 1.0 / params.omega])


# --------------------------------------------------------------------------------------------
# Jacobian


def map_jacobian(
    gait: str,
    r: float,
    vy: float,
    alpha_deg: float,
    params: Params | None = None,
    tol: Tolerances | None = None,
    h: float = JACOBIAN_STEP,
) -> tuple[NDArray, NDArray]:
    """Jacobian of one ``gait`` step at (r, vy) and its eigenvalues, by finite differences.

    Parameters
    ----------
    gait : {"R", "W", "GR"}
        Gait map.
    r, vy : float
        Section point [m, m/s].
    alpha_deg : float
        Angle of attack [degree].
    params : Params, optional
        Model parameters (default: paper Table I).
    tol : Tolerances, optional
        Integrator tolerances of the perturbed steps (default :data:`JACOBIAN_TOL`).
    h : float, optional
        Step in the stereographic coordinates, relative to L [-].

    Returns
    -------
    jacobian : numpy.ndarray
        2 x 2 matrix d(r', vy')/d(r, vy) (rows r', vy'; columns r [m], vy [m/s]); NaN where a
        derivative could not be formed, or on the rim of the disk.
    eigenvalues : numpy.ndarray
        The two eigenvalues (complex), largest modulus first; NaN if the Jacobian has NaN.
        Computed from the stereographic Jacobian; equal to those of ``jacobian`` at a fixed
        point (the two are similar matrices there).
    """
    params = params or Params()
    tol = tol or JACOBIAN_TOL
    gait = check_gait(gait)
    alpha = check_alpha_deg(alpha_deg)
    hh = float(h) * params.L
    u0, w0 = (float(x) for x in stereo_from_section(params, r, vy))
    offsets = np.array([-2.0, -1.0, 1.0, 2.0]) * hh
    us = np.concatenate([[u0], u0 + offsets, np.full(4, u0)])
    ws = np.concatenate([[w0], np.full(4, w0), w0 + offsets])
    rs, vys = section_from_stereo(params, us, ws)
    res = step_arrays(gait, rs, vys, np.full(us.size, alpha), params, tol)
    ok = (res["outcome"] == 0) & np.isfinite(res["r"]) & np.isfinite(res["vy"])
    img = np.stack(stereo_from_section(params, res["r"], res["vy"]), axis=1)
    img[~ok] = np.nan
    j_st = np.full((2, 2), np.nan)
    for col, base in ((0, 1), (1, 5)):
        m2, m1, p1, p2 = (img[base + k] for k in range(4))
        oks = [ok[base + k] for k in range(4)]
        if oks[1] and oks[2]:
            j_st[:, col] = (p1 - m1) / (2.0 * hh)
        elif ok[0] and oks[2] and oks[3]:
            j_st[:, col] = (-3.0 * img[0] + 4.0 * p1 - p2) / (2.0 * hh)
        elif ok[0] and oks[0] and oks[1]:
            j_st[:, col] = (3.0 * img[0] - 4.0 * m1 + m2) / (2.0 * hh)
    if not np.all(np.isfinite(j_st)):
        return np.full((2, 2), np.nan), np.full(2, np.nan + 0j)
    eig = np.linalg.eigvals(j_st)
    eig = eig[np.argsort(-np.abs(eig), kind="stable")]
    t_in = _stereo_derivative(params, r, vy)
    if ok[0]:
        t_out = _stereo_derivative(params, float(res["r"][0]), float(res["vy"][0]))
    else:
        t_out = np.full((2, 2), np.nan)
    with np.errstate(invalid="ignore", divide="ignore"):
        if np.all(np.isfinite(t_out)) and np.all(np.isfinite(t_in)):
            jac = np.linalg.solve(t_out, j_st @ t_in)
        else:
            jac = np.full((2, 2), np.nan)
    return jac, eig.astype(complex)


# --------------------------------------------------------------------------------------------
# one angle


@dataclass(frozen=True)
class FixedPoint:
    """A symmetric fixed point (r, 0) of a gait map.

    Attributes
    ----------
    gait : str
        "R", "W" or "GR".
    alpha : float
        Angle of attack [degree].
    r, vy : float
        The fixed point on S [m, m/s] (vy = 0 by construction).
    vx : float
        Forward speed on S [m/s].
    residual : float
        |P(x) - x| in (r [m], vy [m/s]) at the integrator's tolerances.
    jacobian : numpy.ndarray
        2 x 2 Jacobian d(r', vy')/d(r, vy) (NaN on the rim).
    eigenvalues : numpy.ndarray
        Complex eigenvalues, largest modulus first.
    stable : bool
        All eigenvalues inside the unit circle (False if they are unknown).
    step_time, step_length : float
        Period [s] and length [m] of the periodic step.
    """

    gait: str
    alpha: float
    r: float
    vy: float
    vx: float
    residual: float
    jacobian: NDArray = field(repr=False)
    eigenvalues: NDArray
    stable: bool
    step_time: float
    step_length: float

    @property
    def spectral_radius(self) -> float:
        """Largest eigenvalue modulus [-] (NaN if unknown)."""
        return float(np.max(np.abs(self.eigenvalues)))

    def as_dict(self) -> dict:
        """JSON-ready dict; eigenvalues as [re, im] pairs."""
        return {
            "gait": self.gait,
            "alpha": self.alpha,
            "r": self.r,
            "vy": self.vy,
            "vx": self.vx,
            "residual": self.residual,
            "eigenvalues": [[float(e.real), float(e.imag)] for e in self.eigenvalues],
            "spectral_radius": self.spectral_radius,
            "stable": bool(self.stable),
            "jacobian": [[float(x) for x in row] for row in self.jacobian],
            "step_time": self.step_time,
            "step_length": self.step_length,
        }


def _diameter_grid(params: Params, n_grid: int) -> NDArray:
    """r of ``n_grid`` points of the diameter vy = 0, uniform in u, rim and r >= r0 left out."""
    if int(n_grid) != n_grid or n_grid < 3:
        raise ValueError(f"n_grid must be an integer >= 3, got {n_grid!r}")
    big_l = params.L
    u = np.linspace(-big_l, big_l, int(n_grid))[1:-1]
    r, _ = section_from_stereo(params, u, np.zeros_like(u))
    return np.asarray(r)[np.asarray(r) < params.r0]


class _StepFailed(Exception):
    pass


def _vy_image(gait: str, alpha: float, params: Params, tol: Tolerances):
    def f(r: float) -> float:
        res = step(gait, r, 0.0, alpha, params, tol)
        if not res.ok:
            raise _StepFailed
        return res.vy

    return f


def _brackets(r: NDArray, outcome: NDArray, vy_img: NDArray) -> list[tuple[int, int]]:
    ok = (outcome == 0) & np.isfinite(vy_img)
    v = np.where(ok, vy_img, np.nan)
    out = []
    exact = np.flatnonzero(ok & (v == 0.0))
    out.extend((int(i), int(i)) for i in exact)
    with np.errstate(invalid="ignore"):
        change = ok[:-1] & ok[1:] & (np.sign(v[:-1]) * np.sign(v[1:]) < 0)
    out.extend((int(i), int(i) + 1) for i in np.flatnonzero(change))
    return sorted(out)


def _root_in(gait, alpha, lo, hi, params, tol) -> float | None:
    if lo == hi:
        return float(lo)
    try:
        return float(brentq(_vy_image(gait, alpha, params, tol), lo, hi, xtol=_XTOL, rtol=_RTOL))
    except _StepFailed:
        return None


def _make_fixed_point(
    gait: str, alpha: float, r_star: float, params: Params, tol: Tolerances, jac_tol: Tolerances
) -> FixedPoint | None:
    res = step(gait, r_star, 0.0, alpha, params, tol)
    if not res.ok or abs(res.r - r_star) > FIXED_POINT_R_TOL:
        return None
    jac, eig = map_jacobian(gait, r_star, 0.0, alpha, params, jac_tol)
    rho = float(np.max(np.abs(eig)))
    return FixedPoint(
        gait=gait,
        alpha=float(alpha),
        r=float(r_star),
        vy=0.0,
        vx=float(params.vx_on_section(r_star, 0.0)),
        residual=float(math.hypot(res.r - r_star, res.vy)),
        jacobian=jac,
        eigenvalues=eig,
        stable=bool(np.isfinite(rho) and rho < 1.0),
        step_time=float(res.step_time),
        step_length=float(res.step_length),
    )


def _roots_on_grid(gait, alpha, r, outcome, vy_img, params, tol) -> list[float]:
    roots = []
    for i, j in _brackets(r, outcome, vy_img):
        root = _root_in(gait, alpha, float(r[i]), float(r[j]), params, tol)
        if root is not None and not any(abs(root - x) < 1e-12 for x in roots):
            roots.append(root)
    return roots


def find_fixed_points(
    gait: str,
    alpha_deg: float,
    params: Params | None = None,
    tol: Tolerances | None = None,
    n_grid: int = DEFAULT_GRID,
    jacobian_tol: Tolerances | None = None,
) -> list[FixedPoint]:
    """Symmetric fixed points of one gait map at one angle of attack.

    Parameters
    ----------
    gait : {"R", "W", "GR"}
        Gait map.
    alpha_deg : float
        Angle of attack [degree], in (0, 90].
    params : Params, optional
        Model parameters and energy (default: paper Table I).
    tol : Tolerances, optional
        Integrator tolerances of the root search.
    n_grid : int, optional
        Points of the diameter vy = 0 scanned for sign changes of vy' [-].
    jacobian_tol : Tolerances, optional
        Tolerances of the Jacobian's steps (default :data:`JACOBIAN_TOL`).

    Returns
    -------
    list of FixedPoint
        Sorted by r; empty if there is none.

    Raises
    ------
    ValueError
        Unknown gait, alpha out of (0, 90], or a bad ``n_grid``.
    """
    params = params or Params()
    tol = tol or Tolerances()
    jac_tol = jacobian_tol or JACOBIAN_TOL
    gait = check_gait(gait)
    alpha = check_alpha_deg(alpha_deg)
    r = _diameter_grid(params, n_grid)
    res = step_arrays(gait, r, np.zeros_like(r), np.full(r.size, alpha), params, tol)
    found = []
    for root in _roots_on_grid(gait, alpha, r, res["outcome"], res["vy"], params, tol):
        fp = _make_fixed_point(gait, alpha, root, params, tol, jac_tol)
        if fp is not None:
            found.append(fp)
    return sorted(found, key=lambda fp: fp.r)


def fixed_point_at_radius(
    gait: str,
    r: float,
    alpha_lo: float,
    alpha_hi: float,
    params: Params | None = None,
    tol: Tolerances | None = None,
) -> float | None:
    """Angle in [alpha_lo, alpha_hi] at which (r, 0) is a fixed point of the gait map.

    Solves vy'(r, 0; alpha) = 0 in alpha by Brent's method; the two ends must give a sign
    change of vy'. Returns None if they do not, if a step inside fails, or if the root is a
    period-two point.

    Parameters
    ----------
    gait : {"R", "W", "GR"}
        Gait map.
    r : float
        Leg length of the fixed point on S [m].
    alpha_lo, alpha_hi : float
        Bracket of the angle [degree].
    params : Params, optional
        Model parameters.
    tol : Tolerances, optional
        Integrator tolerances.

    Returns
    -------
    float or None
        The angle [degree].
    """
    params = params or Params()
    tol = tol or Tolerances()
    gait = check_gait(gait)

    def f(alpha: float) -> float:
        res = step(gait, r, 0.0, alpha, params, tol)
        if not res.ok:
            raise _StepFailed
        return res.vy

    try:
        fa, fb = f(alpha_lo), f(alpha_hi)
        if fa == 0.0:
            alpha = alpha_lo
        elif fb == 0.0:
            alpha = alpha_hi
        elif np.sign(fa) == np.sign(fb):
            return None
        else:
            alpha = float(brentq(f, alpha_lo, alpha_hi, xtol=1e-13, rtol=_RTOL))
    except _StepFailed:
        return None
    res = step(gait, r, 0.0, alpha, params, tol)
    if not res.ok or abs(res.r - r) > FIXED_POINT_R_TOL:
        return None
    return alpha


# --------------------------------------------------------------------------------------------
# continuation over the angle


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
        """JSON-ready dict."""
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
        return np.max(np.abs(self.eigenvalues), axis=-1)

    def summary(self) -> dict:
        """Self-stable ranges and the smallest spectral radius per gait, JSON-ready."""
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


def _local_fixed_point(gait, alpha, r_guess, half_width, params, tol, jac_tol, n=41):
    """The fixed point nearest to r_guess within +- half_width [m], or None."""
    lo = max(r_guess - half_width, params.r_offset - params.L)
    hi = min(r_guess + half_width, params.r_offset + params.L, params.r0)
    r = np.linspace(lo, hi, n)
    r = r[params.on_disk(r, 0.0) & (r < params.r0)]
    if r.size < 2:
        return None
    res = step_arrays(gait, r, np.zeros_like(r), np.full(r.size, alpha), params, tol)
    best = None
    for root in _roots_on_grid(gait, alpha, r, res["outcome"], res["vy"], params, tol):
        fp = _make_fixed_point(gait, alpha, root, params, tol, jac_tol)
        if fp is not None and (best is None or abs(fp.r - r_guess) < abs(best.r - r_guess)):
            best = fp
    return best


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
            if (i - 2) in hist:
                r_pred = 2.0 * r1 - hist[i - 2].r
            else:
                r_pred = r1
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


def _state(fp: FixedPoint | None) -> int:
    if fp is None:
        return -1
    return 1 if fp.stable else 0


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
        fp = _local_fixed_point(gait, mid, fp_lo.r, half_width, params, tol, jac_tol)
        if fp is not None and fp.stable:
            lo, fp_lo = mid, fp
        else:
            hi = mid
            kind = "existence" if fp is None else "eigenvalue"
        half_width = max(min(half_width, 10.0 * abs(hi - lo)), 1e-6)
    return lo, kind


def _subgrid_windows(gait, alphas, fps, rho, params, tol, jac_tol):
    """Stable windows narrower than the grid next to grid-local minima of rho below 1 + margin."""
    idx = sorted(fps)
    found = []
    for k, i in enumerate(idx):
        if fps[i].stable or not rho[i] < 1.0 + SUBGRID_RHO_MARGIN:
            continue
        left = idx[k - 1] if k > 0 and idx[k - 1] == i - 1 else None
        right = idx[k + 1] if k + 1 < len(idx) and idx[k + 1] == i + 1 else None
        if (left is not None and rho[left] < rho[i]) or (right is not None and rho[right] < rho[i]):
            continue
        a_lo = alphas[left] if left is not None else alphas[i]
        a_hi = alphas[right] if right is not None else alphas[i]
        if a_hi <= a_lo:
            continue
        r_ref = fps[i].r

        def rho_at(a, r_ref=r_ref):
            fp = _local_fixed_point(gait, a, r_ref, 2e-3, params, tol, jac_tol)
            return (fp.spectral_radius if fp is not None else np.inf), fp

        opt = minimize_scalar(
            lambda a: rho_at(a)[0],
            bounds=(a_lo, a_hi),
            method="bounded",
            options={"xatol": 1e-9},
        )
        val, fp = rho_at(float(opt.x))
        if fp is not None and fp.stable:
            found.append((float(opt.x), fp, a_lo, a_hi))
    return found


def _ranges_of_branch(gait, b, alphas, fps, params, tol, jac_tol):
    """Stable intervals of one branch with refined ends."""
    out = []
    idx = sorted(fps)
    i = 0
    while i < len(idx):
        a = idx[i]
        if not fps[a].stable:
            i += 1
            continue
        j = i
        while j + 1 < len(idx) and idx[j + 1] == idx[j] + 1 and fps[idx[j + 1]].stable:
            j += 1
        first, last = idx[i], idx[j]
        ends = []
        for end, step_dir in ((first, -1), (last, +1)):
            nb = end + step_dir
            if nb < 0 or nb >= alphas.size:
                ends.append((float(alphas[end]), "grid"))
                continue
            alpha_edge, kind = _bisect_change(
                gait,
                float(alphas[end]),
                fps[end],
                float(alphas[nb]),
                fps.get(nb),
                params,
                tol,
                jac_tol,
            )
            ends.append((alpha_edge, kind))
        out.append(StableRange(gait, b, ends[0][0], ends[1][0], (ends[0][1], ends[1][1])))
        i = j + 1
    return out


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
    alphas = np.asarray(alphas_deg, dtype=float)
    if alphas.ndim != 1 or alphas.size < 1:
        raise ValueError(f"alphas must be a non-empty 1-D grid, got shape {alphas.shape}")
    for a in alphas:
        check_alpha_deg(a)
    if alphas.size > 1 and not np.all(np.diff(alphas) > 0):
        raise ValueError("alphas must be strictly increasing")
    gaits = tuple(check_gait(g) for g in gaits)
    r_grid = _diameter_grid(params, n_grid)
    match_tol = max(20.0 * float(np.max(np.diff(r_grid))), 2e-3)
    per_gait = []
    ranges: dict[str, list[StableRange]] = {}
    min_rho: dict[str, tuple[float, float]] = {}
    counts = np.zeros((len(gaits), alphas.size), dtype=np.int16)
    for gi, g in enumerate(gaits):
        vy, outcome = _scan_many(g, alphas, r_grid, params, tol)
        pts = []
        for i, a in enumerate(alphas):
            roots = _roots_on_grid(g, float(a), r_grid, outcome[i], vy[i], params, tol)
            fps = [_make_fixed_point(g, float(a), x, params, tol, jac_tol) for x in roots]
            fps = sorted((fp for fp in fps if fp is not None), key=lambda fp: fp.r)
            pts.append(fps)
            counts[gi, i] = len(fps)
        branches = _track_branches(alphas, pts, match_tol)
        per_gait.append(branches)
        rg: list[StableRange] = []
        best = (math.nan, math.nan)
        for b, fps in enumerate(branches):
            rho = {i: fp.spectral_radius for i, fp in fps.items()}
            for i, value in rho.items():
                if np.isfinite(value) and not (value >= best[0]):
                    best = (float(value), float(alphas[i]))
            if refine:
                rg.extend(_ranges_of_branch(g, b, alphas, fps, params, tol, jac_tol))
                for a_min, fp, a_lo, a_hi in _subgrid_windows(
                    g, alphas, fps, rho, params, tol, jac_tol
                ):
                    lo, k_lo = _bisect_change(g, a_min, fp, a_lo, None, params, tol, jac_tol)
                    hi, k_hi = _bisect_change(g, a_min, fp, a_hi, None, params, tol, jac_tol)
                    rg.append(StableRange(g, b, lo, hi, (k_lo, k_hi)))
                    if fp.spectral_radius < best[0]:
                        best = (fp.spectral_radius, a_min)
            else:
                idx = sorted(i for i, fp in fps.items() if fp.stable)
                for run in _runs(idx):
                    rg.append(
                        StableRange(
                            g, b, float(alphas[run[0]]), float(alphas[run[-1]]), ("grid", "grid")
                        )
                    )
        ranges[g] = sorted(rg, key=lambda x: x.alpha_min)
        min_rho[g] = best
    n_branch = max([len(b) for b in per_gait] + [1])
    r = np.full((len(gaits), n_branch, alphas.size), np.nan)
    eig = np.full((len(gaits), n_branch, alphas.size, 2), np.nan + 0j)
    stable = np.zeros((len(gaits), n_branch, alphas.size), dtype=bool)
    for gi, branches in enumerate(per_gait):
        for b, fps in enumerate(branches):
            for i, fp in fps.items():
                r[gi, b, i] = fp.r
                eig[gi, b, i] = fp.eigenvalues
                stable[gi, b, i] = fp.stable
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


def _runs(idx: list[int]) -> list[list[int]]:
    runs: list[list[int]] = []
    for i in idx:
        if runs and runs[-1][-1] == i - 1:
            runs[-1].append(i)
        else:
            runs.append([i])
    return runs


# --------------------------------------------------------------------------------------------
# dataset


def fixed_points_dataset(curves: FixedPointCurves, params: Params, tol: Tolerances):
    """The fixed-point curves as a CF dataset (dims gait, branch, alpha, eig).

    Variables ``r_star``, ``vy_star`` (gait, branch, alpha) [m, m/s], ``eig_re``, ``eig_im``
    (gait, branch, alpha, eig), ``stable`` (int8; 0 also where the branch has no fixed point,
    r_star NaN there) and ``n_fixed_points`` (gait, alpha). The self-stable ranges go into the
    global attributes ``self_stable_ranges_{gait}`` (JSON list of [alpha_min, alpha_max]
    [degree]) and ``self_stable_width_{gait}`` [degree], the smallest spectral radius into
    ``min_spectral_radius_{gait}`` and ``min_spectral_radius_alpha_{gait}``, and the full summary
    into ``summary`` (JSON).

    Parameters
    ----------
    curves : FixedPointCurves
        Result of :func:`fixed_point_curves`.
    params : Params
        Model parameters used.
    tol : Tolerances
        Integrator tolerances used for the roots.

    Returns
    -------
    xarray.Dataset
    """
    import xarray as xr

    from slipgait.data.attrs import apply_cf_attrs
    from slipgait.data.io import provenance_attrs

    dims3 = ("gait", "branch", "alpha")
    vy = np.where(np.isfinite(curves.r), 0.0, np.nan)
    ds = xr.Dataset(
        {
            "r_star": (dims3, curves.r),
            "vy_star": (dims3, vy),
            "eig_re": ((*dims3, "eig"), curves.eigenvalues.real),
            "eig_im": ((*dims3, "eig"), curves.eigenvalues.imag),
            "stable": (dims3, curves.stable.astype(np.int8)),
            "n_fixed_points": (("gait", "alpha"), curves.n_fixed_points.astype(np.int16)),
        },
        coords={
            "gait": ("gait", list(curves.gaits)),
            "alpha": ("alpha", curves.alphas),
            "eig": ("eig", np.arange(2, dtype=np.int8)),
        },
    )
    ds = apply_cf_attrs(ds)
    ds["stable"].attrs["comment"] = (
        "0 also where the branch has no fixed point at that angle (r_star is NaN there); "
        "eigenvalues largest modulus first"
    )
    attrs = provenance_attrs(params, tol)
    attrs["title"] = "symmetric fixed points of the one-step maps R, W, GR and their stability"
    attrs["n_grid"] = int(curves.n_grid)
    attrs["jacobian_step_relative"] = JACOBIAN_STEP
    attrs["jacobian_rtol"] = JACOBIAN_TOL.rtol
    attrs["jacobian_atol"] = JACOBIAN_TOL.atol
    summary = curves.summary()
    for g in curves.gaits:
        s = summary[g]
        attrs[f"self_stable_ranges_{g}"] = json.dumps(
            [[x["alpha_min"], x["alpha_max"]] for x in s["stable_ranges"]]
        )
        attrs[f"self_stable_width_{g}"] = s["stable_width"]
        attrs[f"min_spectral_radius_{g}"] = float(s["min_spectral_radius"])
        attrs[f"min_spectral_radius_alpha_{g}"] = float(s["min_spectral_radius_alpha"])
    attrs["summary"] = json.dumps(_jsonable(summary))
    ds.attrs = attrs
    return ds


def _jsonable(obj):
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


# --------------------------------------------------------------------------------------------
# figure

#: Colour of each gait in the fixed-point figure.
GAIT_COLORS = {"R": "tab:red", "W": "tab:blue", "GR": "tab:green"}


def _styled_segments(alpha: NDArray, y: NDArray, stable: NDArray):
    """Runs of neighbouring finite points, split where stability changes (solid/dashed)."""
    ok = np.isfinite(y)
    runs = []
    i = 0
    n = y.size
    while i < n - 1:
        if not (ok[i] and ok[i + 1]):
            i += 1
            continue
        st = bool(stable[i] and stable[i + 1])
        j = i + 1
        while j < n - 1 and ok[j + 1] and bool(stable[j] and stable[j + 1]) == st:
            j += 1
        runs.append((alpha[i : j + 1], y[i : j + 1], st))
        i = j
    single = [
        k for k in range(n) if ok[k] and not (k > 0 and ok[k - 1]) and not (k < n - 1 and ok[k + 1])
    ]
    return runs, single


def plot_fixed_points(ds):
    """Figure of a fixed-points dataset: r* and the spectral radius against alpha.

    Stable stretches are solid, unstable ones dashed, one colour per gait; the self-stable
    ranges of the dataset's attributes are shaded in the lower panel.

    Parameters
    ----------
    ds : xarray.Dataset
        A dataset of :func:`fixed_points_dataset`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    alpha = np.asarray(ds["alpha"].values, dtype=float)
    fig = Figure(figsize=(7.5, 6.5))
    ax_r, ax_rho = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    for g in [str(x) for x in ds["gait"].values]:
        colour = GAIT_COLORS.get(g, "k")
        sub = ds.sel(gait=g)
        rho = np.hypot(sub["eig_re"].values, sub["eig_im"].values).max(axis=-1)
        for b in range(sub.sizes["branch"]):
            r = np.asarray(sub["r_star"].values[b], dtype=float)
            st = np.asarray(sub["stable"].values[b], dtype=bool)
            for ax, y in ((ax_r, r), (ax_rho, np.where(np.isfinite(r), rho[b], np.nan))):
                runs, single = _styled_segments(alpha, y, st)
                for a, v, is_stable in runs:
                    ax.plot(
                        a,
                        v,
                        color=colour,
                        lw=1.8 if is_stable else 1.2,
                        ls="-" if is_stable else "--",
                    )
                for k in single:
                    ax.plot(alpha[k], y[k], "o" if st[k] else "x", color=colour, ms=3)
        for lo, hi in json.loads(str(ds.attrs.get(f"self_stable_ranges_{g}", "[]"))):
            ax_rho.axvspan(lo, hi, color=colour, alpha=0.12, lw=0)
    ax_rho.axhline(1.0, color="0.3", lw=0.8, ls=":")
    ax_rho.set_yscale("log")
    ax_rho.set_ylim(bottom=0.7)
    ax_r.set_ylabel("$r^*$ [m]")
    ax_rho.set_ylabel(r"spectral radius $\max|\lambda|$")
    ax_rho.set_xlabel(r"angle of attack $\alpha$ [deg]")
    energy = ds.attrs.get("param_energy")
    title = "symmetric fixed points on $v_y = 0$"
    ax_r.set_title(f"{title}, E = {energy:g} J" if energy is not None else title)
    handles = [
        Line2D([], [], color=GAIT_COLORS[g], lw=1.8, label=g)
        for g in [str(x) for x in ds["gait"].values]
        if g in GAIT_COLORS
    ]
    handles += [
        Line2D([], [], color="0.3", lw=1.8, ls="-", label="stable"),
        Line2D([], [], color="0.3", lw=1.2, ls="--", label="unstable"),
    ]
    ax_r.legend(handles=handles, loc="best", fontsize=8, ncol=2)
    ax_r.grid(alpha=0.3)
    ax_rho.grid(alpha=0.3, which="both")
    fig.set_layout_engine("tight")
    return fig
