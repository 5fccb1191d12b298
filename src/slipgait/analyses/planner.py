"""Gait-transition planner: angle sequences that bring the SLIP into a fixed point of a gait.

The controller of the paper's Discussion: from a state on the section S, choose step by step a
gait and an angle of attack, preferring angles with a wide viable window, until the system
reaches a fixed point of the target gait, where constant-alpha steps of that gait continue.

Definitions (the exact choices; the book repeats them)
------------------------------------------------------
Target set
    The symmetric fixed points (r*, 0) of the target gait (:mod:`slipgait.analyses.fixed_points`)
    over
    the planner's angle grid: a curve on the diameter vy = 0 of the disk. Its *stable* part
    (all eigenvalues inside the unit circle) is preferred; a gait without stable fixed points
    at this energy can still be reached on its unstable part unless ``require_stable`` is set,
    and the plan says which one it reached.
Goal
    A step whose image x' = (r', vy') has vy' = 0 (the landing angle is refined by Brent's
    method to |vy'| ~ 1e-12 m/s) and whose r' is a fixed point of the target gait at some angle
    alpha* (solved by :func:`slipgait.analyses.fixed_points.fixed_point_at_radius`), verified by
    ``hold_steps`` steps of the target gait at the constant angle alpha* from x'.
Margin
    For a step of gait g at the state x with angle alpha: the viable window is the interval of
    angles around alpha on which the step of gait g from x succeeds (its ends refined by
    bisection to :data:`WINDOW_TOL`; the planner's angle range bounds it); the margin is the
    distance from alpha to the nearer end [degree].
Search
    Beam search over states. A node is expanded with :func:`slipgait.step_arrays` on the angle
    grid for every allowed gait (with ``from_gait``: steps of that gait, then of the target gait
    only; without: any gait); a successful grid angle whose grid neighbours both succeed is a
    child (its grid margin is its distance to the ends of the run of successful grid angles).
    Neighbouring successful grid angles of a target-gait step with a sign change of vy' and a
    landing r' on the target curve are goal candidates. Ranking: an estimate of the steps still
    needed, computed once by backward induction over the one-step maps on an ``n_cells`` x
    ``n_cells`` grid of the disk (every other grid angle; images snapped to the nearest grid
    point; at a state, the mean of the value at the nearest grid point and the largest value
    around it), minus a reward of up to 0.5 for the path's smallest grid margin. Half of the beam
    is the best-ranked children (states closer than 2 % of L to a better one merged), the other
    half the children farthest from those already kept (farthest-point sampling, for
    exploration). The search stops at the first depth with a plan whose smallest margin is at
    least ``good_margin`` (on a stable goal, when the target has one), or ``extra_depth`` depths
    after the first plan. The best plan: stable goal first, then the smallest margin (up to
    ``good_margin``), then fewer steps.
Monte Carlo
    Each trial executes the plan with every angle perturbed by N(0, sigma^2) noise and re-plans
    from the state actually reached after every step (feedback). A trial succeeds when a step
    lands in the goal band |vy| < :data:`GOAL_VY_TOL` at an r where the target gait has a fixed
    point, within ``2 * max_steps`` steps and without a failed step.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq

from slipgait.analyses.fixed_points import fixed_point_at_radius, fixed_point_curves, map_jacobian
from slipgait.maps import iterate, step, step_arrays
from slipgait.params import GAITS, Params, Tolerances, check_alpha_deg, check_gait

__all__ = [
    "GOAL_VY_TOL",
    "WINDOW_TOL",
    "MonteCarloResult",
    "Plan",
    "PlannedStep",
    "Planner",
    "TargetSet",
    "plan_transition",
]

#: Half-width of the goal band around vy = 0 [m/s] (the paper's neighbourhood of E_inf).
GOAL_VY_TOL = 1e-3
#: Bisection tolerance of the ends of a viable window [degree].
WINDOW_TOL = 1e-4
#: States closer than this fraction of L are merged in the beam [-].
_MERGE_CELL = 0.02


# --------------------------------------------------------------------------------------------
# target set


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


def _landing_brackets(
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


# --------------------------------------------------------------------------------------------
# cell map: steps-to-go on a grid of the disk


@dataclass
class _CellMap:
    """One-step maps on a grid of the disk, with the images snapped to the grid.

    The grid has ``n`` x ``n`` cells in hat coordinates; its points are the cell centres inside
    the disk with r < r0. Per gait (computed on first use): ``ok`` (n_state, n_alpha) step
    success, ``r_img`` / ``vy_img`` the images, and ``image`` the index of the grid point
    nearest to the image of a successful step whose grid margin is at least one grid angle
    (-1 otherwise).
    """

    params: Params
    tol: Tolerances
    alphas: NDArray
    n: int
    r: NDArray
    vy: NDArray
    index: NDArray  # (n, n) -> state index or -1
    ok: dict = field(default_factory=dict)
    image: dict = field(default_factory=dict)
    r_img: dict = field(default_factory=dict)
    vy_img: dict = field(default_factory=dict)

    @classmethod
    def build(cls, params: Params, tol: Tolerances, alphas: NDArray, n: int) -> _CellMap:
        u = ((np.arange(n) + 0.5) / n * 2.0 - 1.0) * params.L
        uu, ww = np.meshgrid(u, u, indexing="ij")
        r_all, vy_all = params.from_hat(uu, ww)
        inside = (uu**2 + ww**2 < params.L**2) & (r_all < params.r0)
        index = np.full((n, n), -1, dtype=np.int64)
        index[inside] = np.arange(int(inside.sum()))
        return cls(params, tol, alphas, n, r_all[inside], vy_all[inside], index)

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
        if g in self.ok:
            return
        n_a, r, vy = self.alphas.size, self.r, self.vy
        res = step_arrays(
            g,
            np.repeat(r, n_a),
            np.repeat(vy, n_a),
            np.tile(self.alphas, r.size),
            self.params,
            self.tol,
        )
        ok = (res["outcome"] == 0).reshape(r.size, n_a)
        r_img = res["r"].reshape(r.size, n_a)
        vy_img = res["vy"].reshape(r.size, n_a)
        margins = _grid_margins(self.alphas, ok)
        step_deg = self.alphas[1] - self.alphas[0] if self.alphas.size > 1 else 0.0
        img = self.nearest(r_img, vy_img)
        img[~(margins >= step_deg - 1e-9)] = -1
        self.ok[g], self.image[g], self.r_img[g], self.vy_img[g] = ok, img, r_img, vy_img


def _levels(
    cm: _CellMap,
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
    level k. ``start`` replaces the initial levels (to chain the modes of a transition).
    """
    for g in (*gaits, target.gait):
        cm.gait(g)
    if start is None:
        level = np.full(cm.r.size, np.inf)
        g = target.gait
        rows, _, _ = _landing_brackets(target, alphas, cm.ok[g], cm.r_img[g], cm.vy_img[g])
        level[np.unique(rows)] = 1.0
    else:
        level = np.array(start, dtype=float)
    for _ in range(int(depth)):
        new = level.copy()
        for g in gaits:
            img = cm.image[g]
            reach = np.where(img >= 0, level[np.maximum(img, 0)], np.inf)
            new = np.minimum(new, 1.0 + reach.min(axis=1))
        if np.array_equal(new, level):
            break
        level = new
    return level


# --------------------------------------------------------------------------------------------
# results


@dataclass(frozen=True)
class PlannedStep:
    """One step of a plan.

    Attributes
    ----------
    gait : str
        Gait of the step.
    alpha : float
        Angle of attack [degree].
    r_before, vy_before : float
        State on S before the step [m, m/s].
    r, vy : float
        State on S after the step [m, m/s].
    window : tuple of float
        Viable window (alpha_min, alpha_max) of the gait at ``(r_before, vy_before)`` that
        contains alpha [degree].
    margin : float
        min(alpha - alpha_min, alpha_max - alpha) [degree].
    landing : bool
        Whether this is the step onto the target's fixed point.
    goal_tolerance : float or None
        For the landing step: the angle error [degree] that keeps |vy'| below
        :data:`GOAL_VY_TOL`, from the slope d vy'/d alpha.
    """

    gait: str
    alpha: float
    r_before: float
    vy_before: float
    r: float
    vy: float
    window: tuple[float, float]
    margin: float
    landing: bool = False
    goal_tolerance: float | None = None

    def as_dict(self) -> dict:
        """JSON-ready dict."""
        return {
            "gait": self.gait,
            "alpha": self.alpha,
            "r_before": self.r_before,
            "vy_before": self.vy_before,
            "r": self.r,
            "vy": self.vy,
            "window": list(self.window),
            "margin": self.margin,
            "landing": self.landing,
            "goal_tolerance": self.goal_tolerance,
        }


@dataclass(frozen=True)
class Plan:
    """An angle sequence from a state to a fixed point of the target gait.

    Attributes
    ----------
    ok : bool
        Whether a verified plan was found.
    reason : str
        Why not, when not ok ("" otherwise).
    target : str
        Target gait.
    start : tuple of float
        (r [m], vy [m/s]) of the start.
    steps : list of PlannedStep
        The steps, the landing step last.
    goal : dict
        The fixed point reached: ``gait``, ``alpha`` [degree], ``r`` [m], ``vy`` [m/s],
        ``stable``, ``eigenvalues`` ([re, im] pairs), ``hold_steps`` (constant-alpha steps
        verified), ``window`` and ``margin`` of the hold angle [degree].
    verified : bool
        The whole sequence, hold included, succeeded under direct simulation
        (:func:`slipgait.iterate`).
    """

    ok: bool
    reason: str
    target: str
    start: tuple[float, float]
    steps: list[PlannedStep] = field(default_factory=list)
    goal: dict = field(default_factory=dict)
    verified: bool = False

    @property
    def alphas(self) -> list[float]:
        """Angles of the steps [degree]."""
        return [s.alpha for s in self.steps]

    @property
    def gaits(self) -> list[str]:
        """Gaits of the steps."""
        return [s.gait for s in self.steps]

    @property
    def min_margin(self) -> float:
        """Smallest margin of the steps [degree] (NaN without steps)."""
        return min((s.margin for s in self.steps), default=math.nan)

    def as_dict(self) -> dict:
        """JSON-ready dict."""
        return {
            "ok": self.ok,
            "reason": self.reason,
            "target": self.target,
            "start": {"r": self.start[0], "vy": self.start[1]},
            "steps": [s.as_dict() for s in self.steps],
            "alphas": self.alphas,
            "gaits": self.gaits,
            "min_margin": self.min_margin,
            "goal": self.goal,
            "verified": self.verified,
        }


@dataclass(frozen=True)
class MonteCarloResult:
    """Closed-loop execution of a plan with angle noise.

    Attributes
    ----------
    sigma : float
        Standard deviation of the angle noise [degree].
    trials, successes : int
        Number of trials and of successful ones.
    outcomes : dict
        Count of each way a trial ended ("success", a step outcome name, "no_plan",
        "step_budget").
    mean_steps : float
        Mean number of steps of the successful trials [-].
    seed : int
        Seed of the noise generator.
    """

    sigma: float
    trials: int
    successes: int
    outcomes: dict
    mean_steps: float
    seed: int

    @property
    def success_rate(self) -> float:
        """successes / trials [-]."""
        return self.successes / self.trials if self.trials else math.nan

    def as_dict(self) -> dict:
        """JSON-ready dict."""
        return {
            "sigma": self.sigma,
            "trials": self.trials,
            "successes": self.successes,
            "success_rate": self.success_rate,
            "outcomes": dict(self.outcomes),
            "mean_steps": self.mean_steps,
            "seed": self.seed,
        }


# --------------------------------------------------------------------------------------------
# search


@dataclass
class _Node:
    r: float
    vy: float
    path: tuple  # of (gait, alpha [degree], r_before [m], vy_before [m/s])
    margin: float  # smallest grid margin along the path [degree]
    switched: bool  # a step of the target gait has been taken


def _grid_margins(alphas: NDArray, success: NDArray) -> NDArray:
    """Distance [degree] of each successful grid angle to the ends of its run (NaN where failing).

    ``success`` has shape (n_row, n_alpha); runs are taken along the last axis.
    """
    success = np.asarray(success, dtype=bool)
    n = success.shape[-1]
    idx = np.arange(n)
    # index of the first angle of the current run (from the left) and of its last one
    start = np.where(success, -1, idx)
    start = np.maximum.accumulate(start, axis=-1) + 1
    end_r = np.where(success[..., ::-1], -1, idx)
    end_r = np.maximum.accumulate(end_r, axis=-1) + 1
    end = (n - 1) - end_r[..., ::-1]
    lo = alphas[np.clip(start, 0, n - 1)]
    hi = alphas[np.clip(end, 0, n - 1)]
    out = np.minimum(alphas - lo, hi - alphas)
    return np.where(success, out, np.nan)


class _Failed(Exception):
    pass


class Planner:
    """Beam-search planner of gait transitions on the one-step maps.

    Parameters
    ----------
    params : Params, optional
        Model parameters and energy (default: paper Table I).
    tol : Tolerances, optional
        Integrator tolerances.
    alpha_min, alpha_max : float, optional
        Range of the angles of attack [degree].
    alpha_step : float, optional
        Spacing of the candidate angles [degree].
    beam_width : int, optional
        States kept per depth [-].
    hold_steps : int, optional
        Constant-alpha steps of the target gait that verify the goal [-].
    good_margin : float, optional
        A plan whose smallest margin reaches this ends the search [degree].
    extra_depth : int, optional
        Depths searched after the first plan for a more robust one [-].
    require_stable : bool, optional
        Accept only stable fixed points of the target gait as goals.
    n_grid : int, optional
        Points of the diameter in the fixed-point search of the target set [-].
    n_cells : int, optional
        Cells per axis of the grid of the disk on which the steps to go of the search's
        ranking are computed [-].

    Raises
    ------
    ValueError
        On an angle range outside (0, 90], a non-positive step or a bad count.
    """

    def __init__(
        self,
        params: Params | None = None,
        tol: Tolerances | None = None,
        alpha_min: float = 55.0,
        alpha_max: float = 90.0,
        alpha_step: float = 0.25,
        beam_width: int = 20,
        hold_steps: int = 25,
        good_margin: float = 1.0,
        extra_depth: int = 1,
        require_stable: bool = False,
        n_grid: int = 401,
        n_cells: int = 30,
    ) -> None:
        self.params = params or Params()
        self.tol = tol or Tolerances()
        lo = check_alpha_deg(alpha_min, "alpha_min")
        hi = check_alpha_deg(alpha_max, "alpha_max")
        if hi <= lo:
            raise ValueError(f"alpha_max {hi:g} must exceed alpha_min {lo:g}")
        step_deg = float(alpha_step)
        if not (math.isfinite(step_deg) and 0.0 < step_deg <= hi - lo):
            raise ValueError(f"alpha_step must lie in (0, {hi - lo:g}] degrees, got {alpha_step!r}")
        for name, value, least in (
            ("beam_width", beam_width, 1),
            ("hold_steps", hold_steps, 1),
            ("extra_depth", extra_depth, 0),
            ("n_grid", n_grid, 3),
            ("n_cells", n_cells, 2),
        ):
            if int(value) != value or value < least:
                raise ValueError(f"{name} must be an integer >= {least}, got {value!r}")
        good = float(good_margin)
        if not (math.isfinite(good) and good > 0.0):
            raise ValueError(
                f"good_margin must be a positive number of degrees, got {good_margin!r}"
            )
        n = int(math.floor((hi - lo) / step_deg + 1e-9)) + 1
        self.alphas = lo + step_deg * np.arange(n)
        # the cell map's angles: every other grid angle
        self._cell_alphas = self.alphas[:: 2 if n >= 5 else 1]
        self.alpha_min, self.alpha_max, self.alpha_step = lo, hi, step_deg
        self.beam_width = int(beam_width)
        self.hold_steps = int(hold_steps)
        self.good_margin = good
        self.extra_depth = int(extra_depth)
        self.require_stable = bool(require_stable)
        self.n_grid = int(n_grid)
        self.n_cells = int(n_cells)
        self._targets: dict[str, TargetSet] = {}
        self._cells: _CellMap | None = None
        self._level_cache: dict[tuple, NDArray] = {}

    # ---------------------------------------------------------------- target

    def target_set(self, gait: str) -> TargetSet:
        """The fixed-point curve of ``gait`` on the planner's angle grid (computed once)."""
        gait = check_gait(gait)
        if gait not in self._targets:
            curves = fixed_point_curves(
                self.alphas, (gait,), self.params, self.tol, n_grid=self.n_grid, refine=False
            )
            self._targets[gait] = TargetSet(gait, self.alphas, curves.r[0], curves.stable[0])
        return self._targets[gait]

    def cells(self) -> _CellMap:
        """One-step maps on the planner's grid of the disk (each gait computed on first use)."""
        if self._cells is None:
            self._cells = _CellMap.build(self.params, self.tol, self._cell_alphas, self.n_cells)
        return self._cells

    def steps_to_go(self, to: str, mode: str, depth: int) -> NDArray:
        """Steps to go on the grid of the disk (see :func:`_levels`).

        ``mode`` is ``"free"`` (any gait), ``"target"`` (only the target gait) or a gait F
        (steps of F, then of the target gait).
        """
        key = (to, mode, int(depth))
        if key not in self._level_cache:
            cm, target, alphas = self.cells(), self.target_set(to), self._cell_alphas
            if mode == "free":
                lv = _levels(cm, target, alphas, GAITS, depth)
            elif mode == "target" or mode == to:
                lv = _levels(cm, target, alphas, (to,), depth)
            else:
                base = self.steps_to_go(to, "target", depth)
                lv = _levels(cm, target, alphas, (mode,), depth, start=base)
            self._level_cache[key] = lv
        return self._level_cache[key]

    # ---------------------------------------------------------------- helpers

    def _check_start(self, r: float, vy: float) -> None:
        self.params.check_point(r, vy)
        if r >= self.params.r0:
            raise ValueError(
                f"r={r:g} m is not below the rest length r0={self.params.r0:g} m: "
                "no stance is possible there"
            )

    @staticmethod
    def _allowed(node: _Node, to: str, from_gait: str | None) -> tuple[str, ...]:
        if from_gait is None:
            return GAITS
        if node.switched or from_gait == to:
            return (to,)
        return (from_gait, to)

    def _window(self, gait: str, r: float, vy: float, alpha: float) -> tuple[float, float]:
        """Viable window of the gait at (r, vy) around a successful alpha [degree].

        Walks outwards from alpha in grid steps to the first failing angle (or the range's end)
        and bisects the last interval to :data:`WINDOW_TOL`.
        """

        def ok(a: float) -> bool:
            return step(gait, r, vy, a, self.params, self.tol).ok

        ends = []
        for direction, bound in ((-1.0, self.alpha_min), (1.0, self.alpha_max)):
            inside, outside = alpha, None
            while True:
                a = inside + direction * self.alpha_step
                if direction * (a - bound) > 0.0:
                    if direction * (bound - inside) > 0.0:
                        if ok(bound):
                            inside = bound
                        else:
                            outside = bound
                    break
                if ok(a):
                    inside = a
                else:
                    outside = a
                    break
            if outside is not None:
                while abs(outside - inside) > WINDOW_TOL:
                    mid = 0.5 * (inside + outside)
                    if ok(mid):
                        inside = mid
                    else:
                        outside = mid
            ends.append(inside)
        return ends[0], ends[1]

    def _landing(self, to: str, target: TargetSet, node: _Node, a_lo: float, a_hi: float):
        """Refine a landing of a ``to`` step between two grid angles and verify the hold.

        Returns (alpha, landing StepResult, alpha*, d vy'/d alpha [m/s/degree], stable) or None.
        """
        p, tol = self.params, self.tol

        def f(a: float) -> float:
            res = step(to, node.r, node.vy, a, p, tol)
            if not res.ok:
                raise _Failed
            return res.vy

        try:
            fa, fb = f(a_lo), f(a_hi)
            if fa == 0.0:
                alpha = a_lo
            elif fb == 0.0:
                alpha = a_hi
            elif np.sign(fa) == np.sign(fb):
                return None
            else:
                alpha = float(brentq(f, a_lo, a_hi, xtol=1e-13, rtol=4 * np.finfo(float).eps))
        except _Failed:
            return None
        land = step(to, node.r, node.vy, alpha, p, tol)
        if not land.ok:
            return None
        solved = target.solve_alpha(land.r, p, tol)
        if solved is None:
            return None
        alpha_star, seg_stable = solved
        if self.require_stable and not seg_stable:
            return None
        hold = iterate(to, land.r, land.vy, [alpha_star] * self.hold_steps, p, tol)
        if len(hold) < self.hold_steps or not hold[-1].ok:
            return None
        slope = (fb - fa) / (a_hi - a_lo)
        return alpha, land, alpha_star, slope, seg_stable

    # ---------------------------------------------------------------- plan

    def plan(
        self,
        r: float,
        vy: float,
        to: str,
        from_gait: str | None = None,
        max_steps: int = 6,
        extra_depth: int | None = None,
        beam_width: int | None = None,
    ) -> Plan:
        """Plan an angle sequence from (r, vy) to a fixed point of gait ``to``.

        Parameters
        ----------
        r, vy : float
            Start on S [m, m/s].
        to : {"R", "W", "GR"}
            Target gait.
        from_gait : {"R", "W", "GR"}, optional
            Current gait. When given, the plan is a transition: steps of this gait, then steps
            of the target gait only. Without it, any gait may be used at any step. The landing
            step is always a step of the target gait.
        max_steps : int, optional
            Most steps before the goal (the landing step included) [-].
        extra_depth : int, optional
            Overrides the planner's ``extra_depth``.
        beam_width : int, optional
            Overrides the planner's ``beam_width``.

        Returns
        -------
        Plan
            ``ok`` False with a ``reason`` when no plan exists within the limits.

        Raises
        ------
        ValueError
            Unknown gait, a start off the energy disk or with r >= r0, or a bad ``max_steps``.
        """
        to = check_gait(to)
        if from_gait is not None:
            from_gait = check_gait(from_gait)
        if int(max_steps) != max_steps or max_steps < 1:
            raise ValueError(f"max_steps must be a positive integer, got {max_steps!r}")
        r, vy = float(r), float(vy)
        self._check_start(r, vy)
        extra = self.extra_depth if extra_depth is None else int(extra_depth)
        beam = self.beam_width if beam_width is None else int(beam_width)
        e = self.params.energy
        span = f"alpha in [{self.alpha_min:g}, {self.alpha_max:g}] degree"
        target = self.target_set(to)
        if target.empty:
            return self._fail(
                to, r, vy, f"{to} has no symmetric fixed point at E={e:g} J for {span}"
            )
        if self.require_stable and not target.has_stable:
            return self._fail(
                to, r, vy, f"{to} has no self-stable fixed point at E={e:g} J for {span}"
            )
        stable_goal = target.has_stable
        frontier = [_Node(r, vy, (), math.inf, from_gait is None or from_gait == to)]
        complete: list[tuple] = []
        first_depth = None
        for depth in range(1, int(max_steps) + 1):
            children, goals = self._expand(frontier, to, from_gait, target)
            for node, a_lo, a_hi, grid_margin in goals:
                got = self._landing(to, target, node, a_lo, a_hi)
                if got is not None:
                    complete.append((node, got, min(node.margin, grid_margin)))
            if complete and first_depth is None:
                first_depth = depth
            if any(c[1][4] == stable_goal and c[2] >= self.good_margin for c in complete):
                break
            if first_depth is not None and depth >= first_depth + extra:
                break
            frontier = self._select(children, to, from_gait, int(max_steps) - depth, beam)
            if not frontier:
                break
        if not complete:
            how = "" if from_gait is None else f" from {from_gait}"
            return self._fail(
                to,
                r,
                vy,
                f"no transition{how} to {to} of at most {int(max_steps)} steps reaches "
                f"a fixed point of {to} at E={e:g} J ({span}, grid {self.alpha_step:g} degree)",
            )
        return self._finish(to, r, vy, complete)

    def _fail(self, to, r, vy, reason: str) -> Plan:
        return Plan(ok=False, reason=reason, target=to, start=(r, vy))

    def _expand(self, frontier, to, from_gait, target):
        n_a = self.alphas.size
        children, goals = [], []
        for g in GAITS:
            nodes = [nd for nd in frontier if g in self._allowed(nd, to, from_gait)]
            if not nodes:
                continue
            rr = np.repeat([nd.r for nd in nodes], n_a)
            vv = np.repeat([nd.vy for nd in nodes], n_a)
            aa = np.tile(self.alphas, len(nodes))
            res = step_arrays(g, rr, vv, aa, self.params, self.tol)
            ok = (res["outcome"] == 0).reshape(len(nodes), n_a)
            r_img = res["r"].reshape(len(nodes), n_a)
            vy_img = res["vy"].reshape(len(nodes), n_a)
            margins = _grid_margins(self.alphas, ok)
            if g == to:
                rows, cols, _ = _landing_brackets(target, self.alphas, ok, r_img, vy_img)
                for k, i in zip(rows, cols, strict=True):
                    gm = float(min(margins[k, i], margins[k, i + 1]))
                    node = nodes[k]
                    goals.append((node, float(self.alphas[i]), float(self.alphas[i + 1]), gm))
            rows, cols = np.nonzero(margins >= self.alpha_step - 1e-9)
            for k, i in zip(rows, cols, strict=True):
                node = nodes[k]
                children.append(
                    _Node(
                        float(r_img[k, i]),
                        float(vy_img[k, i]),
                        (*node.path, (g, float(self.alphas[i]), node.r, node.vy)),
                        min(node.margin, float(margins[k, i])),
                        node.switched or g == to,
                    )
                )
        # most robust goal candidates first
        goals.sort(key=lambda x: -min(x[0].margin, x[3]))
        return children, goals[: 4 * len(frontier) + 8]

    def _select(self, children, to, from_gait, depth_left, beam):
        if not children:
            return []
        p = self.params
        cm = self.cells()
        r = np.array([c.r for c in children])
        vy = np.array([c.vy for c in children])
        level = np.full(r.size, np.inf)
        for switched in (False, True):
            mode = "free" if from_gait is None else ("target" if switched else from_gait)
            pick = np.array([c.switched == switched for c in children])
            if pick.any():
                lv = self.steps_to_go(to, mode, depth_left)
                near = cm.nearest(r[pick], vy[pick])
                optimistic = np.where(near >= 0, lv[np.maximum(near, 0)], np.inf)
                level[pick] = 0.5 * (optimistic + cm.pessimistic(lv, r[pick], vy[pick]))
        level = np.where(np.isfinite(level), level, 1e3)
        cap = 2.0 * self.good_margin
        margin = np.array([min(c.margin, cap) for c in children])
        score = level - 0.5 * margin / cap
        order = np.argsort(score, kind="stable")
        r_hat, vy_hat = p.to_hat(r, vy)
        size = _MERGE_CELL * p.L
        seen, out = set(), []
        n_ranked = (beam + 1) // 2
        for i in order:
            key = (
                int(math.floor(r_hat[i] / size)),
                int(math.floor(vy_hat[i] / size)),
                children[i].switched,
            )
            if key in seen:
                continue
            seen.add(key)
            out.append(int(i))
            if len(out) >= n_ranked:
                break
        # the rest of the beam: farthest-point sampling of the children (exploration)
        if len(out) < beam and len(children) > len(out):
            pts = np.stack([r_hat, vy_hat], axis=1) / p.L
            d = np.min(np.linalg.norm(pts[:, None, :] - pts[None, out, :], axis=2), axis=1)
            while len(out) < min(beam, len(children)):
                i = int(np.argmax(d))
                if d[i] <= _MERGE_CELL:
                    break
                out.append(i)
                d = np.minimum(d, np.linalg.norm(pts - pts[i], axis=1))
        return [children[i] for i in out]

    def _finish(self, to, r, vy, complete) -> Plan:
        p, tol = self.params, self.tol

        def key(c):
            node, got, margin = c
            return (-int(got[4]), -min(margin, self.good_margin), len(node.path), -margin)

        complete.sort(key=key)
        node, (alpha, land, alpha_star, slope, _), _ = complete[0]
        path = [(g, a) for g, a, _, _ in node.path] + [(to, alpha)]
        # verify the whole sequence, hold included, by direct simulation
        seq_g = [g for g, _ in path] + [to] * self.hold_steps
        seq_a = [a for _, a in path] + [alpha_star] * self.hold_steps
        sim = iterate(seq_g, r, vy, seq_a, p, tol)
        verified = len(sim) == len(seq_a) and all(s.ok for s in sim)
        steps = []
        x = (r, vy)
        for k, (g, a) in enumerate(path):
            res = sim[k] if k < len(sim) else step(g, x[0], x[1], a, p, tol)
            lo, hi = self._window(g, x[0], x[1], a) if res.ok else (math.nan, math.nan)
            landing = k == len(path) - 1
            steps.append(
                PlannedStep(
                    gait=g,
                    alpha=float(a),
                    r_before=x[0],
                    vy_before=x[1],
                    r=float(res.r),
                    vy=float(res.vy),
                    window=(lo, hi),
                    margin=float(min(a - lo, hi - a)),
                    landing=landing,
                    goal_tolerance=(GOAL_VY_TOL / abs(slope)) if landing and slope else None,
                )
            )
            if not res.ok:
                break
            x = (float(res.r), float(res.vy))
        _, eig = map_jacobian(to, land.r, 0.0, alpha_star, p)
        rho = float(np.max(np.abs(eig)))
        h_lo, h_hi = self._window(to, land.r, land.vy, alpha_star)
        goal = {
            "gait": to,
            "alpha": alpha_star,
            "r": float(land.r),
            "vy": float(land.vy),
            "stable": bool(np.isfinite(rho) and rho < 1.0),
            "eigenvalues": [[float(e.real), float(e.imag)] for e in eig],
            "spectral_radius": rho,
            "hold_steps": int(sum(1 for s in sim[len(path) :] if s.ok)),
            "window": [h_lo, h_hi],
            "margin": float(min(alpha_star - h_lo, h_hi - alpha_star)),
        }
        return Plan(
            ok=verified,
            reason="" if verified else "the planned sequence failed under direct simulation",
            target=to,
            start=(r, vy),
            steps=steps,
            goal=goal,
            verified=verified,
        )

    # ---------------------------------------------------------------- Monte Carlo

    def in_goal_band(self, to: str, r: float, vy: float) -> bool:
        """Whether (r, vy) is in the goal band: |vy| < GOAL_VY_TOL at a fixed-point r of ``to``.

        With ``require_stable`` only the stable part of the fixed-point curve counts.
        """
        if abs(vy) >= GOAL_VY_TOL:
            return False
        return bool(self.target_set(to).contains(r, self.require_stable)[0])

    def monte_carlo(
        self,
        r: float,
        vy: float,
        to: str,
        sigma: float,
        trials: int,
        from_gait: str | None = None,
        max_steps: int = 6,
        seed: int = 0,
        plan: Plan | None = None,
    ) -> MonteCarloResult:
        """Success rate of the plan executed with angle noise and feedback re-planning.

        Parameters
        ----------
        r, vy : float
            Start on S [m, m/s].
        to : {"R", "W", "GR"}
            Target gait.
        sigma : float
            Standard deviation of the angle noise [degree], >= 0.
        trials : int
            Number of trials [-].
        from_gait : str, optional
            As for :meth:`plan`.
        max_steps : int, optional
            As for :meth:`plan`; a trial may take up to ``2 * max_steps`` steps.
        seed : int, optional
            Seed of the noise generator.
        plan : Plan, optional
            The nominal plan from (r, vy) (computed if not given).

        Returns
        -------
        MonteCarloResult

        Raises
        ------
        ValueError
            On a negative sigma, a bad trial count, or as :meth:`plan`.
        """
        sigma = float(sigma)
        if not (math.isfinite(sigma) and sigma >= 0.0):
            raise ValueError(f"noise sigma must be a non-negative number of degrees, got {sigma!r}")
        if int(trials) != trials or trials < 1:
            raise ValueError(f"trials must be a positive integer, got {trials!r}")
        to = check_gait(to)
        nominal = plan if plan is not None else self.plan(r, vy, to, from_gait, max_steps)
        rng = np.random.default_rng(int(seed))
        budget = 2 * int(max_steps)
        outcomes: dict[str, int] = {}
        n_steps = []
        for _ in range(int(trials)):
            end, used = self._trial(r, vy, to, from_gait, max_steps, nominal, sigma, rng, budget)
            outcomes[end] = outcomes.get(end, 0) + 1
            if end == "success":
                n_steps.append(used)
        return MonteCarloResult(
            sigma=sigma,
            trials=int(trials),
            successes=outcomes.get("success", 0),
            outcomes=outcomes,
            mean_steps=float(np.mean(n_steps)) if n_steps else math.nan,
            seed=int(seed),
        )

    def _trial(self, r, vy, to, from_gait, max_steps, nominal, sigma, rng, budget):
        if not nominal.ok:
            return "no_plan", 0
        queue = [(s.gait, s.alpha) for s in nominal.steps]
        x = (r, vy)
        current = from_gait
        used = 0
        while used < budget:
            if not queue:
                left = min(int(max_steps), budget - used)
                p = self.plan(
                    x[0],
                    x[1],
                    to,
                    current,
                    left,
                    extra_depth=0,
                    beam_width=max(1, self.beam_width // 2),
                )
                if not p.ok:
                    return "no_plan", used
                queue = [(s.gait, s.alpha) for s in p.steps]
            g, a = queue.pop(0)
            a_noisy = float(np.clip(a + sigma * rng.standard_normal(), 1e-6, 90.0))
            res = step(g, x[0], x[1], a_noisy, self.params, self.tol)
            used += 1
            if not res.ok:
                return res.outcome_name, used
            x = (float(res.r), float(res.vy))
            if g == to:
                current = to if current is not None else None
            if g == to and self.in_goal_band(to, x[0], x[1]):
                return "success", used
            queue = []  # feedback: re-plan from the state reached
        return "step_budget", used


def plan_transition(
    r: float,
    vy: float,
    to: str,
    from_gait: str | None = None,
    params: Params | None = None,
    tol: Tolerances | None = None,
    max_steps: int = 6,
    **planner_options,
) -> Plan:
    """Plan a transition with a fresh :class:`Planner` (see :meth:`Planner.plan`)."""
    return Planner(params, tol, **planner_options).plan(r, vy, to, from_gait, max_steps)
