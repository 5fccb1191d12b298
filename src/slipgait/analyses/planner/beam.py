"""The planner's beam search over states (see :mod:`~slipgait.analyses.planner`)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from slipgait.analyses.fixed_points import (
    eigenvalue_pairs,
    fixed_point_curves,
    map_jacobian,
    spectral_radius,
)
from slipgait.analyses.planner import monte_carlo as mc
from slipgait.analyses.planner.cells import CellMap, levels
from slipgait.analyses.planner.constants import GOAL_VY_TOL, MERGE_CELL, WINDOW_TOL
from slipgait.analyses.planner.results import MonteCarloResult, Plan, PlannedStep
from slipgait.analyses.planner.targets import TargetSet, landing_brackets
from slipgait.analyses.search import (
    angle_to_vy_zero,
    beam_search,
    farthest_point_fill,
    first_unique,
)
from slipgait.analyses.table import OneStepTable
from slipgait.analyses.windows import grid_margins, window_around
from slipgait.maps import iterate, step
from slipgait.memory import check_memory, estimate_step_arrays_bytes
from slipgait.params import Params, Tolerances, check_alpha_deg, check_gait
from slipgait.vocabulary import GAITS

__all__ = ["Planner", "plan_transition", "planner_bytes"]


def planner_bytes(n_alpha: int, n_grid: int, n_cells: int, beam_width: int) -> int:
    """Estimated bytes of a :class:`Planner`'s arrays [bytes] (checked before they exist).

    The angle grid, the scan of the target set (``n_alpha`` x ``n_grid`` steps), the cell
    map (``n_cells**2`` states x every other angle, three gaits) and one depth of the beam
    (``beam_width`` states x ``n_alpha`` angles, three gaits).
    """
    cells = 3 * estimate_step_arrays_bytes(n_cells**2 * ((n_alpha + 1) // 2))
    beam = 3 * estimate_step_arrays_bytes(beam_width * n_alpha)
    return 8 * n_alpha + estimate_step_arrays_bytes(n_alpha * n_grid) + cells + beam


@dataclass
class _Node:
    r: float
    vy: float
    path: tuple  # of (gait, alpha [degree], r_before [m], vy_before [m/s])
    margin: float  # smallest grid margin along the path [degree]
    switched: bool  # a step of the target gait has been taken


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
        # a tiny alpha_step asked for hundreds of GiB: refused here, before any array exists
        check_memory(
            planner_bytes(n, int(n_grid), int(n_cells), int(beam_width)),
            f"a planner of {n} angles (alpha_step {step_deg:g} degree)",
            "use a larger alpha_step (the default is 0.25 degree)",
        )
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
        self._cells: CellMap | None = None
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

    def cells(self) -> CellMap:
        """One-step maps on the planner's grid of the disk (each gait computed on first use)."""
        if self._cells is None:
            self._cells = CellMap.build(self.params, self.tol, self._cell_alphas, self.n_cells)
        return self._cells

    def steps_to_go(self, to: str, mode: str, depth: int) -> NDArray:
        """Steps to go on the grid of the disk (see :func:`.cells.levels`).

        ``mode`` is ``"free"`` (any gait), ``"target"`` (only the target gait) or a gait F
        (steps of F, then of the target gait).
        """
        key = (to, mode, int(depth))
        if key not in self._level_cache:
            cm, target, alphas = self.cells(), self.target_set(to), self._cell_alphas
            if mode == "free":
                lv = levels(cm, target, alphas, GAITS, depth)
            elif mode == "target" or mode == to:
                lv = levels(cm, target, alphas, (to,), depth)
            else:
                base = self.steps_to_go(to, "target", depth)
                lv = levels(cm, target, alphas, (mode,), depth, start=base)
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
        and bisects the last interval to :data:`WINDOW_TOL` (:func:`.windows.window_around`).
        """
        bounds = (self.alpha_min, self.alpha_max)
        return window_around(
            gait, r, vy, alpha, self.params, self.tol, bounds, self.alpha_step, WINDOW_TOL
        )

    def _landing(self, to: str, target: TargetSet, node: _Node, a_lo: float, a_hi: float):
        """Refine a landing of a ``to`` step between two grid angles and verify the hold.

        Returns (alpha, landing StepResult, alpha*, d vy'/d alpha [m/s/degree], stable) or None.
        """
        p, tol = self.params, self.tol

        zero = angle_to_vy_zero(to, node.r, node.vy, a_lo, a_hi, p, tol)
        if zero is None:
            return None
        alpha = zero.alpha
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
        slope = (zero.vy_hi - zero.vy_lo) / (a_hi - a_lo)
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
        complete = self._search(r, vy, to, from_gait, int(max_steps), extra, beam, target)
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

    def _search(self, r, vy, to, from_gait, max_steps, extra, beam, target) -> list[tuple]:
        """Beam search; the complete plans found as (node, landing, smallest margin)."""
        stable_goal = target.has_stable
        complete: list[tuple] = []
        first_depth = None

        def expand(frontier: list, depth: int) -> list:
            nonlocal first_depth
            children, goals = self._expand(frontier, to, from_gait, target)
            for node, a_lo, a_hi, grid_margin in goals:
                got = self._landing(to, target, node, a_lo, a_hi)
                if got is not None:
                    complete.append((node, got, min(node.margin, grid_margin)))
            if complete and first_depth is None:
                first_depth = depth
            return children

        def stop(depth: int, children: list) -> bool:
            # a robust plan on the preferred kind of goal, or enough depths after the first plan
            if any(c[1][4] == stable_goal and c[2] >= self.good_margin for c in complete):
                return True
            return first_depth is not None and depth >= first_depth + extra

        def select(children: list, depth: int) -> list:
            return self._select(children, to, from_gait, max_steps - depth, beam)

        start = [_Node(r, vy, (), math.inf, from_gait is None or from_gait == to)]
        beam_search(start, expand, select, max_steps, stop)
        return complete

    def _fail(self, to, r, vy, reason: str) -> Plan:
        return Plan(ok=False, reason=reason, target=to, start=(r, vy))

    def _expand(self, frontier, to, from_gait, target):
        """Children of the frontier on the angle grid, and goal candidates (landing brackets)."""
        children, goals = [], []
        for g in GAITS:
            nodes = [nd for nd in frontier if g in self._allowed(nd, to, from_gait)]
            if not nodes:
                continue
            table = OneStepTable.from_states(
                g,
                [nd.r for nd in nodes],
                [nd.vy for nd in nodes],
                self.alphas,
                self.params,
                self.tol,
            )
            # state-major (node, angle) views
            ok, r_img, vy_img = table.success.T, table.r.T, table.vy.T
            margins = grid_margins(self.alphas, ok)
            if g == to:
                rows, cols, _ = landing_brackets(target, self.alphas, ok, r_img, vy_img)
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
        """The beam: the best-ranked children (one per cell), then the farthest ones."""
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
        size = MERGE_CELL * p.L
        keys = [
            (int(math.floor(r_hat[i] / size)), int(math.floor(vy_hat[i] / size)), c.switched)
            for i, c in enumerate(children)
        ]
        out = first_unique(order, keys, (beam + 1) // 2)
        # the rest of the beam: farthest-point sampling of the children (exploration)
        if len(out) < beam and len(children) > len(out):
            pts = np.stack([r_hat, vy_hat], axis=1) / p.L
            out = farthest_point_fill(pts, out, beam, MERGE_CELL)
        return [children[i] for i in out]

    def _finish(self, to, r, vy, complete) -> Plan:
        """The best complete plan, verified by direct simulation with its hold steps."""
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
        goal = self._goal(to, land, alpha_star, int(sum(1 for s in sim[len(path) :] if s.ok)))
        return Plan(
            ok=verified,
            reason="" if verified else "the planned sequence failed under direct simulation",
            target=to,
            start=(r, vy),
            steps=steps,
            goal=goal,
            verified=verified,
        )

    def _goal(self, to: str, land, alpha_star: float, hold_steps: int) -> dict:
        """The fixed point reached: its angle, state, stability and hold window."""
        _, eig = map_jacobian(to, land.r, 0.0, alpha_star, self.params)
        rho = float(spectral_radius(eig))
        h_lo, h_hi = self._window(to, land.r, land.vy, alpha_star)
        return {
            "gait": to,
            "alpha": alpha_star,
            "r": float(land.r),
            "vy": float(land.vy),
            "stable": bool(np.isfinite(rho) and rho < 1.0),
            "eigenvalues": eigenvalue_pairs(eig),
            "spectral_radius": rho,
            "hold_steps": hold_steps,
            "window": [h_lo, h_hi],
            "margin": float(min(alpha_star - h_lo, h_hi - alpha_star)),
        }

    # ---------------------------------------------------------------- Monte Carlo

    def in_goal_band(self, to: str, r: float, vy: float) -> bool:
        """Whether (r, vy) is in the goal band (:func:`~.monte_carlo.in_goal_band`)."""
        return mc.in_goal_band(self, to, r, vy)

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
        """Success rate of the plan under angle noise (:func:`~.monte_carlo.monte_carlo`)."""
        return mc.monte_carlo(self, r, vy, to, sigma, trials, from_gait, max_steps, seed, plan)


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
