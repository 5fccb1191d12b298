"""The lookahead field of the constructed example: grid windows on a coarse mesh.

For every vertex of a coarse disk mesh and every angle of a grid, the step of each gait is
simulated once; the run of successful grid angles through an angle gives its *grid window*
(width) and *grid margin* (distance to the nearer end of the run, half a grid step inside the
last successful angle). The field answers two questions about a point of the section: how
wide the widest window of a gait is there (linear interpolation), and how many steps of one
gait, well inside their windows, lead from there to a point where the next gait has a wide
window (a dynamic-programming distance on the mesh, nearest-vertex interpolation).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from slipgait.analyses.interpolation import build_locator, interpolate_vertex_field, locate
from slipgait.analyses.search import steps_to_go
from slipgait.analyses.table import OneStepTable
from slipgait.analyses.transition_example.sequence import ALPHA_RANGE
from slipgait.analyses.windows import grid_windows
from slipgait.mesh import disk_mesh
from slipgait.params import Params, Tolerances
from slipgait.vocabulary import GAITS

__all__ = ["LookaheadField", "expand_grid"]

_DP_SWEEPS = 40  # cap on the relaxation sweeps of the distance field [-]


def expand_grid(gait: str, r: NDArray, vy: NDArray, grid: NDArray, params: Params, tol):
    """One step of ``gait`` from every point at every grid angle.

    Returns
    -------
    ok, r2, vy2 : numpy.ndarray
        Success and image [m, m/s], shape (n_point, n_grid) (point first: one row per point,
        as :func:`slipgait.analyses.windows.grid_windows` takes them).
    """
    table = OneStepTable.from_states(gait, r, vy, grid, params, tol)
    return table.success.T, table.r.T, table.vy.T


class LookaheadField:
    """Coarse viability field on a disk mesh and DP distances to transition-ready points.

    Parameters
    ----------
    params, tol : Params, Tolerances
        Model and integrator.
    n_vertices : int
        Vertices of the coarse mesh [-].
    d_alpha : float
        Angle step of the grid [degree].
    """

    def __init__(self, params: Params, tol: Tolerances, n_vertices: int, d_alpha: float):
        self.params = params
        mesh = disk_mesh(params, n_vertices)
        self.r = np.asarray(mesh["r"].values)
        self.vy = np.asarray(mesh["vy"].values)
        self.locator = build_locator(
            mesh["r_hat"].values, mesh["vy_hat"].values, mesh["triangles"].values
        )
        self.grid = np.round(np.arange(ALPHA_RANGE[0], ALPHA_RANGE[1] + 1e-9, d_alpha), 6)
        self.d_alpha = d_alpha
        self.data = {}
        for g in GAITS:
            ok, r2, v2 = expand_grid(g, self.r, self.vy, self.grid, params, tol)
            width, margin = grid_windows(ok, d_alpha)
            self.data[g] = (ok, r2, v2, width, margin, np.maximum(width.max(axis=1), 0.0))
        self._dist: dict[tuple[str, str, float], NDArray] = {}

    def widest(self, gait: str) -> NDArray:
        """Widest grid window of ``gait`` at each mesh vertex [degree] (0 where none)."""
        return self.data[gait][5]

    def width(self, gait: str, r: NDArray, vy: NDArray) -> NDArray:
        """Interpolated widest window of ``gait`` at points [degree]."""
        rh, vh = self.params.to_hat(r, vy)
        w = interpolate_vertex_field(
            self.locator, self.widest(gait), np.asarray(rh), np.asarray(vh)
        )
        return np.nan_to_num(w, nan=0.0)

    def _vertex_distance(self, g: str, h: str, min_margin: float) -> NDArray:
        ok, r2, v2, width, margin, _ = self.data[g]
        good = (margin >= min_margin) & (margin >= 0.25 * width)
        i, j = np.nonzero(good)
        rh, vh = self.params.to_hat(r2[i, j], v2[i, j])
        nv = self._nearest(np.asarray(rh), np.asarray(vh))
        level0 = np.where(self.widest(h) >= 2.0 * min_margin, 0.0, np.inf)
        # a landing point off the mesh is no edge
        edge = nv >= 0
        return steps_to_go(level0, i[edge], nv[edge], _DP_SWEEPS)

    def distance(self, g: str, h: str, min_margin: float, r: NDArray, vy: NDArray) -> NDArray:
        """Steps of gait g (well inside their windows) to a point where h has a 2*margin window."""
        key = (g, h, float(min_margin))
        if key not in self._dist:
            self._dist[key] = self._vertex_distance(g, h, min_margin)
        d = self._dist[key]
        rh, vh = self.params.to_hat(r, vy)
        nv = self._nearest(np.asarray(rh, float), np.asarray(vh, float))
        return np.where(nv >= 0, d[np.maximum(nv, 0)], np.inf)

    def _nearest(self, rh: NDArray, vh: NDArray) -> NDArray:
        t, lam = locate(self.locator, rh, vh)
        verts = self.locator.triangles[np.where(t >= 0, t, 0)]
        pick = verts[np.arange(verts.shape[0]), np.argmax(np.nan_to_num(lam, nan=-1.0), axis=1)]
        return np.where(t >= 0, pick, -1)
