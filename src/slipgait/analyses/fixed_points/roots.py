"""Symmetric fixed points at one angle: roots of vy'(r) on the diameter vy = 0 of the disk.

vy' is evaluated with :func:`slipgait.step_arrays` on ``n_grid`` points of the diameter,
uniform in the stereographic coordinate u (:mod:`.chart`), which spaces them finer near the
rim; points with r >= r0 are left out (no stance there). Every pair of neighbouring successful
grid points with a sign change of vy' is refined with Brent's method
(:func:`scipy.optimize.brentq`, xtol 1e-15 m) on single steps. A root whose image has
|r' - r| > :data:`FIXED_POINT_R_TOL` is a period-two point and is not returned.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq

from slipgait.analyses.fixed_points.chart import section_from_stereo
from slipgait.analyses.fixed_points.jacobian import (
    JACOBIAN_TOL,
    eigenvalue_pairs,
    map_jacobian,
    spectral_radius,
)
from slipgait.analyses.search import angle_to_vy_zero
from slipgait.maps import step, step_arrays
from slipgait.params import Params, Tolerances, check_alpha_deg, check_gait
from slipgait.vocabulary import is_success

__all__ = [
    "DEFAULT_GRID",
    "FIXED_POINT_R_TOL",
    "FixedPoint",
    "diameter_grid",
    "find_fixed_points",
    "fixed_point_at_radius",
    "local_fixed_point",
    "make_fixed_point",
    "roots_on_grid",
]

#: Points on the diameter vy = 0 scanned for sign changes of vy' [-].
DEFAULT_GRID = 2001
#: Largest |r' - r| [m] of a root of vy' that counts as a fixed point (else: period two).
FIXED_POINT_R_TOL = 1e-7

_XTOL = 1e-15  # [m]
_RTOL = 4.0 * np.finfo(float).eps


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
        return float(spectral_radius(self.eigenvalues))

    def as_dict(self) -> dict:
        """Plain dict (numbers and lists); eigenvalues as [re, im] pairs."""
        return {
            "gait": self.gait,
            "alpha": self.alpha,
            "r": self.r,
            "vy": self.vy,
            "vx": self.vx,
            "residual": self.residual,
            "eigenvalues": eigenvalue_pairs(self.eigenvalues),
            "spectral_radius": self.spectral_radius,
            "stable": bool(self.stable),
            "jacobian": [[float(x) for x in row] for row in self.jacobian],
            "step_time": self.step_time,
            "step_length": self.step_length,
        }


def diameter_grid(params: Params, n_grid: int) -> NDArray:
    """r [m] of ``n_grid`` points of the diameter vy = 0, uniform in u; rim and r >= r0 left out."""
    if int(n_grid) != n_grid or n_grid < 3:
        raise ValueError(f"n_grid must be an integer >= 3, got {n_grid!r}")
    big_l = params.L
    u = np.linspace(-big_l, big_l, int(n_grid))[1:-1]
    r, _ = section_from_stereo(params, u, np.zeros_like(u))
    return np.asarray(r)[np.asarray(r) < params.r0]


class _StepFailed(Exception):
    """A step inside a root search failed: there is no root of a continuous vy' there."""


def _vy_image(gait: str, alpha: float, params: Params, tol: Tolerances):
    def f(r: float) -> float:
        res = step(gait, r, 0.0, alpha, params, tol)
        if not res.ok:
            raise _StepFailed
        return res.vy

    return f


def _brackets(r: NDArray, outcome: NDArray, vy_img: NDArray) -> list[tuple[int, int]]:
    """Index pairs of neighbouring grid points bracketing a root of vy' (equal for exact 0)."""
    ok = is_success(outcome) & np.isfinite(vy_img)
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


def make_fixed_point(
    gait: str, alpha: float, r_star: float, params: Params, tol: Tolerances, jac_tol: Tolerances
) -> FixedPoint | None:
    """The fixed point at a root r_star [m] of vy', or None if it is a period-two point."""
    res = step(gait, r_star, 0.0, alpha, params, tol)
    if not res.ok or abs(res.r - r_star) > FIXED_POINT_R_TOL:
        return None
    jac, eig = map_jacobian(gait, r_star, 0.0, alpha, params, jac_tol)
    rho = float(spectral_radius(eig))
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


def roots_on_grid(gait, alpha, r, outcome, vy_img, params, tol) -> list[float]:
    """Distinct roots r [m] of vy', refined from the sign changes of a tabulated vy'."""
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
        Model parameters and energy (default: paper Table I at 820 J).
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
    r = diameter_grid(params, n_grid)
    res = step_arrays(gait, r, np.zeros_like(r), np.full(r.size, alpha), params, tol)
    found = []
    for root in roots_on_grid(gait, alpha, r, res["outcome"], res["vy"], params, tol):
        fp = make_fixed_point(gait, alpha, root, params, tol, jac_tol)
        if fp is not None:
            found.append(fp)
    return sorted(found, key=lambda fp: fp.r)


def local_fixed_point(gait, alpha, r_guess, half_width, params, tol, jac_tol, n=41):
    """The fixed point nearest to r_guess [m] within +- half_width [m], or None."""
    lo = max(r_guess - half_width, params.r_offset - params.L)
    hi = min(r_guess + half_width, params.r_offset + params.L, params.r0)
    r = np.linspace(lo, hi, n)
    r = r[params.on_disk(r, 0.0) & (r < params.r0)]
    if r.size < 2:
        return None
    res = step_arrays(gait, r, np.zeros_like(r), np.full(r.size, alpha), params, tol)
    best = None
    for root in roots_on_grid(gait, alpha, r, res["outcome"], res["vy"], params, tol):
        fp = make_fixed_point(gait, alpha, root, params, tol, jac_tol)
        if fp is not None and (best is None or abs(fp.r - r_guess) < abs(best.r - r_guess)):
            best = fp
    return best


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

    zero = angle_to_vy_zero(gait, r, 0.0, alpha_lo, alpha_hi, params, tol)
    if zero is None:
        return None
    alpha = zero.alpha
    res = step(gait, r, 0.0, alpha, params, tol)
    if not res.ok or abs(res.r - r) > FIXED_POINT_R_TOL:
        return None
    return alpha
