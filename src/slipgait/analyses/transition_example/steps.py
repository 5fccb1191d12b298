"""One-gait steps over arrays: the paper's interpolated step and the direct step.

Interpolated step (the paper's method)
    The point is located in the mesh (hat coordinates,
    :func:`slipgait.analyses.interpolation.locate`); the step of gait g at the tabulated angle
    succeeds iff all three vertices of its triangle succeeded with gait g at that angle (the
    conservative rule of :func:`slipgait.analyses.interpolation.iterate_constant_alpha`: a
    linear interpolant of the map exists only where the three vertex images exist, as MATLAB's
    triangle interpolation returns NaN when a vertex value is NaN), and the image is the
    barycentric combination of the vertex images. Every step is interpolated, the first one
    included (initial conditions are arbitrary points).
Direct step
    :func:`slipgait.step_arrays`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from slipgait.analyses.interpolation import TriangleLocator, build_locator, locate
from slipgait.analyses.table import OneStepTable
from slipgait.maps import step_arrays, sweep
from slipgait.mesh import disk_mesh
from slipgait.params import Params, Tolerances, check_alpha_deg
from slipgait.vocabulary import GAITS, Gait, is_success

__all__ = ["SectionMaps", "StepFn", "direct_step_fn", "interpolated_step_fn", "section_maps"]

#: A one-gait step over arrays: (gait code, r [m], vy [m/s], step index, alpha [degree]) ->
#: (success mask, r' [m], vy' [m/s]).
StepFn = Callable[[int, NDArray, NDArray, int, NDArray], tuple[NDArray, NDArray, NDArray]]


@dataclass(frozen=True)
class SectionMaps:
    """One-step maps of R, W, GR on the vertices of a disk mesh at a few angles.

    Attributes
    ----------
    alphas : numpy.ndarray
        Tabulated angles of attack [degree], sorted, shape (n_alpha,).
    locator : TriangleLocator
        The mesh in hat coordinates [m].
    success : numpy.ndarray
        bool (3, n_alpha, n_vertex): the step of gait R, W, GR (the order of
        :data:`slipgait.vocabulary.GAITS`) succeeded.
    r_hat, vy_hat : numpy.ndarray
        Images in hat coordinates [m], (3, n_alpha, n_vertex), NaN where not successful.
    params : Params
        Model parameters of the maps.
    """

    alphas: NDArray
    locator: TriangleLocator
    success: NDArray
    r_hat: NDArray
    vy_hat: NDArray
    params: Params

    @property
    def n_vertices(self) -> int:
        """Number of mesh vertices."""
        return self.locator.n_vertex

    @property
    def spacing(self) -> float:
        """Mean vertex spacing sqrt(pi L^2 / n_vertex) [m, hat coordinates]."""
        return float(self.params.L * math.sqrt(math.pi / self.n_vertices))

    def alpha_index(self, alpha: float) -> int:
        """Index of a tabulated angle [degree]; ValueError if it is not tabulated."""
        i = int(np.argmin(np.abs(self.alphas - float(alpha))))
        if abs(self.alphas[i] - float(alpha)) > 1e-9:
            raise ValueError(f"angle {alpha!r} degree is not tabulated in these maps")
        return i

    def describe(self) -> dict[str, Any]:
        """JSON-ready summary: vertex and triangle counts, spacing, angles."""
        return {
            "n_vertices": self.n_vertices,
            "n_triangles": self.locator.n_triangle,
            "spacing_hat": self.spacing,
            "spacing_over_L": self.spacing / self.params.L,
            "alphas": [float(a) for a in self.alphas],
        }


def section_maps(
    alphas_deg: Sequence[float],
    params: Params,
    tol: Tolerances,
    n_vertices: int,
) -> SectionMaps:
    """Tabulate R, W and GR on a disk mesh (:func:`slipgait.mesh.disk_mesh`) at given angles.

    Parameters
    ----------
    alphas_deg : sequence of float
        Angles of attack [degree]; duplicates are removed.
    params : Params
        Model parameters.
    tol : Tolerances
        Integrator tolerances.
    n_vertices : int
        Mesh vertices (the paper: 65896) [-].

    Returns
    -------
    SectionMaps
    """
    alphas = np.unique(np.asarray([check_alpha_deg(a) for a in alphas_deg], dtype=np.float64))
    if alphas.size == 0:
        raise ValueError("alphas_deg must hold at least one angle")
    mesh = disk_mesh(params, n_vertices)
    r0, vy0 = mesh["r"].values, mesh["vy"].values
    out = sweep(r0, vy0, alphas, params, tol)
    # the one table of one-step results per gait, stacked in the order of GAITS
    tables = [OneStepTable.from_sweep(out, gait, alphas, r0, vy0) for gait in GAITS]
    success = np.stack([t.success for t in tables])
    hat = [t.hat_images(params) for t in tables]  # NaN where not successful
    r_hat = np.stack([h[0] for h in hat])
    vy_hat = np.stack([h[1] for h in hat])
    locator = build_locator(mesh["r_hat"].values, mesh["vy_hat"].values, mesh["triangles"].values)
    return SectionMaps(alphas, locator, success, r_hat, vy_hat, params)


def interpolated_step_fn(maps: SectionMaps) -> StepFn:
    """The paper's interpolated step as a :data:`StepFn` (see the module notes).

    The angle of each call must be one of ``maps.alphas`` (one angle per call).
    """
    tri = maps.locator.triangles

    def fn(code: int, r: NDArray, vy: NDArray, k: int, alpha: NDArray):
        a = np.unique(alpha)
        if a.size != 1:
            raise ValueError("the interpolated step takes one tabulated angle per call")
        ai = maps.alpha_index(float(a[0]))
        gi = GAITS.index(Gait(code).name)
        rh, vh = maps.params.to_hat(r, vy)
        t, lam = locate(maps.locator, np.asarray(rh, float), np.asarray(vh, float))
        inside = t >= 0
        verts = tri[np.where(inside, t, 0)]
        ok = inside & maps.success[gi, ai][verts].all(axis=1)
        w = np.nan_to_num(lam)
        with np.errstate(invalid="ignore"):
            rh2 = np.einsum("qk,qk->q", np.nan_to_num(maps.r_hat[gi, ai][verts]), w)
            vh2 = np.einsum("qk,qk->q", np.nan_to_num(maps.vy_hat[gi, ai][verts]), w)
        r2, vy2 = maps.params.from_hat(rh2, vh2)
        return ok, np.where(ok, r2, np.nan), np.where(ok, vy2, np.nan)

    return fn


def direct_step_fn(params: Params, tol: Tolerances) -> StepFn:
    """Direct simulation (:func:`slipgait.step_arrays`) as a :data:`StepFn`."""

    def fn(code: int, r: NDArray, vy: NDArray, k: int, alpha: NDArray):
        if r.size == 0:
            return np.zeros(0, dtype=bool), r.copy(), vy.copy()
        res = step_arrays(Gait(code).name, r, vy, alpha, params, tol)
        return is_success(res["outcome"]), np.asarray(res["r"]), np.asarray(res["vy"])

    return fn
