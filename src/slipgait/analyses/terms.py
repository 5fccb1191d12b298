"""The one definition of every term the regions, claims, energy study and book share.

Each term of the paper's Results that more than one module measures is defined here once,
as a constant or a small function, and every other module (and the book) uses it from here.

Stable set
    The paper's E_inf neighbourhood of Fig. OneStepRegion: points of the section S with
    ``|vy| < STABLE_VY_TOL`` = 1e-3 m/s (:func:`in_stable_set`; in words
    :data:`STABLE_SET_TEXT`).
V(2 degree)
    Points whose longest run of successful grid angles is at least ``VIABILITY_THRESHOLD``
    = 2 degree wide (:func:`is_viable`): the objective regions of Fig. TransRegion.
Plateau (the stand-in for E_inf)
    A vertex is *at the cap* (on the plateau) if it makes ``max_steps`` consecutive steps of
    a gait under some constant angle (:func:`at_cap`); the paper's cap is
    ``PAPER_MAX_STEPS`` = 25. The *plateau* of a gait is the set of its vertices at the cap;
    its size is its fraction of the disk (below), positive iff one vertex is at the cap. A
    gait *has a plateau at* a grid angle if at least one mesh vertex is at the cap under that
    angle (the maximum over the angles of the constant-angle counts is the vertex's count, so
    a gait has plateau angles iff its plateau is not empty). The plateau *is an area* (the
    claims' reading of the paper's "there is a plateau", as opposed to isolated vertices) if
    at least one mesh triangle has its three vertices on it (:func:`plateau_triangles`).
Fraction of the disk (area-weighted on the mesh)
    The size of a set of mesh vertices is the integral over the energy disk (hat coordinates,
    where the disk is round) of the piecewise-linear interpolant, on the mesh triangles, of
    the set's 0/1 indicator, divided by the meshed disk's area: the sum of the lumped vertex
    areas (:func:`vertex_areas`) of its vertices over their total (:func:`disk_fraction`).
    It is in [0, 1] and the whole disk is 1; it is not the share of vertices, which over-counts
    the boundary circle, whose vertices are denser than the interior's.
Verdict
    Every claim checked against the data is *reproduced*, *not reproduced* or *not testable
    here* (:class:`Verdict`): not testable where the data cannot decide the criterion (an
    empty set to intersect, a cap below the paper's, an input that was not computed), always
    with the reason in numbers.
"""

from __future__ import annotations

import math
from enum import StrEnum

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "PAPER_MAX_STEPS",
    "STABLE_SET_TEXT",
    "STABLE_VY_TOL",
    "VERDICTS",
    "VIABILITY_THRESHOLD",
    "Verdict",
    "at_cap",
    "disk_fraction",
    "disk_fraction_below",
    "in_stable_set",
    "is_viable",
    "plateau_triangles",
    "vertex_areas",
]

#: Neighbourhood of the stable set: |vy| below this on the section [m/s].
STABLE_VY_TOL = 1e-3


def _short_sci(value: float) -> str:
    """A number in short scientific notation (1e-3), as the records write it."""
    mantissa, exponent = f"{value:e}".split("e")
    return f"{mantissa.rstrip('0').rstrip('.')}e{int(exponent)}"


#: The stable set in words, as the claims' criteria and sentences write it.
STABLE_SET_TEXT = f"|vy| < {_short_sci(STABLE_VY_TOL)} m/s"

#: Width of the viable window that makes V(2 degree) [degree].
VIABILITY_THRESHOLD = 2.0

#: The paper's cap on the steps counted under a constant angle [-].
PAPER_MAX_STEPS = 25


class Verdict(StrEnum):
    """The three verdicts of a claim checked against the data (the value is the record's)."""

    REPRODUCED = "reproduced"
    NOT_REPRODUCED = "not reproduced"
    NOT_TESTABLE = "not testable here"


#: The verdicts in report order.
VERDICTS = tuple(Verdict)


def in_stable_set(vy: ArrayLike, tol: float = STABLE_VY_TOL) -> NDArray[np.bool_]:
    """True where a section point lies in the stable set ``|vy| < tol`` [m/s]."""
    return np.abs(np.asarray(vy, dtype=np.float64)) < tol


def is_viable(viability: ArrayLike, threshold: float = VIABILITY_THRESHOLD) -> NDArray[np.bool_]:
    """True where the viable window [degree] is at least ``threshold`` wide (NaN is not)."""
    v = np.asarray(viability, dtype=np.float64)
    return np.nan_to_num(v, nan=-np.inf) >= threshold


def at_cap(steps: ArrayLike, max_steps: int) -> NDArray[np.bool_]:
    """True where a step count [-] reached the cap ``max_steps`` (the plateau)."""
    return np.asarray(steps) >= int(max_steps)


def plateau_triangles(on_plateau: ArrayLike, triangles: ArrayLike) -> NDArray[np.bool_]:
    """True for the mesh triangles whose three vertices are all on the plateau.

    Parameters
    ----------
    on_plateau : array_like of bool
        Vertices at the cap (:func:`at_cap`), shape (n_point,).
    triangles : array_like
        Vertex indices of the triangles, shape (n_triangle, 3).

    Returns
    -------
    numpy.ndarray
        Bool, shape (n_triangle,); the plateau *is an area* if any is True.
    """
    member = np.asarray(on_plateau, dtype=bool)
    return np.all(member[np.asarray(triangles, dtype=np.int64)], axis=1)


def vertex_areas(r_hat: ArrayLike, vy_hat: ArrayLike, triangles: ArrayLike) -> NDArray[np.float64]:
    """Lumped areas of the mesh vertices in hat coordinates.

    Parameters
    ----------
    r_hat, vy_hat : array_like
        Vertex coordinates [m], shape (n_point,).
    triangles : array_like
        Vertex indices of the triangles, shape (n_triangle, 3).

    Returns
    -------
    numpy.ndarray
        Weight of each vertex, one third of the area of every triangle it belongs to [m^2],
        shape (n_point,). The weights sum to the area of the meshed disk; the integral of a
        piecewise-linear field over the mesh is the weighted sum of its vertex values.

    Raises
    ------
    ValueError
        If ``triangles`` is not (n, 3) or names a vertex index out of range.
    """
    x = np.asarray(r_hat, dtype=np.float64)
    y = np.asarray(vy_hat, dtype=np.float64)
    tri = np.asarray(triangles, dtype=np.int64)
    if tri.ndim != 2 or tri.shape[1] != 3:
        raise ValueError(f"mesh triangles must have shape (n, 3), got {tri.shape}")
    if tri.size and (tri.min() < 0 or tri.max() >= x.size):
        raise ValueError("mesh triangles name a vertex index outside 0..n_point-1")
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    area = 0.5 * np.abs((x[b] - x[a]) * (y[c] - y[a]) - (x[c] - x[a]) * (y[b] - y[a]))
    weights = np.zeros(x.size, dtype=np.float64)
    for corner in (a, b, c):
        np.add.at(weights, corner, area / 3.0)
    return weights


def disk_fraction(member: ArrayLike, weights: ArrayLike) -> float:
    """Area-weighted fraction of the disk covered by a set of mesh vertices.

    Parameters
    ----------
    member : array_like of bool
        Membership of each vertex, shape (n_point,).
    weights : array_like
        Lumped vertex areas (:func:`vertex_areas`) [m^2], shape (n_point,).

    Returns
    -------
    float
        Fraction in [0, 1]; NaN for an empty mesh.
    """
    w = np.asarray(weights, dtype=np.float64)
    m = np.asarray(member, dtype=bool)
    if m.shape != w.shape:
        raise ValueError(f"membership has shape {m.shape} but the weights have {w.shape}")
    total = float(w.sum())
    return float(w[m].sum() / total) if total > 0.0 else float("nan")


def disk_fraction_below(L: float, x_max: float) -> float:  # noqa: N803 - the paper's symbol
    """Exact area fraction of the disk of radius L where the first coordinate is below x_max.

    Parameters
    ----------
    L : float
        Disk radius [m] (> 0).
    x_max : float
        Bound on the first hat coordinate [m] (for r < r0: x_max = m g / k).

    Returns
    -------
    float
        Fraction of the disk ``x^2 + y^2 <= L^2`` with ``x < x_max``, in [0, 1].

    Raises
    ------
    ValueError
        If L is not finite and positive.
    """
    if not (math.isfinite(L) and L > 0.0):
        raise ValueError(f"disk radius L must be finite and positive, got {L!r}")
    d = float(x_max)
    if d >= L:
        return 1.0
    if d <= -L:
        return 0.0
    segment = L * L * math.acos(d / L) - d * math.sqrt(L * L - d * d)  # part with x >= d
    return 1.0 - segment / (math.pi * L * L)
