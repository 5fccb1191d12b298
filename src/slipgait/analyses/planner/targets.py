"""The target set of a plan: the symmetric fixed points of the target gait, a curve on vy = 0."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from slipgait.analyses.fixed_points import fixed_point_at_radius
from slipgait.params import Params, Tolerances

__all__ = ["TargetSet", "landing_brackets"]


@dataclass(frozen=True)
class TargetSet:
    """Symmetric fixed points of one gait over an angle grid: a curve on vy = 0.

    Attributes
    ----------
    gait : str
        The gait.
    alphas : numpy.ndarray
        Angle grid [degree].
    r : numpy.ndarray
        r* (branch, alpha) [m], NaN where there is none.
    stable : numpy.ndarray
        bool (branch, alpha).
    """

    gait: str
    alphas: NDArray
    r: NDArray
    stable: NDArray

    @property
    def has_stable(self) -> bool:
        """Whether some grid fixed point is stable."""
        return bool(self.stable.any())

    @property
    def empty(self) -> bool:
        """Whether there is no fixed point at all."""
        return not bool(np.isfinite(self.r).any())

    def segments(self, stable_only: bool) -> list[tuple[float, float, float, float, bool]]:
        """(alpha_a, alpha_b, r_a, r_b, stable) of neighbouring grid fixed points on a branch.

        With ``stable_only`` only segments with both ends stable.
        """
        out = []
        for b in range(self.r.shape[0]):
            rb, sb = self.r[b], self.stable[b]
            for i in range(self.alphas.size - 1):
                if not (np.isfinite(rb[i]) and np.isfinite(rb[i + 1])):
                    continue
                st = bool(sb[i] and sb[i + 1])
                if stable_only and not st:
                    continue
                out.append((float(self.alphas[i]), float(self.alphas[i + 1]), rb[i], rb[i + 1], st))
        return out

    def r_intervals(self, stable_only: bool) -> NDArray:
        """[r_min, r_max] [m] of every segment, shape (n, 2)."""
        segs = self.segments(stable_only)
        if not segs:
            return np.empty((0, 2))
        return np.array([(min(s[2], s[3]), max(s[2], s[3])) for s in segs])

    def contains(
        self, r: NDArray | float, stable_only: bool, pad: NDArray | float = 0.0
    ) -> NDArray:
        """Whether r [m] lies in some segment's r-interval, padded by ``pad`` [m]."""
        iv = self.r_intervals(stable_only)
        r = np.atleast_1d(np.asarray(r, dtype=float))
        pad = np.broadcast_to(np.asarray(pad, dtype=float), r.shape)
        if iv.shape[0] == 0:
            return np.zeros(r.shape, dtype=bool)
        lo = iv[None, :, 0] - pad[:, None]
        hi = iv[None, :, 1] + pad[:, None]
        return np.any((lo <= r[:, None]) & (r[:, None] <= hi), axis=1)

    def solve_alpha(self, r: float, params: Params, tol: Tolerances) -> tuple[float, bool] | None:
        """Angle alpha* at which (r, 0) is a fixed point, and whether its segment is stable.

        Segments whose r-interval contains r are tried, stable ones first.
        """
        segs = [s for s in self.segments(False) if min(s[2], s[3]) <= r <= max(s[2], s[3])]
        segs.sort(key=lambda s: not s[4])
        for a0, a1, _, _, st in segs:
            alpha = fixed_point_at_radius(self.gait, r, a0, a1, params, tol)
            if alpha is not None:
                return alpha, st
        return None


def landing_brackets(
    target: TargetSet, alphas: NDArray, ok: NDArray, r_img: NDArray, vy_img: NDArray
) -> tuple[NDArray, NDArray, NDArray]:
    """Grid brackets (i, i + 1) of a landing on the target curve, per row.

    Returns the row index, the bracket's lower grid index and whether the interpolated landing
    r' lies on the stable part.
    """
    both = ok[:, :-1] & ok[:, 1:]
    v0, v1 = vy_img[:, :-1], vy_img[:, 1:]
    with np.errstate(invalid="ignore"):
        change = both & ((v0 == 0.0) | (np.sign(v0) != np.sign(v1)))
    rows, cols = np.nonzero(change)
    if rows.size == 0:
        empty = np.empty(0, dtype=np.int64)
        return empty, empty, np.empty(0, dtype=bool)
    a, b = v0[rows, cols], v1[rows, cols]
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(a != b, a / (a - b), 0.0)
    r0, r1 = r_img[rows, cols], r_img[rows, cols + 1]
    r_land = r0 + t * (r1 - r0)
    pad = 2.0 * np.abs(r1 - r0) + 1e-6
    on = target.contains(r_land, False, pad)
    on_stable = target.contains(r_land, True, pad)
    return rows[on], cols[on], on_stable[on]
