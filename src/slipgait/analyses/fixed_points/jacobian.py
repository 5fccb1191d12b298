"""Jacobian of one gait step by finite differences in the stereographic chart.

Central finite differences of the map in the stereographic chart (:mod:`.chart`): the
running fixed points lie at the rim of the disk for alpha near 90 degree, where the hat
coordinates are singular and the stereographic ones are smooth; the eigenvalues of the
linearised map do not depend on the chart. Where a perturbed step fails (a fixed point next to
an outcome boundary) the derivative is the one-sided second-order difference on the side that
succeeds, and NaN if neither side does. The Jacobian in (r, vy) follows by the chain rule.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from slipgait.analyses.fixed_points.chart import (
    section_from_stereo,
    stereo_derivative,
    stereo_from_section,
)
from slipgait.maps import step_arrays
from slipgait.params import Params, Tolerances, check_alpha_deg, check_gait
from slipgait.vocabulary import is_success

__all__ = [
    "JACOBIAN_STEP",
    "JACOBIAN_TOL",
    "eigenvalue_pairs",
    "eigenvalues_by_modulus",
    "map_jacobian",
    "spectral_radius",
    "stereo_jacobians",
]

#: Finite-difference step of the Jacobian, relative to the disk radius L [-].
JACOBIAN_STEP = 1e-5
#: Integrator tolerances of the steps that enter the Jacobian.
JACOBIAN_TOL = Tolerances(rtol=1e-12, atol=1e-14)


def spectral_radius(eigenvalues: NDArray) -> NDArray:
    """Largest eigenvalue modulus [-] along the last axis (NaN if an eigenvalue is unknown).

    Parameters
    ----------
    eigenvalues : numpy.ndarray
        Eigenvalues (complex), the last axis over the eigenvalues of one map.

    Returns
    -------
    numpy.ndarray
        The spectral radius, the shape of ``eigenvalues`` without its last axis.
    """
    return np.max(np.abs(eigenvalues), axis=-1)


def eigenvalues_by_modulus(matrix: NDArray) -> NDArray:
    """Eigenvalues (complex) of a square matrix, largest modulus first; NaN if it is not finite.

    Parameters
    ----------
    matrix : numpy.ndarray
        The Jacobian of a map, shape (n, n).

    Returns
    -------
    numpy.ndarray
        Shape (n,), complex; all NaN if ``matrix`` holds NaN or infinities.
    """
    if not np.all(np.isfinite(matrix)):
        return np.full(matrix.shape[0], np.nan + 0j)
    eig = np.linalg.eigvals(matrix)
    return eig[np.argsort(-np.abs(eig), kind="stable")].astype(complex)


def eigenvalue_pairs(eigenvalues: NDArray) -> list[list[float]]:
    """Eigenvalues as ``[re, im]`` pairs of floats, for JSON records.

    Parameters
    ----------
    eigenvalues : numpy.ndarray
        Eigenvalues (complex) of one map, shape (n,).

    Returns
    -------
    list of [float, float]
        Real and imaginary part of each, in order.
    """
    return [[float(e.real), float(e.imag)] for e in eigenvalues]


def _perturbed_steps(gait, r, vy, alpha, params, tol, hh):
    """Steps from each point and from +-h, +-2h about it in u and in w, in one step call.

    ``r``, ``vy`` and ``alpha`` are arrays of shape (k,). Returns the step results (the 9 k
    steps, point by point), ``ok`` (k, 9) and the images in (u, w) (k, 9, 2; NaN: failed).
    Row 0 of a point is the point itself, rows 1-4 the offsets -2h, -h, +h, +2h in u, rows 5-8
    in w.
    """
    u0, w0 = (np.asarray(x, dtype=np.float64) for x in stereo_from_section(params, r, vy))
    offsets = np.array([-2.0, -1.0, 1.0, 2.0]) * hh
    k = r.size
    us = np.concatenate([u0[:, None], u0[:, None] + offsets, np.repeat(u0[:, None], 4, 1)], 1)
    ws = np.concatenate([w0[:, None], np.repeat(w0[:, None], 4, 1), w0[:, None] + offsets], 1)
    rs, vys = section_from_stereo(params, us.ravel(), ws.ravel())
    res = step_arrays(gait, rs, vys, np.repeat(alpha, 9), params, tol)
    ok = is_success(res["outcome"]) & np.isfinite(res["r"]) & np.isfinite(res["vy"])
    img = np.stack(stereo_from_section(params, res["r"], res["vy"]), axis=1)
    img[~ok] = np.nan
    return res, ok.reshape(k, 9), img.reshape(k, 9, 2)


def _stereo_jacobian(ok: NDArray, img: NDArray, hh: float) -> NDArray:
    """Finite-difference Jacobian in (u, w): central, else one-sided second order, else NaN."""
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
    return j_st


def stereo_jacobians(
    gait: str,
    r: NDArray,
    vy: NDArray,
    alpha_deg: NDArray,
    params: Params | None = None,
    tol: Tolerances | None = None,
    h: float = JACOBIAN_STEP,
) -> NDArray:
    """Jacobians of one ``gait`` step in the stereographic chart, d(u', w')/d(u, w), for many
    points at once (one step call).

    The same differences as :func:`map_jacobian` (central, else one-sided second order, else
    NaN). The chart Jacobians of the points of an orbit multiply to the Jacobian of the
    orbit's return map, whose eigenvalues do not depend on the chart, also on the rim.

    Parameters
    ----------
    gait : {"R", "W", "GR"}
        Gait map.
    r, vy : array_like
        Section points [m, m/s], shape (k,).
    alpha_deg : array_like
        Angle of attack of each point [degree], shape (k,) (or one angle).
    params : Params, optional
        Model parameters (default: paper Table I).
    tol : Tolerances, optional
        Integrator tolerances of the perturbed steps (default :data:`JACOBIAN_TOL`).
    h : float, optional
        Step in the stereographic coordinates, relative to L [-].

    Returns
    -------
    numpy.ndarray
        Shape (k, 2, 2) [-]; NaN where a derivative could not be formed.
    """
    params = params or Params()
    tol = tol or JACOBIAN_TOL
    gait = check_gait(gait)
    r = np.atleast_1d(np.asarray(r, dtype=np.float64))
    vy = np.atleast_1d(np.asarray(vy, dtype=np.float64))
    alpha = np.broadcast_to(np.asarray(alpha_deg, dtype=np.float64), r.shape)
    for a in np.unique(alpha):
        check_alpha_deg(float(a))
    hh = float(h) * params.L
    _, ok, img = _perturbed_steps(gait, r, vy, alpha, params, tol, hh)
    return np.stack([_stereo_jacobian(ok[i], img[i], hh) for i in range(r.size)])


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
    point = np.array([r], dtype=np.float64), np.array([vy], dtype=np.float64)
    res, ok, img = _perturbed_steps(gait, *point, np.array([alpha]), params, tol, hh)
    ok, img = ok[0], img[0]
    j_st = _stereo_jacobian(ok, img, hh)
    if not np.all(np.isfinite(j_st)):
        return np.full((2, 2), np.nan), np.full(2, np.nan + 0j)
    eig = eigenvalues_by_modulus(j_st)
    # chain rule back to (r, vy): J = T_out^-1 J_st T_in
    t_in = stereo_derivative(params, r, vy)
    if ok[0]:
        t_out = stereo_derivative(params, float(res["r"][0]), float(res["vy"][0]))
    else:
        t_out = np.full((2, 2), np.nan)
    with np.errstate(invalid="ignore", divide="ignore"):
        if np.all(np.isfinite(t_out)) and np.all(np.isfinite(t_in)):
            jac = np.linalg.solve(t_out, j_st @ t_in)
        else:
            jac = np.full((2, 2), np.nan)
    return jac, eig
