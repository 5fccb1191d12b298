"""Delaunay mesh of the energy disk of the section S.

The paper triangulates the disk ``r_hat^2 + vy_hat^2 <= L^2`` with 65896 vertices
and 131245 triangles. A Delaunay triangulation of V points with h of them on the
convex hull has ``T = 2 V - h - 2`` triangles (Euler's formula), so the paper's
mesh has h = 545 vertices on the boundary circle, i.e. ``h = 2.123 sqrt(V)``.
:func:`disk_points` keeps that ratio for every vertex count (it reproduces the
paper's 545 boundary vertices and 131245 triangles at V = 65896) and fills the
interior with a sunflower (Fibonacci) spiral, which spreads points evenly and gives
well-shaped triangles (smallest angle above 20 degrees). Everything is
deterministic: the same vertex count always gives the same mesh.

Vertex order: the ``n_boundary`` boundary vertices come first, counter-clockwise
from ``vy_hat = 0, r_hat = L``; the interior spiral follows, from the centre out.

:func:`sample_disk` gives points of the disk without a mesh (random or spiral, uniform in
area in hat coordinates), in the physical coordinates (r, vy) the maps take.
"""

from __future__ import annotations

import math
import numbers
from typing import TYPE_CHECKING

import numpy as np

from slipgait.params import Params

if TYPE_CHECKING:  # xarray and scipy load when a mesh is built: `import slipgait` stays light
    import xarray as xr

__all__ = [
    "BOUNDARY_RATIO",
    "MIN_VERTICES",
    "boundary_count",
    "disk_mesh",
    "disk_points",
    "sample_disk",
    "triangulate",
]

#: Boundary vertices per square root of the vertex count, from the paper's mesh
#: (545 boundary vertices of 65896).
BOUNDARY_RATIO = 545.0 / math.sqrt(65896.0)

#: Gap between the boundary circle and the outermost spiral vertex, as a fraction
#: of the boundary spacing; 0.6 maximises the smallest triangle angle.
_BOUNDARY_GAP = 0.6

#: Fewest vertices of a mesh (and of ``slipgait sweep --points``).
MIN_VERTICES = 12

_GOLDEN_ANGLE = math.pi * (3.0 - math.sqrt(5.0))


def boundary_count(n_vertices: int) -> int:
    """Number of vertices on the boundary circle of a mesh.

    Parameters
    ----------
    n_vertices : int
        Total number of vertices.

    Returns
    -------
    int
        ``round(BOUNDARY_RATIO * sqrt(n_vertices))``, at least 3 (545 for 65896).

    Raises
    ------
    ValueError
        If ``n_vertices`` is below 12.
    """
    n = _check_count(n_vertices)
    return max(3, int(round(BOUNDARY_RATIO * math.sqrt(n))))


def disk_points(radius: float, n_vertices: int) -> tuple[np.ndarray, np.ndarray, int]:
    """Well-spread points of the closed disk of a given radius.

    Parameters
    ----------
    radius : float
        Disk radius (any length unit; the mesh uses L [m]).
    n_vertices : int
        Total number of points, at least 12.

    Returns
    -------
    x, y : numpy.ndarray
        Point coordinates, shape (n_vertices,), boundary points first.
    n_boundary : int
        Number of points on the circle ``x^2 + y^2 = radius^2``.

    Raises
    ------
    ValueError
        If the radius is not finite and positive or ``n_vertices`` is below 12.
    """
    if not (math.isfinite(radius) and radius > 0.0):
        raise ValueError(f"disk radius must be finite and positive, got {radius!r}")
    n = _check_count(n_vertices)
    h = boundary_count(n)
    n_inner = n - h
    theta = 2.0 * math.pi * np.arange(h) / h
    inner_radius = 1.0 - _BOUNDARY_GAP * (2.0 * math.pi / h)
    k = np.arange(n_inner, dtype=np.float64)
    rho = inner_radius * np.sqrt((k + 0.5) / n_inner)
    phi = _GOLDEN_ANGLE * k
    x = np.concatenate([np.cos(theta), rho * np.cos(phi)]) * radius
    y = np.concatenate([np.sin(theta), rho * np.sin(phi)]) * radius
    # the boundary is exactly on the circle: cos/sin can overshoot by an ulp
    scale = np.hypot(x[:h], y[:h]) / radius
    x[:h] /= np.maximum(scale, 1.0)
    y[:h] /= np.maximum(scale, 1.0)
    return x, y, h


def triangulate(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Delaunay triangles of a planar point set, counter-clockwise.

    Parameters
    ----------
    x, y : numpy.ndarray
        Point coordinates, shape (n,).

    Returns
    -------
    numpy.ndarray
        Vertex indices, int32, shape (n_triangle, 3), each triangle counter-clockwise.

    Raises
    ------
    ValueError
        If some point is not a vertex of the triangulation (duplicate points).
    """
    points = np.column_stack([np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)])
    from scipy.spatial import Delaunay

    tri = Delaunay(points)
    if len(tri.coplanar) > 0:
        raise ValueError(f"{len(tri.coplanar)} points are not mesh vertices (duplicates?)")
    simplices = np.asarray(tri.simplices, dtype=np.int32)
    a, b, c = (points[simplices[:, i]] for i in range(3))
    cross = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    clockwise = cross < 0.0
    simplices[clockwise, 1], simplices[clockwise, 2] = (
        simplices[clockwise, 2].copy(),
        simplices[clockwise, 1].copy(),
    )
    return simplices


def disk_mesh(params: Params, n_vertices: int) -> xr.Dataset:
    """Delaunay mesh of the energy disk of the section S.

    Parameters
    ----------
    params : slipgait.Params
        Model parameters; the disk radius is ``params.L`` [m].
    n_vertices : int
        Number of vertices, at least 12 (the paper: 65896).

    Returns
    -------
    xarray.Dataset
        Dims ``point`` (n_vertices), ``triangle`` and ``corner`` (3). Coordinates on
        ``point``: ``r_hat`` [m], ``vy_hat`` [m] (hat coordinates, the disk has
        radius L), and ``r`` [m], ``vy`` [m s-1] (the same points in the
        physical coordinates of S). Variable ``triangles`` (int32, (triangle,
        corner)): vertex indices, counter-clockwise in (r_hat, vy_hat).
        Attributes ``L`` [m], ``n_boundary`` (the first ``n_boundary`` vertices
        lie on the circle) and the energy [J]. No variable attributes: the
        data layer adds the CF attributes and the provenance when the file is
        written (:func:`slipgait.data.io.write_netcdf`).

    Raises
    ------
    ValueError
        If ``n_vertices`` is below 12.
    """
    radius = float(params.L)
    r_hat, vy_hat, n_boundary = disk_points(radius, n_vertices)
    triangles = triangulate(r_hat, vy_hat)
    r, vy = params.from_hat(r_hat, vy_hat)
    import xarray as xr

    ds = xr.Dataset(
        data_vars={"triangles": (("triangle", "corner"), triangles)},
        coords={
            "r_hat": ("point", r_hat),
            "vy_hat": ("point", vy_hat),
            "r": ("point", np.asarray(r, dtype=np.float64)),
            "vy": ("point", np.asarray(vy, dtype=np.float64)),
        },
        attrs={
            "title": "Delaunay mesh of the energy disk of the section S",
            "L": radius,
            "n_boundary": np.int32(n_boundary),
            "energy": float(params.energy),
        },
    )
    return ds


def sample_disk(
    params: Params,
    n: int,
    seed: int | np.random.Generator | None = None,
    method: str = "uniform",
) -> tuple[np.ndarray, np.ndarray]:
    """Points of the energy disk of the section S, uniform in area in hat coordinates.

    Parameters
    ----------
    params : slipgait.Params
        Model parameters and energy; the disk is ``r_hat^2 + vy_hat^2 <= L^2``.
    n : int
        Number of points, at least 1.
    seed : int, numpy.random.Generator or None
        Random seed or generator of ``method="uniform"`` (None: fresh entropy).
    method : {"uniform", "sunflower"}
        ``"uniform"``: independent random points, uniform in area. ``"sunflower"``: the
        deterministic Fibonacci spiral (evenly spread, equal area per point; ``seed``
        is ignored).

    Returns
    -------
    r, vy : numpy.ndarray
        Section points in physical coordinates, leg length [m] and vertical velocity
        [m/s], shape (n,); every point passes :meth:`slipgait.Params.check_point`.

    Raises
    ------
    ValueError
        If ``n`` is not a positive integer or ``method`` is unknown.

    Examples
    --------
    >>> import slipgait
    >>> from slipgait.mesh import sample_disk
    >>> r, vy = sample_disk(slipgait.Params(), 4, seed=1)
    >>> slipgait.step_arrays("W", r, vy, 70.0)["outcome"].shape
    (4,)
    """
    count = int(n)
    if count != n or count < 1:
        raise ValueError(f"n must be a positive integer, got {n!r}")
    # area-uniform radius: the fraction of the disk inside rho is (rho / L)^2
    if method == "uniform":
        rng = np.random.default_rng(seed)
        u, phi = rng.random(count), 2.0 * math.pi * rng.random(count)
    elif method == "sunflower":
        k = np.arange(count, dtype=np.float64)
        u, phi = (k + 0.5) / count, _GOLDEN_ANGLE * k
    else:
        raise ValueError(f"unknown method {method!r}: expected 'uniform' or 'sunflower'")
    rho = params.L * np.sqrt(u)
    r, vy = params.from_hat(rho * np.cos(phi), rho * np.sin(phi))
    return np.asarray(r, dtype=np.float64), np.asarray(vy, dtype=np.float64)


def _check_count(n_vertices: int) -> int:
    bad = isinstance(n_vertices, bool) or not isinstance(n_vertices, numbers.Real)
    if bad or not math.isfinite(n_vertices) or int(n_vertices) != n_vertices:
        raise ValueError(f"n_vertices must be an integer >= {MIN_VERTICES}, got {n_vertices!r}")
    n = int(n_vertices)
    if n < MIN_VERTICES:
        raise ValueError(f"n_vertices must be an integer >= {MIN_VERTICES}, got {n_vertices!r}")
    return n
