"""The paper's 26-step gait-transition example: search, replay and a constructed counterpart.

The paper (Results, eq. "angleseq", Figs. "Transition" and "TransitionTimeSeries") prints a
sequence of 26 angles of attack with three gait transitions, but neither the initial condition
nor the gait of each step; it iterated its one-step maps by linear interpolation in the triangles
of a mesh of the section S. This module

* finds initial conditions and gait assignments for which a given angle sequence completes with
  a given number of transitions **by the paper's method** (maps tabulated on a mesh at exactly the
  angles of the sequence, iterated by linear interpolation) -- :func:`refine_search`;
* does the same **by direct simulation** from a grid of start points, and scans a replacement
  angle for one step -- :func:`direct_branches`, :func:`scan_step_angle`;
* replays an interpolated path by direct simulation and measures how the two drift apart --
  :func:`replay`;
* builds a 26-step example with three transitions that direct simulation completes, every angle
  well inside its viable window -- :func:`construct_example`;
* draws the paper's two figures and an animation of the legs -- :func:`plot_transition_sequence`,
  :func:`plot_transition_timeseries`, :func:`animate_transition`.

Definitions (the exact choices; the book repeats them)
------------------------------------------------------
Gait of a step
    "R", "W" or "GR" (:data:`slipgait.GAITS`); a W or GR step is the double-support map with that
    label. A **transition** is a step whose gait differs from the previous step's; the first step
    is not a transition. Step numbers are 1-based: step k applies ``alphas[k - 1]``.
Interpolated step (the paper's method)
    The point is located in the mesh (hat coordinates,
    :func:`slipgait.analyses.interpolation.locate`);
    the step of gait g at the tabulated angle succeeds iff all three vertices of its triangle
    succeeded with gait g at that angle (the conservative rule of
    :func:`slipgait.analyses.interpolation.iterate_constant_alpha`: a linear interpolant of the map
    exists
    only where the three vertex images exist, as MATLAB's triangle interpolation returns NaN when
    a vertex value is NaN), and the image is the barycentric combination of the vertex images.
    Every step is interpolated, the first one included (initial conditions are arbitrary points).
Search
    All gait assignments are explored at once: from every branch, each of R, W, GR that succeeds
    spawns a child, and branches with more than ``n_transitions`` transitions are dropped (R and
    the one D label are the only options at a point, so a branch has at most two children). A
    sequence is *completed* by a branch that takes every step and has exactly ``n_transitions``
    transitions. The *depth* of an initial condition is the largest number of steps any of its
    branches takes. :func:`refine_search` samples initial conditions uniformly on the disk, then
    repeatedly resamples Gaussian clouds around the deepest ones with a shrinking width.
Chosen interpolated solution
    Among the completing branches: the most frequent gait assignment, then the initial condition
    closest to the medoid of the initial conditions with that assignment (hat coordinates). The
    choice does not look at direct simulation, so its replay is a fair test of the method.
Drift
    For step k: the distance between the interpolated state and the directly simulated state
    after k steps from the same initial condition, as |dr| [m], |dvy| [m/s] and the hat-coordinate
    distance relative to the disk radius L. The *one-step interpolation error* of step k is the
    same distance between the interpolated image of the interpolated state after k - 1 steps and
    the directly simulated step from that same state (the error the method makes in one step).
Viable window and margin
    For a step of gait g from state x with angle alpha: the interval of angles around alpha in
    [55, 90] degrees on which the step from x succeeds (a 0.1-degree grid, then bisection of both
    ends to 1e-4 degree); the margin is the distance from alpha to the nearer end [degree].
Constructed example
    Beam search over states. Each step takes an angle on a 0.1-degree grid whose grid margin is at
    least ``min_margin`` and which lies in the central half of its window. Children are ranked
    twice, to keep both kinds of candidates: by the smallest margin so far plus the window width
    of the current gait at the landing point, and by the smallest margin so far minus the number
    of steps to a point where the next gait of the chain has a window of at least 2 * min_margin
    (a dynamic-programming distance on a coarse mesh of the disk, nearest-vertex interpolation).
    Transition times are free within block-length limits. The plan with the largest smallest
    margin is kept, re-simulated step by step and its windows refined.
"""

from __future__ import annotations

import math
import os
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from slipgait.analyses.interpolation import (
    TriangleLocator,
    build_locator,
    interpolate_vertex_field,
    locate,
)
from slipgait.core.outcomes import OUTCOME_NAMES
from slipgait.maps import iterate, step_arrays, sweep, trajectory
from slipgait.mesh import disk_mesh
from slipgait.params import GAITS, Params, Tolerances, check_alpha_deg, check_gait

if TYPE_CHECKING:
    import xarray as xr

    from slipgait.maps import StepResult, Trajectory

__all__ = [
    "ALPHA_RANGE",
    "GAIT_COLORS",
    "PAPER_ALPHAS",
    "PAPER_TOKENS",
    "StepFn",
    "TRANSITION_PAIRS",
    "Branches",
    "ConstructedExample",
    "SearchResult",
    "SectionMaps",
    "advance",
    "allowed_chains",
    "analyse",
    "animate_transition",
    "choose_solution",
    "construct_example",
    "count_transitions",
    "deepest_branch",
    "direct_branches",
    "direct_step_fn",
    "expand_tokens",
    "find_obstruction",
    "interpolated_step_fn",
    "open_loop_robustness",
    "plot_transition_sequence",
    "plot_transition_timeseries",
    "refine_search",
    "replay",
    "replay_many",
    "scan_step_angle",
    "section_maps",
    "single_digit_variants",
    "transitions",
    "viable_windows",
    "window_check",
]

#: The angles of attack of the paper's example as printed (eq. "angleseq"): (angle [degree],
#: number of consecutive steps using it).
PAPER_TOKENS: tuple[tuple[float, int], ...] = (
    (81.886, 5),
    (88.500, 1),
    (62.400, 1),
    (72.350, 1),
    (71.100, 3),
    (71.000, 1),
    (74.400, 1),
    (72.130, 1),
    (74.000, 4),
    (78.000, 2),
    (76.500, 1),
    (69.000, 1),
    (81.728, 4),
)


def expand_tokens(tokens: Sequence[tuple[float, int]]) -> tuple[float, ...]:
    """Angle sequence of (angle, repetitions) tokens, e.g. ``((81.886, 5), ...)`` -> 26 angles."""
    out: list[float] = []
    for angle, count in tokens:
        if int(count) != count or count < 1:
            raise ValueError(f"token repetition must be a positive integer, got {count!r}")
        out.extend([float(check_alpha_deg(angle))] * int(count))
    return tuple(out)


#: The paper's 26 angles of attack [degree].
PAPER_ALPHAS: tuple[float, ...] = expand_tokens(PAPER_TOKENS)
#: Transition pairs of the paper's Fig. TransRegion (start gait, objective gait).
TRANSITION_PAIRS: tuple[tuple[str, str], ...] = (("R", "GR"), ("GR", "W"), ("W", "GR"), ("W", "R"))
#: The paper's range of the angle of attack [degree].
ALPHA_RANGE: tuple[float, float] = (55.0, 90.0)

_CODES = {"R": 1, "W": 2, "GR": 3}
_NAMES = {1: "R", 2: "W", 3: "GR"}
_WINDOW_GRID_STEP = 0.1  # [degree]
_WINDOW_TOL = 1e-4  # [degree]

#: A one-gait step over arrays: (gait code, r [m], vy [m/s], step index, alpha [degree]) ->
#: (success mask, r' [m], vy' [m/s]).
StepFn = Callable[[int, NDArray, NDArray, int, NDArray], tuple[NDArray, NDArray, NDArray]]


# --------------------------------------------------------------------------------------------
# gait labels


def _labels(gaits: Sequence[str | None]) -> list[str]:
    return [check_gait(g) for g in gaits]


def transitions(gaits: Sequence[str]) -> list[dict[str, Any]]:
    """The transitions of a gait sequence.

    Parameters
    ----------
    gaits : sequence of {"R", "W", "GR"}
        Gait of each step.

    Returns
    -------
    list of dict
        One ``{"step": k, "from": g, "to": h}`` per step k (1-based) whose gait h differs from
        the gait g of step k - 1.
    """
    labels = _labels(gaits)
    return [
        {"step": k + 1, "from": labels[k - 1], "to": labels[k]}
        for k in range(1, len(labels))
        if labels[k] != labels[k - 1]
    ]


def count_transitions(gaits: Sequence[str]) -> int:
    """Number of steps whose gait differs from the previous step's."""
    return len(transitions(gaits))


# --------------------------------------------------------------------------------------------
# maps tabulated on a mesh at the angles of a sequence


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
        bool (3, n_alpha, n_vertex): the step of gait R, W, GR (in that order) succeeded.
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
        Mesh vertices (the paper: 65896).

    Returns
    -------
    SectionMaps
    """
    alphas = np.unique(np.asarray([check_alpha_deg(a) for a in alphas_deg], dtype=np.float64))
    if alphas.size == 0:
        raise ValueError("alphas_deg must hold at least one angle")
    mesh = disk_mesh(params, n_vertices)
    out = sweep(mesh["r"].values, mesh["vy"].values, alphas, params, tol)
    success = np.zeros((3, alphas.size, mesh.sizes["point"]), dtype=bool)
    r_hat = np.full(success.shape, np.nan)
    vy_hat = np.full(success.shape, np.nan)
    for gi, gait in enumerate(GAITS):
        fam = "R" if gait == "R" else "D"
        ok = np.asarray(out[f"{fam}_outcome"]) == 0
        if fam == "D":
            ok &= np.asarray(out["D_gait"]) == _CODES[gait]
        rh, vh = params.to_hat(out[f"{fam}_r"], out[f"{fam}_vy"])
        ok &= np.isfinite(rh) & np.isfinite(vh)
        success[gi] = ok
        r_hat[gi] = np.where(ok, rh, np.nan)
        vy_hat[gi] = np.where(ok, vh, np.nan)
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
        gi = code - 1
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
        res = step_arrays(_NAMES[code], r, vy, alpha, params, tol)
        ok = np.asarray(res["outcome"]) == 0
        return ok, np.asarray(res["r"]), np.asarray(res["vy"])

    return fn


# --------------------------------------------------------------------------------------------
# branching over gait assignments


@dataclass
class Branches:
    """Branches of gait assignments grown from many start points.

    Attributes
    ----------
    start : numpy.ndarray
        Index of the start point of each living branch (int64).
    r, vy : numpy.ndarray
        Current state of each branch [m, m/s].
    gaits : numpy.ndarray
        Gait codes (1 R, 2 W, 3 GR) of the steps taken, int8 (n_branch, n_steps_taken).
    states : numpy.ndarray or None
        States after each step [m, m/s], (n_branch, n_steps_taken, 2), when recorded.
    n_transitions : numpy.ndarray
        Transitions of each branch (int16).
    depth : numpy.ndarray
        For every start point, the number of steps its deepest branch took (int16).
    survivors : list of int
        Number of living branches after each step.
    extra : dict
        Per-branch arrays carried along (e.g. a scanned angle).
    """

    start: NDArray
    r: NDArray
    vy: NDArray
    gaits: NDArray
    states: NDArray | None
    n_transitions: NDArray
    depth: NDArray
    survivors: list[int] = field(default_factory=list)
    extra: dict[str, NDArray] = field(default_factory=dict)

    @classmethod
    def start_at(cls, r: NDArray, vy: NDArray, record: bool) -> Branches:
        """One branch per start point, no step taken."""
        r = np.ascontiguousarray(r, dtype=np.float64).ravel()
        vy = np.ascontiguousarray(vy, dtype=np.float64).ravel()
        n = r.size
        return cls(
            start=np.arange(n, dtype=np.int64),
            r=r.copy(),
            vy=vy.copy(),
            gaits=np.zeros((n, 0), dtype=np.int8),
            states=np.zeros((n, 0, 2)) if record else None,
            n_transitions=np.zeros(n, dtype=np.int16),
            depth=np.zeros(n, dtype=np.int16),
        )

    def select(self, idx: NDArray) -> Branches:
        """The branches ``idx`` (start points and depths unchanged)."""
        return Branches(
            start=self.start[idx],
            r=self.r[idx],
            vy=self.vy[idx],
            gaits=self.gaits[idx],
            states=None if self.states is None else self.states[idx],
            n_transitions=self.n_transitions[idx],
            depth=self.depth,
            survivors=list(self.survivors),
            extra={k: v[idx] for k, v in self.extra.items()},
        )

    @property
    def size(self) -> int:
        """Number of living branches."""
        return int(self.start.size)


def advance(
    branches: Branches,
    step_fn: StepFn,
    k: int,
    alpha: float | NDArray,
    max_transitions: int | None,
    gaits: Sequence[str] = GAITS,
) -> Branches:
    """Take one more step (number ``k``, 1-based) on every branch, with every gait.

    Parameters
    ----------
    branches : Branches
        The living branches.
    step_fn : StepFn
        Interpolated or direct step.
    k : int
        Step number (1-based) [-].
    alpha : float or numpy.ndarray
        Angle of attack of the step [degree], one for all or one per branch.
    max_transitions : int or None
        Branches with more transitions are dropped (None: no limit).
    gaits : sequence of str
        Gaits tried at this step.

    Returns
    -------
    Branches
        The children; ``depth`` of the start points of surviving children is set to ``k``.
    """
    n = branches.size
    alpha_b = np.broadcast_to(np.asarray(alpha, dtype=np.float64), (n,))
    parts: list[tuple] = []
    n_taken = branches.gaits.shape[1]
    last = branches.gaits[:, -1] if n_taken else np.zeros(n, dtype=np.int8)
    for gait in gaits:
        code = _CODES[check_gait(gait)]
        nt = branches.n_transitions + ((last != 0) & (last != code)).astype(np.int16)
        cand = np.flatnonzero(nt <= max_transitions) if max_transitions is not None else None
        if cand is None:
            cand = np.arange(n)
        if cand.size == 0:
            continue
        ok, r2, v2 = step_fn(code, branches.r[cand], branches.vy[cand], k, alpha_b[cand])
        sel = cand[ok]
        if sel.size:
            parts.append((sel, code, r2[ok], v2[ok], nt[sel]))
    if parts:
        idx = np.concatenate([p[0] for p in parts])
        codes = np.concatenate([np.full(p[0].size, p[1], dtype=np.int8) for p in parts])
        r_new = np.concatenate([p[2] for p in parts])
        v_new = np.concatenate([p[3] for p in parts])
        nt_new = np.concatenate([p[4] for p in parts]).astype(np.int16)
    else:
        idx = np.zeros(0, dtype=np.int64)
        codes = np.zeros(0, dtype=np.int8)
        r_new = v_new = np.zeros(0)
        nt_new = np.zeros(0, dtype=np.int16)
    child = branches.select(idx)
    child.r, child.vy, child.n_transitions = r_new, v_new, nt_new
    child.gaits = np.concatenate([child.gaits, codes[:, None]], axis=1)
    if child.states is not None:
        child.states = np.concatenate([child.states, np.stack([r_new, v_new], 1)[:, None]], 1)
    size = max(branches.depth.size, int(child.start.max()) + 1 if child.size else 0)
    depth = np.zeros(size, dtype=np.int16)
    depth[: branches.depth.size] = branches.depth
    depth[child.start] = k
    child.depth = depth
    child.survivors = branches.survivors + [child.size]
    return child


def direct_branches(
    alphas_deg: Sequence[float],
    r: NDArray,
    vy: NDArray,
    step_fn: StepFn,
    max_transitions: int | None,
    record: bool = False,
    first_step: int = 1,
) -> Branches:
    """Grow all gait assignments of an angle sequence from many start points.

    Parameters
    ----------
    alphas_deg : sequence of float
        Angles of the steps [degree].
    r, vy : numpy.ndarray
        Start points on S [m, m/s].
    step_fn : StepFn
        :func:`direct_step_fn` or :func:`interpolated_step_fn`.
    max_transitions : int or None
        Drop branches with more transitions.
    record : bool
        Keep the states after every step.
    first_step : int
        Number of the first step (for the step function) [-].

    Returns
    -------
    Branches
        The branches alive after the last step (possibly none).
    """
    b = Branches.start_at(r, vy, record)
    for j, a in enumerate(alphas_deg):
        b = advance(b, step_fn, first_step + j, float(a), max_transitions)
        if b.size == 0:
            # the remaining steps have no survivors either
            b.survivors += [0] * (len(alphas_deg) - j - 1)
            break
    return b


def _completed(b: Branches, n_steps: int, n_transitions: int | None) -> NDArray:
    """Branches that took all ``n_steps`` steps with exactly ``n_transitions`` (None: any)."""
    if b.gaits.shape[1] < n_steps:
        return np.zeros(0, dtype=np.int64)
    if n_transitions is None:
        return np.arange(b.size)
    return np.flatnonzero(b.n_transitions == n_transitions)


# --------------------------------------------------------------------------------------------
# the search for initial conditions


@dataclass
class SearchResult:
    """Initial conditions tried by :func:`refine_search` and the completions found.

    Attributes
    ----------
    r0, vy0 : numpy.ndarray
        Every initial condition tried [m, m/s].
    depth : numpy.ndarray
        Steps its deepest branch took (int16), per initial condition.
    level : numpy.ndarray
        Refinement level at which it was sampled (int16).
    completions : Branches
        The completing branches (``start`` indexes ``r0``), states recorded.
    n_steps : int
        Length of the sequence.
    """

    r0: NDArray
    vy0: NDArray
    depth: NDArray
    level: NDArray
    completions: Branches
    n_steps: int

    def summary(self) -> dict[str, Any]:
        """JSON-ready statistics of the search."""
        n_levels = int(self.level.max()) + 1 if self.level.size else 0
        comp_starts = np.unique(self.completions.start) if self.completions.size else []
        return {
            "initial_conditions_tried": int(self.r0.size),
            "levels": n_levels,
            "max_depth": int(self.depth.max()) if self.depth.size else 0,
            "depth_histogram": np.bincount(self.depth, minlength=self.n_steps + 1).tolist(),
            "completing_branches": int(self.completions.size),
            "completing_initial_conditions": int(len(comp_starts)),
        }


def refine_search(
    alphas_deg: Sequence[float],
    step_fn: StepFn,
    params: Params,
    n_transitions: int,
    n_initial: int = 200_000,
    levels: int = 8,
    keep: int = 1000,
    per_seed: int = 100,
    sigma0: float | None = None,
    shrink: float = 2.5,
    enough: int = 2000,
    seed: int = 20110101,
    exact: bool = True,
) -> SearchResult:
    """Search initial conditions for which a sequence completes with ``n_transitions``.

    Level 0 samples ``n_initial`` points uniformly on the energy disk; each further level takes
    the ``keep`` deepest initial conditions so far and samples ``per_seed`` points around each
    from a normal distribution (hat coordinates) of width ``sigma0 / shrink**level``, keeping
    those on the disk. Stops after ``levels`` levels or once ``enough`` completing branches are
    known.

    Parameters
    ----------
    alphas_deg : sequence of float
        The angle sequence [degree].
    step_fn : StepFn
        :func:`interpolated_step_fn` (the paper's method) or :func:`direct_step_fn`.
    params : Params
        Model parameters (the disk).
    n_transitions : int
        Required number of transitions [-].
    n_initial, levels, keep, per_seed : int
        Sampling sizes [-].
    sigma0 : float, optional
        Width of the first cloud [m, hat]; default 0.01 L.
    shrink : float
        Width ratio between levels [-].
    enough : int
        Stop once this many completing branches are known [-].
    seed : int
        Random seed.
    exact : bool
        Completion needs exactly ``n_transitions`` transitions (else at most that many).

    Returns
    -------
    SearchResult
    """
    if n_transitions < 0:
        raise ValueError(f"n_transitions must be >= 0, got {n_transitions}")
    rng = np.random.default_rng(seed)
    L = params.L
    sigma = 0.01 * L if sigma0 is None else float(sigma0)
    n_steps = len(alphas_deg)
    rad = L * np.sqrt(rng.random(n_initial))
    phi = 2.0 * np.pi * rng.random(n_initial)
    cand_rh, cand_vh = rad * np.cos(phi), rad * np.sin(phi)
    all_rh: list[NDArray] = []
    all_vh: list[NDArray] = []
    all_depth: list[NDArray] = []
    all_level: list[NDArray] = []
    found: list[Branches] = []
    offset = 0
    n_found = 0
    for level in range(levels):
        r, vy = params.from_hat(cand_rh, cand_vh)
        b = direct_branches(alphas_deg, r, vy, step_fn, n_transitions, record=True)
        done = _completed(b, n_steps, n_transitions if exact else None)
        if done.size:
            c = b.select(done)
            c.start = c.start + offset
            found.append(c)
            n_found += done.size
        all_rh.append(cand_rh)
        all_vh.append(cand_vh)
        all_depth.append(b.depth)
        all_level.append(np.full(cand_rh.size, level, dtype=np.int16))
        offset += cand_rh.size
        if n_found >= enough or level == levels - 1:
            break
        rh_all = np.concatenate(all_rh)
        vh_all = np.concatenate(all_vh)
        depth_all = np.concatenate(all_depth)
        order = np.lexsort((np.arange(depth_all.size), -depth_all.astype(np.int64)))[:keep]
        width = sigma / shrink**level
        prh = np.repeat(rh_all[order], per_seed) + width * rng.standard_normal(
            order.size * per_seed
        )
        pvh = np.repeat(vh_all[order], per_seed) + width * rng.standard_normal(
            order.size * per_seed
        )
        inside = prh**2 + pvh**2 <= L**2
        cand_rh, cand_vh = prh[inside], pvh[inside]
    rh_all = np.concatenate(all_rh)
    vh_all = np.concatenate(all_vh)
    r0, vy0 = params.from_hat(rh_all, vh_all)
    if found:
        comp = found[0]
        for c in found[1:]:
            comp = _concat_branches(comp, c)
    else:
        comp = Branches.start_at(np.zeros(0), np.zeros(0), record=True)
        comp.gaits = np.zeros((0, n_steps), dtype=np.int8)
        comp.states = np.zeros((0, n_steps, 2))
    return SearchResult(
        r0=np.asarray(r0),
        vy0=np.asarray(vy0),
        depth=np.concatenate(all_depth),
        level=np.concatenate(all_level),
        completions=comp,
        n_steps=n_steps,
    )


def _concat_branches(a: Branches, b: Branches) -> Branches:
    return Branches(
        start=np.concatenate([a.start, b.start]),
        r=np.concatenate([a.r, b.r]),
        vy=np.concatenate([a.vy, b.vy]),
        gaits=np.concatenate([a.gaits, b.gaits]),
        states=None
        if a.states is None or b.states is None
        else np.concatenate([a.states, b.states]),
        n_transitions=np.concatenate([a.n_transitions, b.n_transitions]),
        depth=a.depth,
        extra={k: np.concatenate([a.extra[k], b.extra[k]]) for k in a.extra if k in b.extra},
    )


def _medoid(points: NDArray, limit: int = 3000) -> int:
    pts = np.asarray(points, dtype=np.float64)
    idx = np.arange(pts.shape[0])
    if idx.size > limit:
        idx = idx[np.linspace(0, idx.size - 1, limit).astype(np.int64)]
    sub = pts[idx]
    d = np.sqrt(((sub[:, None, :] - sub[None, :, :]) ** 2).sum(-1)).sum(1)
    return int(idx[int(np.argmin(d))])


def choose_solution(
    result: SearchResult, params: Params
) -> tuple[int, list[str], NDArray, dict[str, int]] | None:
    """The interpolated solution to report (see the module notes).

    Returns
    -------
    tuple or None
        (index of the completing branch, its gaits, its states (n_steps, 2) [m, m/s], counts
        of the gait assignments among all completing branches), or None if nothing completed.
    """
    comp = result.completions
    if comp.size == 0:
        return None
    keys = [" ".join(_NAMES[int(c)] for c in row) for row in comp.gaits]
    counts = Counter(keys)
    best_key = sorted(counts.items(), key=lambda kv: (-kv[1], kv[0]))[0][0]
    members = np.flatnonzero(np.asarray(keys) == best_key)
    starts = comp.start[members]
    rh, vh = params.to_hat(result.r0[starts], result.vy0[starts])
    pick = members[_medoid(np.stack([rh, vh], 1))]
    gaits = [_NAMES[int(c)] for c in comp.gaits[pick]]
    named = {key: int(n) for key, n in sorted(counts.items(), key=lambda kv: (-kv[1], kv[0]))}
    return int(pick), gaits, np.asarray(comp.states[pick]), named


def deepest_branch(
    alphas_deg: Sequence[float],
    r0: float,
    vy0: float,
    step_fn: StepFn,
    max_transitions: int,
) -> tuple[list[str], NDArray]:
    """The first (R before W before GR) of the deepest branches from one initial condition.

    Returns
    -------
    gaits : list of str
        Gaits of the steps it takes.
    states : numpy.ndarray
        States after each of them [m, m/s], (n_taken, 2).
    """
    b = Branches.start_at(np.array([r0]), np.array([vy0]), record=True)
    best = b
    for j, a in enumerate(alphas_deg):
        b = advance(b, step_fn, j + 1, float(a), max_transitions)
        if b.size == 0:
            break
        best = b
    if best.gaits.shape[1] == 0:
        return [], np.zeros((0, 2))
    return [_NAMES[int(c)] for c in best.gaits[0]], np.asarray(best.states[0])


# --------------------------------------------------------------------------------------------
# direct analyses of the printed sequence


def window_check(
    alphas_deg: Sequence[float],
    first_step: int,
    r: NDArray,
    vy: NDArray,
    params: Params,
    tol: Tolerances,
) -> dict[str, Any]:
    """Which start points survive a window of consecutive steps, with any gaits, by simulation.

    Parameters
    ----------
    alphas_deg : sequence of float
        Angles of the window's steps [degree].
    first_step : int
        Number of the window's first step in the whole sequence [-].
    r, vy : numpy.ndarray
        Start points on S [m, m/s] (e.g. the vertices of a fine mesh).

    Returns
    -------
    dict
        ``steps`` (numbers), ``alphas``, ``start_points``, ``survivors`` after each step
        (branches with any gait assignment and any number of transitions).
    """
    b = direct_branches(alphas_deg, r, vy, direct_step_fn(params, tol), None, first_step=first_step)
    return {
        "steps": list(range(first_step, first_step + len(alphas_deg))),
        "alphas": [float(a) for a in alphas_deg],
        "start_points": int(np.asarray(r).size),
        "survivors": [int(s) for s in b.survivors],
    }


def single_digit_variants(value: float, decimals: int = 3) -> list[float]:
    """Numbers that differ from ``value``, printed with ``decimals`` decimals, in one digit.

    Parameters
    ----------
    value : float
        A printed number, e.g. 72.35 (printed "72.350").
    decimals : int
        Decimals of the printed form [-].

    Returns
    -------
    list of float
        Every number obtained by replacing one digit of the printed form by another digit,
        sorted; leading zeros are allowed (72.350 -> 02.350 = 2.35).
    """
    text = f"{float(value):.{int(decimals)}f}"
    out = set()
    for i, ch in enumerate(text):
        if not ch.isdigit():
            continue
        for d in "0123456789":
            if d != ch:
                out.add(round(float(text[:i] + d + text[i + 1 :]), int(decimals)))
    return sorted(out)


def scan_step_angle(
    alphas_deg: Sequence[float],
    step: int,
    candidates: NDArray,
    prefix: Branches,
    params: Params,
    tol: Tolerances,
    n_transitions: int,
) -> dict[str, Any]:
    """Replace the angle of one step by each candidate and find which complete, by simulation.

    Parameters
    ----------
    alphas_deg : sequence of float
        The sequence [degree].
    step : int
        Number (1-based) of the step whose angle is replaced [-].
    candidates : numpy.ndarray
        Candidate angles [degree].
    prefix : Branches
        Branches that took steps 1 .. step - 1 of the sequence by direct simulation, states
        recorded (e.g. the completions of a :func:`refine_search` of the prefix).
    n_transitions : int
        Transitions required at the end [-].

    Returns
    -------
    dict
        ``feasible_alphas`` (candidates completed by at least one prefix branch) and
        ``completions`` (count per feasible angle), JSON-ready, and ``branches``: the
        completing :class:`Branches` (``extra["alpha"]`` holds the angle; not JSON).
    """
    n = len(alphas_deg)
    if not 1 <= step <= n:
        raise ValueError(f"step must be in 1..{n}, got {step}")
    if prefix.gaits.shape[1] != step - 1:
        raise ValueError(f"prefix branches took {prefix.gaits.shape[1]} steps, expected {step - 1}")
    cand = np.asarray([check_alpha_deg(a) for a in np.atleast_1d(candidates)], dtype=np.float64)
    fn = direct_step_fn(params, tol)
    reps = np.repeat(np.arange(prefix.size), cand.size)
    b = prefix.select(reps)
    b.extra["alpha"] = np.tile(cand, prefix.size)
    b = advance(b, fn, step, b.extra["alpha"], n_transitions)
    for j in range(step, n):
        if b.size == 0:
            break
        b = advance(b, fn, j + 1, float(alphas_deg[j]), n_transitions)
    done = _completed(b, n, n_transitions)
    c = b.select(done)
    feasible, counts = np.unique(c.extra.get("alpha", np.zeros(0)), return_counts=True)
    return {
        "step": int(step),
        "printed_alpha": float(alphas_deg[step - 1]),
        "candidates": {"min": float(cand.min()), "max": float(cand.max()), "count": int(cand.size)},
        "prefix_branches": int(prefix.size),
        "feasible_alphas": [float(a) for a in feasible],
        "completions": [int(k) for k in counts],
        "branches": c,
    }


# --------------------------------------------------------------------------------------------
# replay by direct simulation


def _hat_distance(params: Params, a: NDArray, b: NDArray) -> NDArray:
    ra, va = params.to_hat(a[..., 0], a[..., 1])
    rb, vb = params.to_hat(b[..., 0], b[..., 1])
    return np.hypot(ra - rb, va - vb) / params.L


def replay(
    r0: float,
    vy0: float,
    alphas_deg: Sequence[float],
    gaits: Sequence[str],
    params: Params,
    tol: Tolerances,
    reference_states: NDArray | None = None,
) -> dict[str, Any]:
    """Replay a sequence by direct simulation and compare with a reference path.

    Parameters
    ----------
    r0, vy0 : float
        Initial condition on S [m, m/s].
    alphas_deg, gaits : sequence
        Angle [degree] and gait of each step (as long as each other).
    reference_states : numpy.ndarray, optional
        States of the reference (e.g. interpolated) path after each step [m, m/s], (n, 2);
        gives the drift and the one-step error (a direct step from each reference state
        against the next reference state).

    Returns
    -------
    dict
        ``completed_steps``, ``failure`` (None or step number, outcome name and the gait label
        the simulation produced), ``states`` (direct, None after the failure), ``steps``
        (:meth:`StepResult.as_dict` of each step taken), and with a reference: ``drift`` and
        ``one_step_error`` (per step: ``dr`` [m], ``dvy`` [m/s], ``distance_over_L``).
    """
    labels = _labels(gaits)
    alphas = [float(a) for a in alphas_deg]
    if len(labels) != len(alphas):
        raise ValueError(f"got {len(labels)} gaits for {len(alphas)} angles")
    res: list[StepResult] = iterate(labels, r0, vy0, alphas, params, tol)
    ok = [s for s in res if s.ok]
    completed = len(ok)
    failure = None
    if completed < len(alphas):
        bad = res[-1]
        failure = {
            "step": completed + 1,
            "outcome": bad.outcome_name,
            "gait_requested": labels[completed],
            "gait_happened": bad.gait,
        }
    states: list[list[float] | None] = [[s.r, s.vy] for s in ok]
    states += [None] * (len(alphas) - completed)
    out: dict[str, Any] = {
        "completed_steps": completed,
        "failure": failure,
        "states": states,
        "steps": [s.as_dict() for s in res],
    }
    if reference_states is not None:
        ref = np.asarray(reference_states, dtype=np.float64)
        drift = []
        for k in range(min(completed, ref.shape[0])):
            sim = np.array([ok[k].r, ok[k].vy])
            drift.append(
                {
                    "step": k + 1,
                    "dr": float(abs(sim[0] - ref[k, 0])),
                    "dvy": float(abs(sim[1] - ref[k, 1])),
                    "distance_over_L": float(_hat_distance(params, sim, ref[k])),
                }
            )
        out["drift"] = drift
        # one-step error: direct step from each reference state vs the reference's next state
        prev = np.vstack([[r0, vy0], ref[:-1]])
        n_ref = ref.shape[0]
        one = []
        for k in range(n_ref):
            d = step_arrays(
                labels[k], prev[k : k + 1, 0], prev[k : k + 1, 1], alphas[k], params, tol
            )
            good = int(d["outcome"][0]) == 0
            entry: dict[str, Any] = {
                "step": k + 1,
                "direct_outcome": _outcome_name(d["outcome"][0]),
            }
            if good:
                sim = np.array([float(d["r"][0]), float(d["vy"][0])])
                entry.update(
                    dr=float(abs(sim[0] - ref[k, 0])),
                    dvy=float(abs(sim[1] - ref[k, 1])),
                    distance_over_L=float(_hat_distance(params, sim, ref[k])),
                )
            one.append(entry)
        out["one_step_error"] = one
    return out


def _outcome_name(code: int) -> str:
    return OUTCOME_NAMES[int(code)]


def replay_many(
    r0: NDArray,
    vy0: NDArray,
    alphas_deg: Sequence[float],
    gait_codes: NDArray,
    params: Params,
    tol: Tolerances,
) -> NDArray:
    """Steps completed by direct simulation for many (initial condition, gait row) pairs.

    Parameters
    ----------
    r0, vy0 : numpy.ndarray
        Initial conditions [m, m/s], shape (n,).
    alphas_deg : sequence of float
        The angles [degree].
    gait_codes : numpy.ndarray
        Gait codes (1 R, 2 W, 3 GR), shape (n, n_steps).

    Returns
    -------
    numpy.ndarray
        Completed steps per row (int16).
    """
    r = np.asarray(r0, dtype=np.float64).copy()
    vy = np.asarray(vy0, dtype=np.float64).copy()
    n = r.size
    alive = np.ones(n, dtype=bool)
    done = np.zeros(n, dtype=np.int16)
    for k, a in enumerate(alphas_deg):
        for code in (1, 2, 3):
            sel = np.flatnonzero(alive & (gait_codes[:, k] == code))
            if sel.size == 0:
                continue
            res = step_arrays(_NAMES[code], r[sel], vy[sel], float(a), params, tol)
            ok = np.asarray(res["outcome"]) == 0
            r[sel[ok]] = res["r"][ok]
            vy[sel[ok]] = res["vy"][ok]
            alive[sel[~ok]] = False
        done[alive] = k + 1
    return done


# --------------------------------------------------------------------------------------------
# viable windows


def _run_ends(ok: NDArray, j: NDArray) -> tuple[NDArray, NDArray]:
    """First and last index of the run of True in each row of ``ok`` containing column j."""
    n, m = ok.shape
    lo = j.copy()
    hi = j.copy()
    for i in range(n):
        a = int(j[i])
        while a > 0 and ok[i, a - 1]:
            a -= 1
        b = int(j[i])
        while b < m - 1 and ok[i, b + 1]:
            b += 1
        lo[i], hi[i] = a, b
    return lo, hi


def viable_windows(
    gaits: Sequence[str],
    r: NDArray,
    vy: NDArray,
    alphas_deg: NDArray,
    params: Params,
    tol: Tolerances,
) -> tuple[NDArray, NDArray]:
    """Viable window of each step (gait g from state (r, vy)) around its angle alpha.

    The angles of a 0.1-degree grid over :data:`ALPHA_RANGE` are tried; the run of successful
    grid angles next to alpha is extended by bisection to :data:`_WINDOW_TOL` on both sides
    (an end at the range boundary stays there).

    Parameters
    ----------
    gaits : sequence of str
        Gait of each step.
    r, vy : numpy.ndarray
        State before each step [m, m/s].
    alphas_deg : numpy.ndarray
        Angle of each step [degree]; the step must succeed at it.

    Returns
    -------
    lo, hi : numpy.ndarray
        Window ends [degree]; NaN where the step at alpha itself fails.
    """
    labels = _labels(gaits)
    r = np.asarray(r, dtype=np.float64)
    vy = np.asarray(vy, dtype=np.float64)
    alpha = np.asarray(alphas_deg, dtype=np.float64)
    n = alpha.size
    lo = np.full(n, np.nan)
    hi = np.full(n, np.nan)
    a_min, a_max = ALPHA_RANGE
    grid = np.round(np.arange(a_min, a_max + 1e-9, _WINDOW_GRID_STEP), 6)
    for gait in set(labels):
        idx = np.flatnonzero(np.asarray(labels) == gait)
        ok_self = (
            np.asarray(step_arrays(gait, r[idx], vy[idx], alpha[idx], params, tol)["outcome"]) == 0
        )
        idx = idx[ok_self]
        if idx.size == 0:
            continue
        m = grid.size
        res = step_arrays(
            gait,
            np.repeat(r[idx], m),
            np.repeat(vy[idx], m),
            np.tile(grid, idx.size),
            params,
            tol,
        )
        ok = (np.asarray(res["outcome"]) == 0).reshape(idx.size, m)
        # the grid point nearest alpha on the successful side
        j = np.clip(np.searchsorted(grid, alpha[idx]), 0, m - 1)
        j = np.where(ok[np.arange(idx.size), j], j, np.clip(j - 1, 0, m - 1))
        has = ok[np.arange(idx.size), j]
        # where neither neighbour succeeds on the grid, the window is narrower than the grid
        ja, jb = _run_ends(ok, j)
        inner_lo = np.where(has, np.minimum(grid[ja], alpha[idx]), alpha[idx])
        inner_hi = np.where(has, np.maximum(grid[jb], alpha[idx]), alpha[idx])
        outer_lo = np.where(has & (ja > 0), grid[np.maximum(ja - 1, 0)], a_min)
        outer_hi = np.where(has & (jb < m - 1), grid[np.minimum(jb + 1, m - 1)], a_max)
        outer_lo = np.where(has, outer_lo, np.maximum(alpha[idx] - _WINDOW_GRID_STEP, a_min))
        outer_hi = np.where(has, outer_hi, np.minimum(alpha[idx] + _WINDOW_GRID_STEP, a_max))
        lo[idx] = _bisect_end(gait, r[idx], vy[idx], inner_lo, outer_lo, params, tol)
        hi[idx] = _bisect_end(gait, r[idx], vy[idx], inner_hi, outer_hi, params, tol)
    return lo, hi


def _bisect_end(gait, r, vy, inner, outer, params, tol) -> NDArray:
    """Bisect between a successful angle ``inner`` and ``outer`` (fails unless at the range end)."""
    a_min, a_max = ALPHA_RANGE
    inner = inner.copy()
    outer = outer.copy()
    at_end = (outer <= a_min) | (outer >= a_max)
    if at_end.any():
        res = step_arrays(gait, r[at_end], vy[at_end], outer[at_end], params, tol)
        ok_end = np.asarray(res["outcome"]) == 0
        sel = np.flatnonzero(at_end)
        inner[sel[ok_end]] = outer[sel[ok_end]]
    while True:
        open_ = np.abs(outer - inner) > _WINDOW_TOL
        if not open_.any():
            break
        sel = np.flatnonzero(open_)
        mid = 0.5 * (inner[sel] + outer[sel])
        res = step_arrays(gait, r[sel], vy[sel], mid, params, tol)
        ok = np.asarray(res["outcome"]) == 0
        inner[sel[ok]] = mid[ok]
        outer[sel[~ok]] = mid[~ok]
    return inner


# --------------------------------------------------------------------------------------------
# the constructed example (direct simulation)


@dataclass
class ConstructedExample:
    """A 26-step plan found by :func:`construct_example`.

    Attributes
    ----------
    chain : tuple of str
        Gaits of the blocks (four blocks for three transitions).
    r0, vy0 : float
        Initial condition [m, m/s].
    alphas : list of float
        Angle of each step [degree].
    gaits : list of str
        Gait of each step.
    grid_margins : list of float
        Margin of each angle on the search grid [degree].
    tried : list of dict
        Every chain tried, with its outcome (completed or the step at which the beam died).
    """

    chain: tuple[str, ...]
    r0: float
    vy0: float
    alphas: list[float]
    gaits: list[str]
    grid_margins: list[float]
    tried: list[dict[str, Any]]


class _Field:
    """Coarse viability field on a disk mesh and DP distances to transition-ready points."""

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
            ok, r2, v2 = _expand(g, self.r, self.vy, self.grid, params, tol)
            width, margin = _grid_windows(ok, d_alpha)
            self.data[g] = (ok, r2, v2, width, margin, np.maximum(width.max(axis=1), 0.0))
        self._dist: dict[tuple[str, str, float], NDArray] = {}

    def width(self, gait: str, r: NDArray, vy: NDArray) -> NDArray:
        """Interpolated widest window of ``gait`` at points [degree]."""
        rh, vh = self.params.to_hat(r, vy)
        w = interpolate_vertex_field(
            self.locator, self.data[gait][5], np.asarray(rh), np.asarray(vh)
        )
        return np.nan_to_num(w, nan=0.0)

    def distance(self, g: str, h: str, min_margin: float, r: NDArray, vy: NDArray) -> NDArray:
        """Steps of gait g (well inside their windows) to a point where h has a 2*margin window."""
        key = (g, h, float(min_margin))
        if key not in self._dist:
            ok, r2, v2, width, margin, _ = self.data[g]
            good = (margin >= min_margin) & (margin >= 0.25 * width)
            i, j = np.nonzero(good)
            rh, vh = self.params.to_hat(r2[i, j], v2[i, j])
            nv = self._nearest(np.asarray(rh), np.asarray(vh))
            d = np.where(self.data[h][5] >= 2.0 * min_margin, 0.0, np.inf)
            for _ in range(40):
                dy = np.where(nv >= 0, d[np.maximum(nv, 0)], np.inf)
                best = np.full(d.size, np.inf)
                np.minimum.at(best, i, dy)
                nd = np.minimum(d, 1.0 + best)
                if np.array_equal(nd, d):
                    break
                d = nd
            self._dist[key] = d
        d = self._dist[key]
        rh, vh = self.params.to_hat(r, vy)
        nv = self._nearest(np.asarray(rh, float), np.asarray(vh, float))
        return np.where(nv >= 0, d[np.maximum(nv, 0)], np.inf)

    def _nearest(self, rh: NDArray, vh: NDArray) -> NDArray:
        t, lam = locate(self.locator, rh, vh)
        verts = self.locator.triangles[np.where(t >= 0, t, 0)]
        pick = verts[np.arange(verts.shape[0]), np.argmax(np.nan_to_num(lam, nan=-1.0), axis=1)]
        return np.where(t >= 0, pick, -1)


def _expand(gait, r, vy, grid, params, tol):
    n, m = np.asarray(r).size, grid.size
    res = step_arrays(gait, np.repeat(r, m), np.repeat(vy, m), np.tile(grid, n), params, tol)
    ok = (np.asarray(res["outcome"]) == 0).reshape(n, m)
    return ok, np.asarray(res["r"]).reshape(n, m), np.asarray(res["vy"]).reshape(n, m)


def _grid_windows(ok: NDArray, d: float) -> tuple[NDArray, NDArray]:
    """Width of the run of successes through each grid angle, and its grid margin [degree]."""
    n, m = ok.shape
    left = np.zeros((n, m), dtype=np.int64)
    right = np.zeros((n, m), dtype=np.int64)
    for j in range(m):
        left[:, j] = np.where(ok[:, j], (left[:, j - 1] if j else 0) + 1, 0)
    for j in range(m - 1, -1, -1):
        right[:, j] = np.where(ok[:, j], (right[:, j + 1] if j < m - 1 else 0) + 1, 0)
    width = np.where(ok, (left + right - 2) * d, -1.0)
    margin = np.where(ok, (np.minimum(left, right) - 0.5) * d, -1.0)
    return width, margin


@dataclass
class _Node:
    x: NDArray
    gaits: list[str]
    alphas: list[float]
    margins: list[float]
    min_margin: float
    stage: int
    block: int


def _chain_pairs_ok(chain: Sequence[str]) -> bool:
    return all((a, b) in TRANSITION_PAIRS for a, b in zip(chain[:-1], chain[1:], strict=True))


def allowed_chains(n_transitions: int = 3) -> list[tuple[str, ...]]:
    """Gait chains with ``n_transitions`` transitions, each one of :data:`TRANSITION_PAIRS`."""
    chains: list[tuple[str, ...]] = [(g,) for g in GAITS]
    for _ in range(n_transitions):
        chains = [c + (b,) for c in chains for (a, b) in TRANSITION_PAIRS if a == c[-1]]
    return chains


def construct_example(
    params: Params,
    tol: Tolerances,
    chains: Sequence[Sequence[str]] | None = None,
    n_steps: int = 26,
    min_margin: float = 1.0,
    min_blocks: Sequence[int] = (5, 1, 3, 4),
    max_blocks: Sequence[int] = (26, 2, 26, 26),
    beam_width: int = 24,
    grid_step: float = 0.1,
    candidate_every: int = 3,
    field_vertices: int = 2000,
    field_d_alpha: float = 0.25,
) -> ConstructedExample | None:
    """Beam search for a ``n_steps``-step example with three transitions (see the module notes).

    Parameters
    ----------
    params, tol : Params, Tolerances
        Model and integrator.
    chains : sequence of gait chains, optional
        Chains of four blocks to try in order (default: :func:`allowed_chains`, those that end
        in running first, then the rest); the first that completes is returned.
    n_steps : int
        Length of the example [-].
    min_margin : float
        Smallest grid margin of an angle [degree].
    min_blocks, max_blocks : sequence of int
        Length limits of the four blocks [-]; a GR block is at most ``max_blocks[1]`` long
        wherever it is in the chain.
    beam_width : int
        States kept per chain stage and ranking [-].
    grid_step : float
        Angle grid [degree].
    candidate_every : int
        Only every n-th grid angle is a candidate [-].
    field_vertices : int
        Vertices of the coarse mesh of the lookahead field [-].
    field_d_alpha : float
        Angle step of the lookahead field [degree].

    Returns
    -------
    ConstructedExample or None
        None if no chain completes.
    """
    if min_margin <= 0:
        raise ValueError(f"min_margin must be positive, got {min_margin}")
    if chains is None:
        all_chains = allowed_chains(3)
        chains = [c for c in all_chains if c[-1] == "R"] + [c for c in all_chains if c[-1] != "R"]
    chains = [tuple(check_gait(g) for g in c) for c in chains]
    for c in chains:
        if len(c) != 4:
            raise ValueError(f"a chain of three transitions has four gaits, got {c!r}")
    fld = _Field(params, tol, field_vertices, field_d_alpha)
    grid = np.round(np.arange(ALPHA_RANGE[0], ALPHA_RANGE[1] + 1e-9, grid_step), 6)
    tried: list[dict[str, Any]] = []
    for chain in chains:
        best, died = _beam(
            chain,
            fld,
            grid,
            params,
            tol,
            n_steps,
            min_margin,
            min_blocks,
            max_blocks,
            beam_width,
            candidate_every,
        )
        tried.append({"chain": list(chain), "completed": best is not None, "died_at_step": died})
        if best is not None:
            return ConstructedExample(
                chain=chain,
                r0=float(best[0][0]),
                vy0=float(best[0][1]),
                alphas=[float(a) for a in best[1].alphas],
                gaits=list(best[1].gaits),
                grid_margins=[float(m) for m in best[1].margins],
                tried=tried,
            )
    return None


def _beam(chain, fld, grid, params, tol, n_steps, min_margin, min_blocks, max_blocks, width, every):
    """One chain's beam search; returns ((r0, vy0), node) or (None, step at which it died)."""
    cap = 3.0 * min_margin
    w0 = fld.data[chain[0]][5]
    order = np.argsort(-w0, kind="stable")[:width]
    nodes = [_Node(np.array([fld.r[i], fld.vy[i]]), [], [], [], np.inf, 0, 0) for i in order]
    origin = {id(n): (float(n.x[0]), float(n.x[1])) for n in nodes}
    roots = {id(n): origin[id(n)] for n in nodes}
    for k in range(n_steps):
        left = n_steps - k
        children: list[_Node] = []
        child_root: list[tuple[float, float]] = []
        for gait in dict.fromkeys(chain):
            sel: list[tuple[_Node, int, int]] = []
            for nd in nodes:
                if k == 0:
                    if gait == chain[0]:
                        sel.append((nd, 0, 1))
                    continue
                st, blk = nd.stage, nd.block
                limit = max_blocks[1] if chain[st] == "GR" else max_blocks[st]
                if gait == chain[st] and blk < limit and left > sum(min_blocks[st + 1 :]):
                    sel.append((nd, st, blk + 1))
                if (
                    st < 3
                    and gait == chain[st + 1]
                    and blk >= min_blocks[st]
                    and left >= sum(min_blocks[st + 1 :])
                ):
                    sel.append((nd, st + 1, 1))
            if not sel:
                continue
            xs = np.array([nd.x for nd, _, _ in sel])
            ok, r2, v2 = _expand(gait, xs[:, 0], xs[:, 1], grid, params, tol)
            w, mg = _grid_windows(ok, grid[1] - grid[0])
            good = (mg >= min_margin) & (mg >= 0.25 * w)
            good[:, np.arange(grid.size) % every != 0] = False
            ii, jj = np.nonzero(good)
            for i, j in zip(ii, jj, strict=True):
                nd, st, blk = sel[i]
                children.append(
                    _Node(
                        np.array([r2[i, j], v2[i, j]]),
                        nd.gaits + [gait],
                        nd.alphas + [float(grid[j])],
                        nd.margins + [float(mg[i, j])],
                        min(nd.min_margin, float(mg[i, j])),
                        st,
                        blk,
                    )
                )
                child_root.append(roots[id(nd)])
        if not children:
            return None, k + 1
        xs = np.array([c.x for c in children])
        base = np.array([min(c.min_margin, cap) for c in children])
        widths = {g: fld.width(g, xs[:, 0], xs[:, 1]) for g in dict.fromkeys(chain)}
        stay = base + 0.3 * np.minimum(
            np.array([widths[c.gaits[-1]][i] for i, c in enumerate(children)]), 6.0
        )
        dist = {
            s: fld.distance(chain[s], chain[s + 1], min_margin, xs[:, 0], xs[:, 1])
            for s in range(3)
        }
        go = np.array(
            [
                base[i] - 2.0 * dist[c.stage][i] if c.stage < 3 else -np.inf
                for i, c in enumerate(children)
            ]
        )
        keep: list[int] = []
        seen: set = set()
        for score in (stay, go):
            per: dict[int, int] = {}
            for o in np.argsort(-score, kind="stable"):
                if not np.isfinite(score[o]):
                    break
                c = children[o]
                key = (
                    round(float(c.x[0]) / (params.L * 0.005)),
                    round(float(c.x[1]) / (params.L * params.omega * 0.005)),
                    c.stage,
                    c.gaits[-1],
                )
                if key in seen or per.get(c.stage, 0) >= width // 2:
                    continue
                seen.add(key)
                per[c.stage] = per.get(c.stage, 0) + 1
                keep.append(int(o))
        nodes = [children[o] for o in keep]
        roots = {id(children[o]): child_root[o] for o in keep}
    final = [nd for nd in nodes if nd.stage == 3]
    if not final:
        return None, n_steps
    best = max(final, key=lambda c: (c.min_margin, -sum(c.alphas)))
    return (roots[id(best)], best), n_steps


# --------------------------------------------------------------------------------------------
# robustness


def open_loop_robustness(
    r0: float,
    vy0: float,
    alphas_deg: Sequence[float],
    gaits: Sequence[str],
    params: Params,
    tol: Tolerances,
    sigma: float = 0.25,
    trials: int = 200,
    seed: int = 7,
) -> dict[str, Any]:
    """Fraction of trials completing the sequence when every angle gets N(0, sigma^2) noise.

    Parameters
    ----------
    sigma : float
        Standard deviation of the angle noise [degree].
    trials : int
        Number of trials [-].

    Returns
    -------
    dict
        ``sigma``, ``trials``, ``completed_fraction``, ``mean_steps``, ``median_steps`` and
        ``completed_steps_histogram`` (trials per number of completed steps).
    """
    rng = np.random.default_rng(seed)
    alphas = np.asarray(alphas_deg, dtype=np.float64)
    noisy = np.clip(
        alphas[None, :] + sigma * rng.standard_normal((trials, alphas.size)), 1e-6, 90.0
    )
    codes = np.array([[_CODES[g] for g in _labels(gaits)]] * trials, dtype=np.int8)
    r = np.full(trials, float(r0))
    vy = np.full(trials, float(vy0))
    alive = np.ones(trials, dtype=bool)
    done = np.zeros(trials, dtype=np.int16)
    for k in range(alphas.size):
        for code in (1, 2, 3):
            sel = np.flatnonzero(alive & (codes[:, k] == code))
            if sel.size == 0:
                continue
            res = step_arrays(_NAMES[code], r[sel], vy[sel], noisy[sel, k], params, tol)
            ok = np.asarray(res["outcome"]) == 0
            r[sel[ok]] = res["r"][ok]
            vy[sel[ok]] = res["vy"][ok]
            alive[sel[~ok]] = False
        done[alive] = k + 1
    return {
        "sigma": float(sigma),
        "trials": int(trials),
        "completed_fraction": float(np.mean(done == alphas.size)),
        "mean_steps": float(np.mean(done)),
        "median_steps": float(np.median(done)),
        "completed_steps_histogram": np.bincount(done, minlength=alphas.size + 1).tolist(),
    }


# --------------------------------------------------------------------------------------------
# the whole analysis


def _as_list(states: NDArray | None) -> list[list[float] | None]:
    if states is None:
        return []
    return [[float(s[0]), float(s[1])] for s in np.asarray(states)]


def _pad(values: list, n: int) -> list:
    return list(values) + [None] * (n - len(values))


def _subsample(b: Branches, limit: int) -> Branches:
    if b.size <= limit:
        return b
    return b.select(np.linspace(0, b.size - 1, limit).astype(np.int64))


def _record(
    name: str,
    description: str,
    method: str,
    r0: float,
    vy0: float,
    alphas: Sequence[float],
    gaits: Sequence[str | None],
    states: list,
    rep: dict[str, Any],
    params: Params,
    **extra: Any,
) -> dict[str, Any]:
    n = len(alphas)
    known = [g for g in gaits if g is not None]
    rec = {
        "name": name,
        "description": description,
        "method": method,
        "energy": params.energy,
        "r0": float(r0),
        "vy0": float(vy0),
        "alphas": [float(a) for a in alphas],
        "gaits": _pad(known, n),
        "states": _pad(states, n),
        "method_steps": len(states),
        "transitions": transitions(known),
        "n_transitions": count_transitions(known),
        "completed_steps": rep["completed_steps"],
        "failure": rep["failure"],
        "simulated_states": _pad(rep["states"], n)[:n],
        "step_results": rep["steps"],
    }
    for key in ("drift", "one_step_error"):
        if key in rep:
            rec[key] = rep[key]
    rec.update(extra)
    return rec


def _direct_details(rec: dict[str, Any], params: Params, tol: Tolerances) -> None:
    """Add viable windows, margins and open-loop robustness of a completed direct example."""
    n_ok = rec["completed_steps"]
    if n_ok == 0:
        return
    prev = [[rec["r0"], rec["vy0"]]] + rec["simulated_states"][: n_ok - 1]
    prev_a = np.asarray(prev, dtype=np.float64)
    alphas = np.asarray(rec["alphas"][:n_ok])
    lo, hi = viable_windows(rec["gaits"][:n_ok], prev_a[:, 0], prev_a[:, 1], alphas, params, tol)
    margin = np.minimum(alphas - lo, hi - alphas)
    rec["windows"] = [[float(a), float(b)] for a, b in zip(lo, hi, strict=True)]
    rec["margins"] = [float(m) for m in margin]
    rec["window_position"] = [
        float((a - x) / (y - x)) if y > x else 0.5 for a, x, y in zip(alphas, lo, hi, strict=True)
    ]
    rec["min_margin"] = float(np.min(margin))
    if n_ok == len(rec["alphas"]):
        rec["robustness"] = [
            open_loop_robustness(
                rec["r0"], rec["vy0"], rec["alphas"], rec["gaits"], params, tol, sigma=s
            )
            for s in (0.1, 0.25, 0.5)
        ]


def find_obstruction(
    alphas_deg: Sequence[float],
    r: NDArray,
    vy: NDArray,
    params: Params,
    tol: Tolerances,
    n_transitions: int,
) -> dict[str, Any]:
    """First step that no start point passes, and the shortest window ending there that fails.

    Parameters
    ----------
    alphas_deg : sequence of float
        The sequence [degree].
    r, vy : numpy.ndarray
        Start points on S [m, m/s].
    n_transitions : int
        Transition limit of the forward pass [-].

    Returns
    -------
    dict
        ``forward_survivors`` (branches alive after each step from the start points, at most
        ``n_transitions`` transitions), ``first_dead_step`` (None if some branch completes) and
        ``window`` (:func:`window_check` of the shortest window, any gaits, any transitions,
        that ends at the first dead step and has no survivor; None if none).
    """
    fn = direct_step_fn(params, tol)
    fwd = direct_branches(alphas_deg, r, vy, fn, n_transitions)
    surv = [int(s) for s in fwd.survivors]
    dead = next((k + 1 for k, s in enumerate(surv) if s == 0), None)
    window = None
    if dead is not None:
        for first in range(dead, 0, -1):
            w = window_check(alphas_deg[first - 1 : dead], first, r, vy, params, tol)
            if w["survivors"][-1] == 0:
                window = w
                break
    return {
        "start_points": int(np.asarray(r).size),
        "forward_survivors": surv,
        "first_dead_step": dead,
        "window": window,
    }


def analyse(
    params: Params,
    tol: Tolerances,
    n_vertices: int = 300_000,
    check_vertices: int = 30_000,
    alphas_deg: Sequence[float] = PAPER_ALPHAS,
    n_transitions: int = 3,
    log: Callable[[str], None] | None = None,
    n_initial: int = 200_000,
    levels: int = 8,
    pool_initial: int = 50_000,
    scan_branches: int = 300,
    beam_width: int = 24,
    field_vertices: int = 2000,
) -> list[dict[str, Any]]:
    """The whole analysis of the paper's example; returns the JSON records (one per example).

    1. Direct simulation of the printed sequence from the vertices of a mesh with
       ``check_vertices`` vertices: the first step no branch passes and the shortest window of
       steps ending there that fails from every start point (:func:`find_obstruction`).
    2. The angle of the step before that one is scanned (55-90 degrees, 0.1-degree grid) from a
       pool of directly simulated branches of the preceding steps (:func:`refine_search` with
       direct steps); the single-digit variants (:func:`single_digit_variants`) of the printed
       angle inside the hull of the feasible angles are the candidate misprints; the one
       closest to the printed value (else the feasible angle with most completions) is used.
    3. The maps at the angles of both sequences on a mesh of ``n_vertices`` vertices; the
       paper's method (:func:`refine_search` with :func:`interpolated_step_fn`) on the printed
       and the corrected sequence; the chosen solution (:func:`choose_solution`) replayed by
       direct simulation (:func:`replay`), and every interpolated completion too
       (:func:`replay_many`).
    4. A direct-simulation solution of the corrected sequence from the branch pool.
    5. A constructed example (:func:`construct_example`) with its windows and robustness.

    Parameters
    ----------
    params, tol : Params, Tolerances
        Model and integrator.
    n_vertices : int
        Vertices of the interpolation mesh [-].
    check_vertices : int
        Vertices of the mesh whose vertices are the start points of the direct checks [-].
    alphas_deg : sequence of float
        The printed sequence [degree].
    n_transitions : int
        Transitions of the example [-].
    log : callable, optional
        Receives progress messages.
    n_initial, levels : int
        Initial conditions of level 0 and number of levels of the interpolated searches [-].
    pool_initial : int
        Initial conditions of level 0 of the direct search for the branch pool [-].
    scan_branches : int
        Branches of the pool (evenly subsampled) from which the angle scan starts [-].
    beam_width, field_vertices : int
        Beam width and lookahead-field mesh of :func:`construct_example` [-].

    Returns
    -------
    list of dict
        The records (see :func:`_record`), in the order: printed sequence (interpolation),
        corrected sequence (interpolation), corrected sequence (simulation) if found,
        constructed example (simulation) if found.
    """
    say = log or (lambda msg: None)
    for name, value in (
        ("n_vertices", n_vertices),
        ("check_vertices", check_vertices),
        ("n_initial", n_initial),
        ("levels", levels),
        ("pool_initial", pool_initial),
        ("scan_branches", scan_branches),
        ("beam_width", beam_width),
        ("field_vertices", field_vertices),
    ):
        if int(value) != value or value < (2 if name in ("levels", "beam_width") else 12):
            raise ValueError(
                f"{name} must be an integer of at least 12 (2 for levels and "
                f"beam_width), got {value!r}"
            )
    seq = [float(check_alpha_deg(a)) for a in alphas_deg]
    n = len(seq)
    check = disk_mesh(params, check_vertices)
    cr, cv = np.asarray(check["r"].values), np.asarray(check["vy"].values)
    direct = direct_step_fn(params, tol)

    # 1. the obstruction of the printed sequence
    obstruction = find_obstruction(seq, cr, cv, params, tol, n_transitions)
    say(
        f"direct forward pass of the printed sequence: survivors {obstruction['forward_survivors']}"
    )
    say(f"obstruction window: {obstruction['window']}")

    # 2. scan the angle of the step before the first dead step
    dead = obstruction["first_dead_step"]
    variant_seq = None
    scan_info: dict[str, Any] | None = None
    pool = None
    if dead is not None and dead >= 2:
        step = dead - 1
        pre = refine_search(
            seq[: step - 1],
            direct,
            params,
            n_transitions,
            n_initial=pool_initial,
            levels=3,
            keep=max(10, pool_initial // 170),
            per_seed=40,
            enough=3000,
            exact=False,
        )
        pool = pre.completions
        pool_r0, pool_vy0 = pre.r0, pre.vy0
        say(f"prefix pool: {pool.size} branches after {step - 1} steps")
        cand = np.round(np.arange(ALPHA_RANGE[0], ALPHA_RANGE[1] + 1e-9, 0.1), 3)
        scan = scan_step_angle(
            seq, step, cand, _subsample(pool, scan_branches), params, tol, n_transitions
        )
        feas = scan["feasible_alphas"]
        scan_info = {k: v for k, v in scan.items() if k != "branches"}
        scan_info["prefix_search"] = pre.summary()
        variants = single_digit_variants(seq[step - 1])
        inside = [v for v in variants if feas and min(feas) <= v <= max(feas)]
        scan_info["feasible_hull"] = [min(feas), max(feas)] if feas else None
        scan_info["single_digit_variants_inside"] = inside
        if inside:
            choice = min(inside, key=lambda v: (abs(v - seq[step - 1]), v))
            scan_info["choice_rule"] = "single-digit variant of the printed angle"
        elif feas:
            choice = feas[int(np.argmax(scan["completions"]))]
            scan_info["choice_rule"] = "feasible angle with the most completions"
        else:
            choice = None
        scan_info["chosen_alpha"] = choice
        say(f"scan of step {step}: feasible {feas}, variants inside {inside}, chosen {choice}")
        if choice is not None:
            variant_seq = list(seq)
            variant_seq[step - 1] = float(choice)

    # 3. the paper's method on the printed and the corrected sequence
    angles = set(seq) | (set(variant_seq) if variant_seq else set())
    maps = section_maps(sorted(angles), params, tol, n_vertices)
    mesh_info = maps.describe()
    interp = interpolated_step_fn(maps)
    say(f"maps on {maps.n_vertices} vertices at {len(angles)} angles")
    records: list[dict[str, Any]] = []

    res = refine_search(seq, interp, params, n_transitions, n_initial=n_initial, levels=levels)
    records.append(
        _interpolated_record(
            "paper_printed",
            "The paper's sequence as printed, by the paper's method (interpolation).",
            seq,
            res,
            interp,
            params,
            tol,
            n_transitions,
            mesh_info,
            obstruction=obstruction,
        )
    )
    say(f"printed sequence by interpolation: {res.summary()}")
    if variant_seq is not None:
        res_v = refine_search(
            variant_seq, interp, params, n_transitions, n_initial=n_initial, levels=levels
        )
        say(f"corrected sequence by interpolation: {res_v.summary()}")
        rec = _interpolated_record(
            "paper_corrected",
            f"The paper's sequence with step {dead - 1} at {variant_seq[dead - 2]:g} degree "
            f"instead of {seq[dead - 2]:g}, by the paper's method (interpolation).",
            variant_seq,
            res_v,
            interp,
            params,
            tol,
            n_transitions,
            mesh_info,
            scan=scan_info,
        )
        records.append(rec)

        # 4. direct solution of the corrected sequence from the branch pool
        step = dead - 1
        sol = scan_step_angle(
            variant_seq,
            step,
            np.array([variant_seq[step - 1]]),
            pool,
            params,
            tol,
            n_transitions,
        )["branches"]
        say(f"corrected sequence by simulation: {sol.size} completing branches from the pool")
        if sol.size:
            rh, vh = params.to_hat(pool_r0[sol.start], pool_vy0[sol.start])
            pick = _medoid(np.stack([rh, vh], 1))
            s0 = int(sol.start[pick])
            gaits = [_NAMES[int(c)] for c in sol.gaits[pick]]
            rep = replay(pool_r0[s0], pool_vy0[s0], variant_seq, gaits, params, tol)
            rec_d = _record(
                "paper_corrected_direct",
                f"The corrected sequence (step {step} at {variant_seq[step - 1]:g} degree), "
                "initial condition and gaits found by direct simulation.",
                "simulation",
                pool_r0[s0],
                pool_vy0[s0],
                variant_seq,
                gaits,
                rep["states"][: rep["completed_steps"]],
                rep,
                params,
                search={
                    "completing_branches": int(sol.size),
                    "distinct_initial_conditions": int(np.unique(sol.start).size),
                },
            )
            _direct_details(rec_d, params, tol)
            records.append(rec_d)

    # 5. the constructed example
    ex = construct_example(
        params, tol, n_steps=n, beam_width=beam_width, field_vertices=field_vertices
    )
    if ex is not None:
        rep = replay(ex.r0, ex.vy0, ex.alphas, ex.gaits, params, tol)
        rec_c = _record(
            "constructed",
            "A 26-step example with three transitions among the paper's pairs, every angle "
            "well inside its viable window, built and checked by direct simulation.",
            "simulation",
            ex.r0,
            ex.vy0,
            ex.alphas,
            ex.gaits,
            rep["states"][: rep["completed_steps"]],
            rep,
            params,
            chain=list(ex.chain),
            chains_tried=ex.tried,
            grid_margins=ex.grid_margins,
        )
        _direct_details(rec_c, params, tol)
        records.append(rec_c)
        say(f"constructed example: chain {ex.chain}, completed {rep['completed_steps']}")
    else:
        say("constructed example: no chain completed")
    return records


def _interpolated_record(
    name: str,
    description: str,
    seq: list[float],
    res: SearchResult,
    interp: StepFn,
    params: Params,
    tol: Tolerances,
    n_transitions: int,
    mesh_info: dict[str, Any],
    **extra: Any,
) -> dict[str, Any]:
    chosen = choose_solution(res, params)
    n = len(seq)
    info: dict[str, Any] = {"mesh": mesh_info, "search": res.summary()}
    if chosen is not None:
        i, gaits, states, counts = chosen
        s0 = int(res.completions.start[i])
        r0, vy0 = float(res.r0[s0]), float(res.vy0[s0])
        info["gait_assignments"] = counts
        comp = res.completions
        done = replay_many(res.r0[comp.start], res.vy0[comp.start], seq, comp.gaits, params, tol)
        info["direct_replay_of_all_completions"] = {
            "count": int(done.size),
            "completed_all": int(np.sum(done == n)),
            "completed_steps_histogram": np.bincount(done, minlength=n + 1).tolist(),
        }
    else:
        deepest = np.flatnonzero(res.depth == res.depth.max())
        rh, vh = params.to_hat(res.r0[deepest], res.vy0[deepest])
        s0 = int(deepest[_medoid(np.stack([rh, vh], 1))])
        r0, vy0 = float(res.r0[s0]), float(res.vy0[s0])
        gaits, states = deepest_branch(seq, r0, vy0, interp, n_transitions)
        info["deepest_attempt"] = {
            "steps": len(gaits),
            "failing_step": len(gaits) + 1,
            "note": "no branch completes; this is the deepest branch of the medoid of the "
            "deepest initial conditions",
        }
    rep = replay(r0, vy0, seq[: len(gaits)], gaits, params, tol, states)
    if chosen is None and rep["failure"] is None and len(gaits) < n:
        # the simulation took every step the interpolation took: try each gait on the next one
        last = rep["states"][len(gaits) - 1] if gaits else [r0, vy0]
        outcomes = {}
        for g in GAITS:
            d = step_arrays(g, last[0], last[1], seq[len(gaits)], params, tol)
            outcomes[g] = _outcome_name(int(np.asarray(d["outcome"]).ravel()[0]))
        if all(v != "success" for v in outcomes.values()):
            rep["failure"] = {
                "step": len(gaits) + 1,
                "outcome": "no gait succeeds",
                "gait_requested": None,
                "gait_happened": None,
                "outcomes_by_gait": outcomes,
            }
    return _record(
        name,
        description,
        "interpolation",
        r0,
        vy0,
        seq,
        gaits,
        _as_list(states),
        rep,
        params,
        **info,
        **extra,
    )


# --------------------------------------------------------------------------------------------
# figures

#: Colours of the gaits in the figures.
GAIT_COLORS = {"R": "tab:red", "W": "tab:blue", "GR": "tab:green"}


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _disk_frame(ax, params: Params) -> None:
    t = np.linspace(0.0, 2.0 * np.pi, 721)
    r, vy = params.from_hat(params.L * np.cos(t), params.L * np.sin(t))
    ax.plot(r, vy, color="0.2", lw=1.0)
    ax.axvline(params.r0, color="0.4", lw=0.8, ls=":")
    ax.set_xlabel("leg length r [m]")
    ax.set_ylabel("vertical velocity $v_y$ [m/s]")


def _regions_background(
    ax, regions: xr.Dataset, mesh: xr.Dataset, params: Params, legend: bool
) -> None:
    from matplotlib.patches import Patch
    from matplotlib.tri import Triangulation

    tri = Triangulation(
        np.asarray(mesh["r"].values, dtype=np.float64),
        np.asarray(mesh["vy"].values, dtype=np.float64),
        np.asarray(mesh["triangles"].values, dtype=np.int64),
    )
    cap = int(regions.attrs.get("max_steps", int(np.max(regions["steps"].values))))
    handles = []
    for gait in ("R", "GR", "W"):
        v = np.nan_to_num(np.asarray(regions["viability"].sel(gait=gait).values, float), nan=-1.0)
        if v.max() >= 2.0:
            ax.tricontourf(tri, v, levels=[2.0, 1e9], colors=[GAIT_COLORS[gait]], alpha=0.18)
        steps = np.asarray(regions["steps"].sel(gait=gait).values, dtype=np.float64)
        if steps.max() >= cap > steps.min():
            ax.tricontour(
                tri,
                steps,
                levels=[cap - 0.5],
                colors=[GAIT_COLORS[gait]],
                linestyles=":",
                linewidths=1.2,
            )
        handles.append(Patch(color=GAIT_COLORS[gait], alpha=0.3, label=f"$V^{{{gait}}}(2°)$"))
    if legend:
        from matplotlib.lines import Line2D

        handles.append(Line2D([], [], color="0.3", ls=":", label=f"self-stable ({cap} steps)"))
        ax.legend(handles=handles, loc="lower left", fontsize=7, framealpha=0.8)


def _draw_path(ax, r0, vy0, states, gaits, style="-", numbers=True, alpha=1.0, label=None):
    pts = [(r0, vy0)] + [tuple(s) for s in states if s is not None]
    if len(pts) < 2:
        return
    xy = np.asarray(pts, dtype=np.float64)
    for k in range(1, xy.shape[0]):
        g = gaits[k - 1] or "R"
        ax.annotate(
            "",
            xy=xy[k],
            xytext=xy[k - 1],
            arrowprops=dict(
                arrowstyle="-|>",
                color=GAIT_COLORS[g],
                lw=1.0,
                ls=style,
                alpha=alpha,
                shrinkA=2,
                shrinkB=2,
                mutation_scale=8,
            ),
        )
    cols = ["k"] + [GAIT_COLORS[g or "R"] for g in gaits[: xy.shape[0] - 1]]
    ax.scatter(
        xy[:, 0], xy[:, 1], c=cols, s=14, zorder=5, alpha=alpha, label=label, edgecolors="none"
    )
    if numbers:
        for k in range(xy.shape[0]):
            ax.annotate(
                str(k), xy[k], xytext=(3, 3), textcoords="offset points", fontsize=6, alpha=alpha
            )


def plot_transition_sequence(
    records: Sequence[dict[str, Any]],
    regions: xr.Dataset,
    mesh: xr.Dataset,
    params: Params,
    path: str | Path,
) -> Path:
    """The paper's Fig. Transition: section paths over the shaded V(2 degree) regions.

    One panel per record: the path of the record's method (solid, numbered, the start point is
    step 0; colour = gait of the step that led there) and, for interpolated records, the direct
    replay from the same initial condition (dashed, faint) up to its failure.

    Parameters
    ----------
    records : sequence of dict
        Records of :func:`analyse`.
    regions, mesh : xarray.Dataset
        Regions dataset (``viability``, ``steps`` per gait) and its mesh.
    params : Params
        Model parameters.
    path : str or Path
        Output PNG.

    Returns
    -------
    Path
    """
    from slipgait.data.io import save_figure

    plt = _pyplot()
    n = len(records)
    ncol = 2 if n > 1 else 1
    nrow = int(math.ceil(n / ncol))
    fig, axes = plt.subplots(
        nrow, ncol, figsize=(6.2 * ncol, 5.0 * nrow), squeeze=False, constrained_layout=True
    )
    for ax, rec in zip(axes.ravel(), records, strict=False):
        _regions_background(ax, regions, mesh, params, legend=ax is axes.ravel()[0])
        _disk_frame(ax, params)
        _draw_path(ax, rec["r0"], rec["vy0"], rec["states"], rec["gaits"])
        if rec["method"] == "interpolation":
            _draw_path(
                ax,
                rec["r0"],
                rec["vy0"],
                rec["simulated_states"],
                rec["gaits"],
                style="--",
                numbers=False,
                alpha=0.45,
            )
        fail = rec.get("failure")
        tail = (
            f"direct simulation fails at step {fail['step']} ({fail['outcome']})"
            if fail
            else f"direct simulation completes {rec['completed_steps']} steps"
        )
        ax.set_title(
            f"{rec['name']} ({rec['method']}, {rec['method_steps']} steps)\n{tail}", fontsize=9
        )
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    fig.suptitle(f"Transition sequences on the section S (E = {params.energy:g} J)")
    try:
        return save_figure(fig, path, dpi=130)
    finally:
        plt.close(fig)


def _trajectory_of(rec: dict[str, Any], params: Params, tol: Tolerances, dt: float) -> Trajectory:
    n_ok = max(1, int(rec["completed_steps"]) + (1 if rec.get("failure") else 0))
    n_ok = min(n_ok, sum(1 for g in rec["gaits"] if g is not None))
    return trajectory(
        rec["r0"], rec["vy0"], rec["alphas"][:n_ok], rec["gaits"][:n_ok], params, tol, dt=dt
    )


def plot_transition_timeseries(
    records: Sequence[dict[str, Any]], params: Params, tol: Tolerances, path: str | Path
) -> Path:
    """The paper's Fig. TransitionTimeSeries: centre-of-mass paths in the x-y plane.

    One panel per record, simulated directly (up to the failure, if any): the path coloured by
    chart, the crossings of S as filled circles coloured by the gait of the step that starts
    there, and a vertical line at the crossing where each transition step starts.

    Returns
    -------
    Path
    """
    from slipgait.data.io import save_figure

    plt = _pyplot()
    n = len(records)
    fig, axes = plt.subplots(n, 1, figsize=(13.0, 2.6 * n), squeeze=False, constrained_layout=True)
    chart_style = {
        0: ("0.55", "flight"),
        1: ("k", "single stance"),
        2: ("tab:purple", "double stance"),
    }
    for ax, rec in zip(axes[:, 0], records, strict=True):
        tr = _trajectory_of(rec, params, tol, dt=0.005)
        for c, (col, lab) in chart_style.items():
            y = np.where(tr.chart == c, tr.y, np.nan)
            ax.plot(tr.x, y, color=col, lw=1.2, label=lab)
        sec = tr.section_index
        gaits = rec["gaits"]
        for j, idx in enumerate(sec):
            g = gaits[j] if j < len(gaits) and gaits[j] is not None else None
            ax.plot(tr.x[idx], tr.y[idx], "o", ms=5, color=GAIT_COLORS.get(g, "k"), zorder=5)
        for t in transitions([g for g in gaits[: len(tr.steps)] if g is not None]):
            j = t["step"] - 1
            if j < sec.size:
                ax.axvline(tr.x[sec[j]], color="0.3", lw=0.9, ls="--")
                ax.text(
                    tr.x[sec[j]],
                    np.nanmax(tr.y) + 0.01,
                    f"{t['from']}→{t['to']}",
                    fontsize=7,
                    ha="center",
                    va="bottom",
                )
        fail = rec.get("failure")
        tail = f", fails at step {fail['step']} ({fail['outcome']})" if fail else ""
        ax.set_title(
            f"{rec['name']}: {len(tr.steps) - (1 if fail else 0)} steps simulated{tail}", fontsize=9
        )
        ax.set_ylabel("y [m]")
        ax.set_ylim(np.nanmin(tr.y) - 0.02, np.nanmax(tr.y) + 0.04)
    axes[-1, 0].set_xlabel("x [m]")
    handles = [plt.Line2D([], [], color=c, lw=1.5, label=lab) for c, lab in chart_style.values()]
    handles += [
        plt.Line2D([], [], color=GAIT_COLORS[g], marker="o", ls="", label=f"S, next step {g}")
        for g in ("R", "W", "GR")
    ]
    axes[0, 0].legend(handles=handles, fontsize=7, ncol=6, loc="lower left")
    try:
        return save_figure(fig, path, dpi=120)
    finally:
        plt.close(fig)


def animate_transition(
    rec: dict[str, Any],
    params: Params,
    tol: Tolerances,
    path: str | Path,
    fps: int = 12,
    dpi: int = 80,
) -> Path:
    """Animated GIF of the body and legs through a directly simulated example.

    Real time at ``fps`` frames per second. Stance legs are solid lines from the feet to the
    body, the leg held at the attack angle for the next touchdown is dashed.

    Returns
    -------
    Path
    """
    import matplotlib.animation as animation

    from slipgait.data.io import atomic_path

    plt = _pyplot()
    tr = _trajectory_of(rec, params, tol, dt=1.0 / fps)
    sec = tr.section_index
    step_of = np.searchsorted(sec, np.arange(tr.t.size), side="right") - 1
    step_of = np.clip(step_of, 0, len(rec["alphas"]) - 1)
    alphas = np.radians(np.asarray(rec["alphas"], dtype=np.float64))
    gaits = rec["gaits"]
    # one frame per 1/fps s of simulated time
    frame_times = np.arange(0.0, tr.t[-1], 1.0 / fps)
    frames = np.unique(np.searchsorted(tr.t, frame_times))
    frames = frames[frames < tr.t.size]
    fig, ax = plt.subplots(figsize=(6.4, 2.7), dpi=dpi)
    fig.subplots_adjust(left=0.02, right=0.98, top=0.98, bottom=0.1)
    ax.set_aspect("equal")
    ax.set_ylim(-0.05, 1.25)
    ax.axhline(0.0, color="0.3", lw=1.0)
    (body,) = ax.plot([], [], "o", color="k", ms=9)
    (leg1,) = ax.plot([], [], "-", color="tab:orange", lw=2)
    (leg2,) = ax.plot([], [], "-", color="tab:orange", lw=2)
    (swing,) = ax.plot([], [], "--", color="tab:orange", lw=1.2)
    (trail,) = ax.plot([], [], "-", color="0.6", lw=0.8)
    label = ax.text(0.01, 0.97, "", transform=ax.transAxes, va="top", fontsize=8)
    ax.set_yticks([])

    def draw(i):
        x, y = tr.x[i], tr.y[i]
        ax.set_xlim(x - 1.6, x + 1.6)
        body.set_data([x], [y])
        c = int(tr.chart[i])
        k = int(step_of[i])
        colour = GAIT_COLORS.get(gaits[k], "tab:orange")
        for line in (leg1, leg2, swing):
            line.set_color(colour)
        if c in (1, 2):
            leg1.set_data([tr.foot[i], x], [0.0, y])
        else:
            leg1.set_data([], [])
        if c == 2 and np.isfinite(tr.back_foot[i]):
            leg2.set_data([tr.back_foot[i], x], [0.0, y])
        else:
            leg2.set_data([], [])
        if c in (0, 1):
            a = alphas[k]
            swing.set_data([x, x + params.r0 * np.cos(a)], [y, y - params.r0 * np.sin(a)])
        else:
            swing.set_data([], [])
        lo = max(0, i - 10 * fps)
        trail.set_data(tr.x[lo : i + 1], tr.y[lo : i + 1])
        label.set_text(
            f"{rec['name']}   step {k + 1}: {gaits[k]}, alpha = {rec['alphas'][k]:.2f}°"
            f"   t = {tr.t[i]:.2f} s"
        )
        return body, leg1, leg2, swing, trail, label

    anim = animation.FuncAnimation(fig, draw, frames=frames, blit=False)
    target = Path(path)
    try:
        with atomic_path(target) as tmp:
            # Pillow picks the format from the suffix: write a .gif, then move it onto tmp
            gif = tmp.with_name(tmp.name + ".gif")
            try:
                anim.save(str(gif), writer=animation.PillowWriter(fps=fps), dpi=dpi)
                os.replace(gif, tmp)
            finally:
                gif.unlink(missing_ok=True)
    finally:
        plt.close(fig)
    return target
