"""Steps to go on a grid of the disk: the ranking of the planner's beam search.

The grid has ``n`` x ``n`` cells in hat coordinates; its states are the cell centres inside the
disk with r < r0. The one-step results of every gait on the cell centres are
:class:`~slipgait.analyses.table.OneStepTable` s; a step's image is snapped to the nearest
cell centre, and the steps to go are the backward induction of
:func:`slipgait.analyses.search.steps_to_go` over these snapped steps.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from slipgait.analyses.planner.targets import TargetSet, landing_brackets
from slipgait.analyses.search import image_edges, steps_to_go
from slipgait.analyses.table import OneStepTable
from slipgait.analyses.windows import grid_margins
from slipgait.params import Params, Tolerances

__all__ = ["CellMap", "levels"]


@dataclass
class CellMap:
    """One-step maps on a grid of the disk, with the images snapped to the grid.

    Per gait (computed on first use, :meth:`gait`): ``tables[g]`` the one-step table on the
    cell centres, and ``image[g]`` (n_state, n_alpha) the index of the grid point nearest to the
    image of a successful step whose grid margin is at least one grid angle (-1 otherwise).
    ``ok``, ``r_img`` and ``vy_img`` give the table's success and images state-major,
    (n_state, n_alpha).
    """

    params: Params
    tol: Tolerances
    alphas: NDArray
    n: int
    r: NDArray
    vy: NDArray
    index: NDArray  # (n, n) -> state index or -1
    tables: dict[str, OneStepTable] = field(default_factory=dict)
    image: dict[str, NDArray] = field(default_factory=dict)

    @classmethod
    def build(cls, params: Params, tol: Tolerances, alphas: NDArray, n: int) -> CellMap:
        """The grid of ``n`` x ``n`` cells over the disk (no maps computed yet)."""
        u = ((np.arange(n) + 0.5) / n * 2.0 - 1.0) * params.L
        uu, ww = np.meshgrid(u, u, indexing="ij")
        r_all, vy_all = params.from_hat(uu, ww)
        inside = (uu**2 + ww**2 < params.L**2) & (r_all < params.r0)
        index = np.full((n, n), -1, dtype=np.int64)
        index[inside] = np.arange(int(inside.sum()))
        return cls(params, tol, alphas, n, r_all[inside], vy_all[inside], index)

    def ok(self, g: str) -> NDArray:
        """Step success of gait ``g``, (n_state, n_alpha)."""
        return self.tables[g].success.T

    def r_img(self, g: str) -> NDArray:
        """r of the images of gait ``g`` [m], (n_state, n_alpha)."""
        return self.tables[g].r.T

    def vy_img(self, g: str) -> NDArray:
        """vy of the images of gait ``g`` [m/s], (n_state, n_alpha)."""
        return self.tables[g].vy.T

    def nearest(self, r: NDArray, vy: NDArray) -> NDArray:
        """Index of the grid point nearest to each section point (-1 if none)."""
        p = self.params
        r_hat, vy_hat = p.to_hat(r, vy)
        with np.errstate(invalid="ignore"):
            i = np.floor((np.asarray(r_hat) / p.L + 1.0) * 0.5 * self.n)
            j = np.floor((np.asarray(vy_hat) / p.L + 1.0) * 0.5 * self.n)
        good = np.isfinite(i) & np.isfinite(j) & (i >= 0) & (i < self.n) & (j >= 0) & (j < self.n)
        out = np.full(np.shape(r), -1, dtype=np.int64)
        out[good] = self.index[i[good].astype(np.int64), j[good].astype(np.int64)]
        return out

    def pessimistic(self, level: NDArray, r: NDArray, vy: NDArray) -> NDArray:
        """Largest ``level`` over the (up to) four grid points around each section point.

        Grid points outside the disk or the stance domain are left out; inf where none is left.
        """
        p = self.params
        r_hat, vy_hat = p.to_hat(r, vy)
        fi = (np.asarray(r_hat) / p.L + 1.0) * 0.5 * self.n - 0.5
        fj = (np.asarray(vy_hat) / p.L + 1.0) * 0.5 * self.n - 0.5
        i0 = np.floor(fi).astype(np.int64)
        j0 = np.floor(fj).astype(np.int64)
        worst = np.full(np.shape(r), -np.inf)
        for di in (0, 1):
            for dj in (0, 1):
                i, j = i0 + di, j0 + dj
                good = (i >= 0) & (i < self.n) & (j >= 0) & (j < self.n)
                idx = np.full(np.shape(r), -1, dtype=np.int64)
                idx[good] = self.index[i[good], j[good]]
                value = np.where(idx >= 0, level[np.maximum(idx, 0)], -np.inf)
                worst = np.maximum(worst, value)
        return np.where(np.isfinite(worst) | (worst > 0), worst, np.inf)

    def gait(self, g: str) -> None:
        """Compute the maps of gait ``g`` if not done yet."""
        if g in self.tables:
            return
        table = OneStepTable.from_states(g, self.r, self.vy, self.alphas, self.params, self.tol)
        self.tables[g] = table
        margins = grid_margins(self.alphas, self.ok(g))
        step_deg = self.alphas[1] - self.alphas[0] if self.alphas.size > 1 else 0.0
        img = self.nearest(self.r_img(g), self.vy_img(g))
        img[~(margins >= step_deg - 1e-9)] = -1
        self.image[g] = img


def levels(
    cm: CellMap,
    target: TargetSet,
    alphas: NDArray,
    gaits: Sequence[str],
    depth: int,
    start: NDArray | None = None,
) -> NDArray:
    """Steps to go [-] from each grid point to a landing on the target curve (inf: none found).

    Without ``start``, level 1 are the points from which a step of the target gait lands on the
    curve (a sign change of vy' between neighbouring successful grid angles with the landing r'
    on the curve). Level k + 1: a step of one of ``gaits`` maps the point to a grid point of
    level k (at most ``depth`` more levels). ``start`` replaces the initial levels (to chain the
    modes of a transition).
    """
    for g in (*gaits, target.gait):
        cm.gait(g)
    if start is None:
        level = np.full(cm.r.size, np.inf)
        g = target.gait
        rows, _, _ = landing_brackets(target, alphas, cm.ok(g), cm.r_img(g), cm.vy_img(g))
        level[np.unique(rows)] = 1.0
    else:
        level = np.array(start, dtype=float)
    source, dest = image_edges([cm.image[g].T for g in gaits])
    return steps_to_go(level, source, dest, depth)
