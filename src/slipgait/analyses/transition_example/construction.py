"""A constructed 26-step example with three transitions, built by direct simulation.

Beam search over states. Each step takes an angle on a 0.1-degree grid whose grid margin is at
least ``min_margin`` and which lies in the central half of its window. Children are ranked
twice, to keep both kinds of candidates: by the smallest margin so far plus the window width
of the current gait at the landing point, and by the smallest margin so far minus the number
of steps to a point where the next gait of the chain has a window of at least 2 * min_margin
(:class:`~.field.LookaheadField`). Transition times are free within block-length limits. The
plan with the largest smallest margin is kept; the caller re-simulates it step by step and
refines its windows.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from slipgait.analyses.search import beam_search
from slipgait.analyses.transition_example.field import LookaheadField, expand_grid
from slipgait.analyses.transition_example.sequence import ALPHA_RANGE, allowed_chains, gait_labels
from slipgait.analyses.windows import grid_windows
from slipgait.params import Params, Tolerances
from slipgait.vocabulary import Gait

__all__ = ["ConstructedExample", "construct_example"]

_N_BLOCKS = 4  # gait blocks of an example with three transitions
_MARGIN_CAP = 3.0  # margins above this many min_margin do not rank higher [-]
_WIDTH_WEIGHT, _WIDTH_CAP = 0.3, 6.0  # weight [-] and cap [degree] of the window-width score
_DISTANCE_WEIGHT = 2.0  # [degree per step] of the distance-to-transition score
_DEDUP_CELL = 0.005  # de-duplication cell, a fraction of L (and of L * omega for vy) [-]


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


@dataclass(frozen=True)
class _Beam:
    """Settings of one beam search (see :func:`construct_example`)."""

    n_steps: int
    min_margin: float
    min_blocks: Sequence[int]
    max_blocks: Sequence[int]
    width: int
    every: int


@dataclass
class _Node:
    x: NDArray
    gaits: list[str]
    alphas: list[float]
    margins: list[float]
    min_margin: float
    stage: int
    block: int
    root: tuple[float, float]


def _default_chains() -> list[tuple[str, ...]]:
    """The paper's chains of three transitions, those ending in running first."""
    all_chains = allowed_chains(_N_BLOCKS - 1)
    last_r = [c for c in all_chains if c[-1] == Gait.R.name]
    return last_r + [c for c in all_chains if c[-1] != Gait.R.name]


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
        Chains of four blocks to try in order (default: :func:`~.sequence.allowed_chains`,
        those that end in running first, then the rest); the first that completes is returned.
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
    chains = [tuple(gait_labels(c)) for c in (_default_chains() if chains is None else chains)]
    for c in chains:
        if len(c) != _N_BLOCKS:
            raise ValueError(f"a chain of three transitions has four gaits, got {c!r}")
    fld = LookaheadField(params, tol, field_vertices, field_d_alpha)
    grid = np.round(np.arange(ALPHA_RANGE[0], ALPHA_RANGE[1] + 1e-9, grid_step), 6)
    spec = _Beam(n_steps, min_margin, min_blocks, max_blocks, beam_width, candidate_every)
    tried: list[dict[str, Any]] = []
    for chain in chains:
        best, died = _beam(chain, fld, grid, params, tol, spec)
        tried.append({"chain": list(chain), "completed": best is not None, "died_at_step": died})
        if best is not None:
            return ConstructedExample(
                chain=chain,
                r0=float(best.root[0]),
                vy0=float(best.root[1]),
                alphas=[float(a) for a in best.alphas],
                gaits=list(best.gaits),
                grid_margins=[float(m) for m in best.margins],
                tried=tried,
            )
    return None


def _moves(nodes: list[_Node], gait: str, chain, k: int, spec: _Beam) -> list[tuple]:
    """(node, stage, block length) of every node that may take step k + 1 with ``gait``."""
    left = spec.n_steps - k
    last = _N_BLOCKS - 1
    sel: list[tuple[_Node, int, int]] = []
    for nd in nodes:
        if k == 0:
            if gait == chain[0]:
                sel.append((nd, 0, 1))
            continue
        st, blk = nd.stage, nd.block
        limit = spec.max_blocks[1] if chain[st] == Gait.GR.name else spec.max_blocks[st]
        if gait == chain[st] and blk < limit and left > sum(spec.min_blocks[st + 1 :]):
            sel.append((nd, st, blk + 1))
        if (
            st < last
            and gait == chain[st + 1]
            and blk >= spec.min_blocks[st]
            and left >= sum(spec.min_blocks[st + 1 :])
        ):
            sel.append((nd, st + 1, 1))
    return sel


def _step_children(sel, gait: str, grid: NDArray, params, tol, spec: _Beam) -> list[_Node]:
    """Children of the moves ``sel`` at every candidate grid angle well inside its window."""
    xs = np.array([nd.x for nd, _, _ in sel])
    ok, r2, v2 = expand_grid(gait, xs[:, 0], xs[:, 1], grid, params, tol)
    w, mg = grid_windows(ok, grid[1] - grid[0])
    good = (mg >= spec.min_margin) & (mg >= 0.25 * w)
    good[:, np.arange(grid.size) % spec.every != 0] = False
    children = []
    for i, j in zip(*np.nonzero(good), strict=True):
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
                nd.root,
            )
        )
    return children


def _scores(children: list[_Node], chain, fld: LookaheadField, min_margin: float):
    """The two rankings of the children: stay in the block, or go to the next one."""
    xs = np.array([c.x for c in children])
    base = np.array([min(c.min_margin, _MARGIN_CAP * min_margin) for c in children])
    widths = {g: fld.width(g, xs[:, 0], xs[:, 1]) for g in dict.fromkeys(chain)}
    stay = base + _WIDTH_WEIGHT * np.minimum(
        np.array([widths[c.gaits[-1]][i] for i, c in enumerate(children)]), _WIDTH_CAP
    )
    last = _N_BLOCKS - 1
    dist = {
        s: fld.distance(chain[s], chain[s + 1], min_margin, xs[:, 0], xs[:, 1]) for s in range(last)
    }
    go = np.array(
        [
            base[i] - _DISTANCE_WEIGHT * dist[c.stage][i] if c.stage < last else -np.inf
            for i, c in enumerate(children)
        ]
    )
    return stay, go


def _prune(children: list[_Node], scores, params: Params, width: int) -> list[_Node]:
    """The best ``width // 2`` children per stage and ranking, one per de-duplication cell."""
    keep: list[int] = []
    seen: set = set()
    for score in scores:
        per: dict[int, int] = {}
        for o in np.argsort(-score, kind="stable"):
            if not np.isfinite(score[o]):
                break
            c = children[o]
            key = (
                round(float(c.x[0]) / (params.L * _DEDUP_CELL)),
                round(float(c.x[1]) / (params.L * params.omega * _DEDUP_CELL)),
                c.stage,
                c.gaits[-1],
            )
            if key in seen or per.get(c.stage, 0) >= width // 2:
                continue
            seen.add(key)
            per[c.stage] = per.get(c.stage, 0) + 1
            keep.append(int(o))
    return [children[o] for o in keep]


def _beam(chain, fld: LookaheadField, grid, params, tol, spec: _Beam):
    """One chain's beam search; returns (best node, n_steps) or (None, step at which it died)."""
    order = np.argsort(-fld.widest(chain[0]), kind="stable")[: spec.width]
    start = [
        _Node(
            np.array([fld.r[i], fld.vy[i]]),
            [],
            [],
            [],
            np.inf,
            0,
            0,
            (float(fld.r[i]), float(fld.vy[i])),
        )
        for i in order
    ]

    def expand(nodes: list[_Node], depth: int) -> list[_Node]:
        # depth is the number of the step taken (1-based)
        children: list[_Node] = []
        for gait in dict.fromkeys(chain):
            sel = _moves(nodes, gait, chain, depth - 1, spec)
            if sel:
                children += _step_children(sel, gait, grid, params, tol, spec)
        return children

    def select(children: list[_Node], depth: int) -> list[_Node]:
        return _prune(children, _scores(children, chain, fld, spec.min_margin), params, spec.width)

    result = beam_search(start, expand, select, spec.n_steps)
    if result.reason == "empty":
        return None, result.depth
    final = [nd for nd in result.frontier if nd.stage == _N_BLOCKS - 1]
    if not final:
        return None, spec.n_steps
    return max(final, key=lambda c: (c.min_margin, -sum(c.alphas))), spec.n_steps
