"""Piecewise-linear interpolation of maps on a triangle mesh of the section.

The paper iterates its one-step maps by interpolating, inside each mesh triangle, the images of
the triangle's three vertices ("bilinear interpolation in the triangles of the mesh", i.e. linear
interpolation in barycentric coordinates). This module provides

* :class:`TriangleLocator`, a uniform-grid bucket index that finds the triangle containing a
  query point, and its barycentric coordinates, in O(1) per query (numba, parallel);
* :func:`interpolate_vertex_field`, linear interpolation of vertex values at arbitrary points;
* :func:`iterate_constant_alpha`, the paper's multi-step iteration: the number of consecutive
  successful steps under a constant angle, computed from one-step images tabulated at the mesh
  vertices; :func:`iterate_table` does it for a :class:`slipgait.analyses.table.OneStepTable`.

Conventions (documented modelling decisions)
--------------------------------------------
* All geometry is done in the hat coordinates (r_hat, vy_hat) [m, m] of the energy disk, where the
  admissible set is a circle. Barycentric coordinates are invariant under the affine change to
  physical (r, vy), so interpolated values are the same in either chart.
* A point inside the mesh hull uses the triangle that contains it (within a relative tolerance of
  1e-12 on the barycentric coordinates; on a shared edge either neighbour gives the same value).
* The mesh hull is a polygon inscribed in the disk, so a sliver between the polygon and the circle
  is on the disk but in no triangle. A point there (or anywhere within the 3 x 3 grid cells around
  it) is assigned to the nearby triangle whose smallest barycentric coordinate is largest, and the
  value is *linearly extrapolated* from it, provided that coordinate is >= ``-max_extrapolation``
  (default 0.5, i.e. at most half a triangle outside); otherwise the point is "off the mesh"
  (triangle index -1, NaN values).
* **Failed vertices.** In :func:`iterate_constant_alpha` a point fails its next step if *any*
  vertex of its triangle failed that step at that angle: the linear interpolant of the map is
  defined only on triangles whose three vertex images exist, and treating a partly failed triangle
  as failed is the conservative choice (it never invents a step that a vertex could not take).
  Mesh vertices themselves take their first step from the table (exact), not by interpolation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from slipgait.analyses.table import OneStepTable
from slipgait.params import Params

__all__ = [
    "TriangleLocator",
    "build_locator",
    "interpolate_vertex_field",
    "iterate_constant_alpha",
    "iterate_table",
    "locate",
]

_INSIDE_TOL = 1e-12


@dataclass(frozen=True)
class TriangleLocator:
    """Uniform-grid bucket index of a triangle mesh.

    Attributes
    ----------
    x, y : numpy.ndarray
        Vertex coordinates, shape (n_vertex,) [any length unit; hat coordinates in this package].
    triangles : numpy.ndarray
        Vertex indices of each triangle, shape (n_triangle, 3), int64.
    x0, y0 : float
        Lower-left corner of the grid [same unit as x, y].
    cell : float
        Side of a square grid cell [same unit as x, y].
    nx, ny : int
        Number of cells along x and y.
    cell_start : numpy.ndarray
        CSR offsets into ``cell_triangles``, shape (nx * ny + 1,).
    cell_triangles : numpy.ndarray
        Triangle indices registered in each cell (a triangle is registered in every cell its
        bounding box overlaps).
    """

    x: np.ndarray
    y: np.ndarray
    triangles: np.ndarray
    x0: float
    y0: float
    cell: float
    nx: int
    ny: int
    cell_start: np.ndarray
    cell_triangles: np.ndarray

    @property
    def n_vertex(self) -> int:
        """Number of mesh vertices."""
        return int(self.x.shape[0])

    @property
    def n_triangle(self) -> int:
        """Number of mesh triangles."""
        return int(self.triangles.shape[0])

    def _arrays(self) -> tuple:
        return (
            self.x,
            self.y,
            self.triangles,
            self.x0,
            self.y0,
            self.cell,
            self.nx,
            self.ny,
            self.cell_start,
            self.cell_triangles,
        )


def build_locator(
    x: np.ndarray, y: np.ndarray, triangles: np.ndarray, triangles_per_cell: float = 1.0
) -> TriangleLocator:
    """Build a :class:`TriangleLocator` for a triangle mesh.

    Parameters
    ----------
    x, y : numpy.ndarray
        Vertex coordinates, shape (n_vertex,) [m in hat coordinates].
    triangles : numpy.ndarray
        Vertex indices, shape (n_triangle, 3), integers in [0, n_vertex).
    triangles_per_cell : float, optional
        Target mean number of triangles per grid cell (sets the cell size) [-].

    Returns
    -------
    TriangleLocator
        The index.

    Raises
    ------
    ValueError
        If the arrays have the wrong shape, indices are out of range or coordinates not finite.
    """
    x = np.ascontiguousarray(x, dtype=np.float64)
    y = np.ascontiguousarray(y, dtype=np.float64)
    tri = np.ascontiguousarray(triangles, dtype=np.int64)
    if x.ndim != 1 or y.shape != x.shape:
        raise ValueError(f"x and y must be 1-D arrays of equal length, got {x.shape} and {y.shape}")
    if tri.ndim != 2 or tri.shape[1] != 3 or tri.shape[0] == 0:
        raise ValueError(f"triangles must have shape (n_triangle, 3), got {tri.shape}")
    if tri.min() < 0 or tri.max() >= x.size:
        raise ValueError(
            f"triangle vertex indices must lie in [0, {x.size}), got [{tri.min()}, {tri.max()}]"
        )
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ValueError("vertex coordinates must be finite")
    if not triangles_per_cell > 0:
        raise ValueError(f"triangles_per_cell must be > 0, got {triangles_per_cell}")
    xmin, xmax = float(x.min()), float(x.max())
    ymin, ymax = float(y.min()), float(y.max())
    span = max(xmax - xmin, ymax - ymin, 1e-300)
    # pad so that points slightly outside the hull still map to a border cell
    pad = 1e-6 * span
    xmin, ymin = xmin - pad, ymin - pad
    width, height = xmax - xmin + pad, ymax - ymin + pad
    n_cells_target = max(tri.shape[0] / triangles_per_cell, 1.0)
    cell = float(np.sqrt(width * height / n_cells_target))
    nx = max(int(np.ceil(width / cell)), 1)
    ny = max(int(np.ceil(height / cell)), 1)
    cell_start, cell_tris = _bucket(x, y, tri, xmin, ymin, cell, nx, ny)
    return TriangleLocator(x, y, tri, xmin, ymin, cell, nx, ny, cell_start, cell_tris)


@numba.njit(cache=True)
def _bucket(x, y, tri, x0, y0, cell, nx, ny):
    n_tri = tri.shape[0]
    counts = np.zeros(nx * ny + 1, dtype=np.int64)
    ranges = np.empty((n_tri, 4), dtype=np.int64)
    for t in range(n_tri):
        a, b, c = tri[t, 0], tri[t, 1], tri[t, 2]
        txmin = min(x[a], x[b], x[c])
        txmax = max(x[a], x[b], x[c])
        tymin = min(y[a], y[b], y[c])
        tymax = max(y[a], y[b], y[c])
        i0 = min(max(int((txmin - x0) / cell), 0), nx - 1)
        i1 = min(max(int((txmax - x0) / cell), 0), nx - 1)
        j0 = min(max(int((tymin - y0) / cell), 0), ny - 1)
        j1 = min(max(int((tymax - y0) / cell), 0), ny - 1)
        ranges[t, 0], ranges[t, 1], ranges[t, 2], ranges[t, 3] = i0, i1, j0, j1
        for j in range(j0, j1 + 1):
            for i in range(i0, i1 + 1):
                counts[j * nx + i + 1] += 1
    start = np.cumsum(counts)
    fill = start[:-1].copy()
    out = np.empty(start[-1], dtype=np.int64)
    for t in range(n_tri):
        for j in range(ranges[t, 2], ranges[t, 3] + 1):
            for i in range(ranges[t, 0], ranges[t, 1] + 1):
                k = j * nx + i
                out[fill[k]] = t
                fill[k] += 1
    return start, out


@numba.njit(cache=True)
def _bary(x, y, tri, t, qx, qy, out):
    a, b, c = tri[t, 0], tri[t, 1], tri[t, 2]
    xa, ya = x[a], y[a]
    d00 = x[b] - xa
    d01 = x[c] - xa
    d10 = y[b] - ya
    d11 = y[c] - ya
    det = d00 * d11 - d01 * d10
    px = qx - xa
    py = qy - ya
    l1 = (d11 * px - d01 * py) / det
    l2 = (-d10 * px + d00 * py) / det
    out[0] = 1.0 - l1 - l2
    out[1] = l1
    out[2] = l2
    return min(out[0], out[1], out[2])


@numba.njit(cache=True)
def _locate_one(x, y, tri, x0, y0, cell, nx, ny, start, ctris, qx, qy, max_extrap, lam, tmp):
    """Return the triangle index (or -1) and fill ``lam`` with its barycentric coordinates."""
    if not (np.isfinite(qx) and np.isfinite(qy)):
        return -1
    fi = (qx - x0) / cell
    fj = (qy - y0) / cell
    # points far outside the grid are off the mesh
    if fi < -1.0 or fj < -1.0 or fi > nx + 1.0 or fj > ny + 1.0:
        return -1
    i = min(max(int(np.floor(fi)), 0), nx - 1)
    j = min(max(int(np.floor(fj)), 0), ny - 1)
    k = j * nx + i
    for s in range(start[k], start[k + 1]):
        t = ctris[s]
        if _bary(x, y, tri, t, qx, qy, lam) >= -_INSIDE_TOL:
            return t
    best = -1
    best_min = -np.inf
    for jj in range(max(j - 1, 0), min(j + 2, ny)):
        for ii in range(max(i - 1, 0), min(i + 2, nx)):
            kk = jj * nx + ii
            for s in range(start[kk], start[kk + 1]):
                t = ctris[s]
                m = _bary(x, y, tri, t, qx, qy, tmp)
                if m > best_min:
                    best_min = m
                    best = t
    if best < 0 or best_min < -max_extrap:
        return -1
    _bary(x, y, tri, best, qx, qy, lam)
    return best


@numba.njit(parallel=True, cache=True)
def _locate_many(x, y, tri, x0, y0, cell, nx, ny, start, ctris, qx, qy, max_extrap):
    n = qx.shape[0]
    tri_out = np.empty(n, dtype=np.int64)
    lam_out = np.empty((n, 3), dtype=np.float64)
    for q in numba.prange(n):
        lam = np.empty(3)
        tmp = np.empty(3)
        t = _locate_one(
            x, y, tri, x0, y0, cell, nx, ny, start, ctris, qx[q], qy[q], max_extrap, lam, tmp
        )
        tri_out[q] = t
        if t < 0:
            lam_out[q, 0] = np.nan
            lam_out[q, 1] = np.nan
            lam_out[q, 2] = np.nan
        else:
            lam_out[q, 0] = lam[0]
            lam_out[q, 1] = lam[1]
            lam_out[q, 2] = lam[2]
    return tri_out, lam_out


def locate(
    locator: TriangleLocator, qx: np.ndarray, qy: np.ndarray, max_extrapolation: float = 0.5
) -> tuple[np.ndarray, np.ndarray]:
    """Find the mesh triangle of each query point and its barycentric coordinates.

    Parameters
    ----------
    locator : TriangleLocator
        The mesh index.
    qx, qy : numpy.ndarray
        Query coordinates, any equal shapes [same unit as the mesh].
    max_extrapolation : float, optional
        Largest allowed negative barycentric coordinate for a point outside the mesh hull
        (see the module notes) [-].

    Returns
    -------
    triangle : numpy.ndarray
        Triangle index per query point (int64), -1 if off the mesh; shape of ``qx``.
    weights : numpy.ndarray
        Barycentric coordinates, shape ``qx.shape + (3,)``, NaN off the mesh.

    Raises
    ------
    ValueError
        If ``qx`` and ``qy`` have different shapes or ``max_extrapolation`` is negative.
    """
    qx = np.asarray(qx, dtype=np.float64)
    qy = np.asarray(qy, dtype=np.float64)
    if qx.shape != qy.shape:
        raise ValueError(f"qx and qy must have equal shapes, got {qx.shape} and {qy.shape}")
    if not max_extrapolation >= 0:
        raise ValueError(f"max_extrapolation must be >= 0, got {max_extrapolation}")
    shape = qx.shape
    t, lam = _locate_many(
        *locator._arrays(),
        np.ascontiguousarray(qx.ravel()),
        np.ascontiguousarray(qy.ravel()),
        float(max_extrapolation),
    )
    return t.reshape(shape), lam.reshape(shape + (3,))


def interpolate_vertex_field(
    locator: TriangleLocator,
    values: np.ndarray,
    qx: np.ndarray,
    qy: np.ndarray,
    max_extrapolation: float = 0.5,
) -> np.ndarray:
    """Linearly interpolate vertex values at query points.

    Parameters
    ----------
    locator : TriangleLocator
        The mesh index.
    values : numpy.ndarray
        Values at the vertices, shape (..., n_vertex) [any unit]. NaN vertex values propagate to
        the points of their triangles.
    qx, qy : numpy.ndarray
        Query coordinates, 1-D of equal length [same unit as the mesh].
    max_extrapolation : float, optional
        See :func:`locate` [-].

    Returns
    -------
    numpy.ndarray
        Interpolated values, shape (..., n_query) [unit of ``values``]; NaN off the mesh.

    Raises
    ------
    ValueError
        If the last axis of ``values`` is not the number of vertices, or the queries are not 1-D.
    """
    values = np.asarray(values, dtype=np.float64)
    if values.shape[-1] != locator.n_vertex:
        raise ValueError(
            f"values must have {locator.n_vertex} entries on the last axis, got {values.shape}"
        )
    qx = np.asarray(qx, dtype=np.float64)
    if qx.ndim != 1:
        raise ValueError(f"qx and qy must be 1-D, got shape {qx.shape}")
    t, lam = locate(locator, qx, qy, max_extrapolation)
    ok = t >= 0
    verts = locator.triangles[np.where(ok, t, 0)]  # (n_query, 3)
    out = np.einsum("...qk,qk->...q", values[..., verts], np.nan_to_num(lam))
    out[..., ~ok] = np.nan
    return out


@numba.njit(parallel=True, cache=True)
def _iterate_kernel(
    x, y, tri, x0, y0, cell, nx, ny, start, ctris, img_x, img_y, ok, max_steps, max_extrap
):
    n_alpha, n_vertex = ok.shape
    out = np.zeros((n_alpha, n_vertex), dtype=np.int16)
    n_work = n_alpha * n_vertex
    for w in numba.prange(n_work):
        a = w // n_vertex
        v = w - a * n_vertex
        if not ok[a, v]:
            continue
        lam = np.empty(3)
        tmp = np.empty(3)
        n = 1
        px = img_x[a, v]
        py = img_y[a, v]
        while n < max_steps:
            t = _locate_one(
                x, y, tri, x0, y0, cell, nx, ny, start, ctris, px, py, max_extrap, lam, tmp
            )
            if t < 0:
                break
            i0, i1, i2 = tri[t, 0], tri[t, 1], tri[t, 2]
            if not (ok[a, i0] and ok[a, i1] and ok[a, i2]):
                break
            nxp = lam[0] * img_x[a, i0] + lam[1] * img_x[a, i1] + lam[2] * img_x[a, i2]
            nyp = lam[0] * img_y[a, i0] + lam[1] * img_y[a, i1] + lam[2] * img_y[a, i2]
            px = nxp
            py = nyp
            n += 1
        out[a, v] = n
    return out


def iterate_constant_alpha(
    locator: TriangleLocator,
    image_x: np.ndarray,
    image_y: np.ndarray,
    success: np.ndarray,
    max_steps: int,
    max_extrapolation: float = 0.5,
) -> np.ndarray:
    """Count consecutive steps under a constant angle by iterating the interpolated map.

    Step 1 of mesh vertex ``v`` at angle index ``a`` is the tabulated one: it succeeds iff
    ``success[a, v]``, landing at ``(image_x[a, v], image_y[a, v])``. Every later step locates the
    current point in the mesh and applies the linear interpolant of the vertex images of its
    triangle; it fails if the point is off the mesh or any of the three vertices failed at that
    angle (see the module notes). Counting stops at ``max_steps``.

    Parameters
    ----------
    locator : TriangleLocator
        The mesh index (vertices are the starting points).
    image_x, image_y : numpy.ndarray
        One-step images of the vertices, shape (n_alpha, n_vertex) [mesh unit]; ignored where
        ``success`` is False.
    success : numpy.ndarray
        Whether the one-step map succeeded, bool, shape (n_alpha, n_vertex).
    max_steps : int
        Cap on the count [-], >= 1.
    max_extrapolation : float, optional
        See :func:`locate` [-].

    Returns
    -------
    numpy.ndarray
        Number of consecutive successful steps, int16, shape (n_alpha, n_vertex), in
        [0, max_steps].

    Raises
    ------
    ValueError
        On shape mismatches or a ``max_steps`` outside [1, 32767].
    """
    ok = np.ascontiguousarray(success, dtype=np.bool_)
    ix = np.ascontiguousarray(image_x, dtype=np.float64)
    iy = np.ascontiguousarray(image_y, dtype=np.float64)
    if ok.ndim != 2 or ok.shape[1] != locator.n_vertex:
        raise ValueError(f"success must have shape (n_alpha, {locator.n_vertex}), got {ok.shape}")
    if ix.shape != ok.shape or iy.shape != ok.shape:
        raise ValueError(
            f"image_x/image_y must have shape {ok.shape}, got {ix.shape} and {iy.shape}"
        )
    max_steps = int(max_steps)
    if not 1 <= max_steps <= np.iinfo(np.int16).max:
        raise ValueError(f"max_steps must be in [1, 32767], got {max_steps}")
    # a success with a non-finite image cannot be iterated: count it as failed
    ok = ok & np.isfinite(ix) & np.isfinite(iy)
    return _iterate_kernel(*locator._arrays(), ix, iy, ok, max_steps, float(max_extrapolation))


def iterate_table(
    locator: TriangleLocator,
    table: OneStepTable,
    params: Params,
    max_steps: int,
    max_extrapolation: float = 0.5,
) -> np.ndarray:
    """:func:`iterate_constant_alpha` on a one-step table of the mesh vertices.

    Parameters
    ----------
    locator : TriangleLocator
        The mesh index in hat coordinates; its vertices are the table's points.
    table : OneStepTable
        One-step results of one gait at the mesh vertices, (n_alpha, n_vertex).
    params : slipgait.Params
        Model parameters (the hat coordinates of the images).
    max_steps : int
        Cap on the count [-].
    max_extrapolation : float, optional
        See :func:`locate` [-].

    Returns
    -------
    numpy.ndarray
        int16 counts, shape (n_alpha, n_vertex).
    """
    rh, vyh = table.hat_images(params)
    return iterate_constant_alpha(locator, rh, vyh, table.success, max_steps, max_extrapolation)
