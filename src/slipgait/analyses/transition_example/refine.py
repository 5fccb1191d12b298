"""The search for initial conditions that complete a sequence, and the solution reported.

Search
    A sequence is *completed* by a branch that takes every step and has exactly
    ``n_transitions`` transitions. :func:`refine_search` samples initial conditions uniformly
    on the disk, then repeatedly resamples Gaussian clouds around the deepest ones with a
    shrinking width.
Chosen interpolated solution
    Among the completing branches: the most frequent gait assignment, then the initial
    condition closest to the medoid of the initial conditions with that assignment (hat
    coordinates). The choice does not look at direct simulation, so its replay is a fair test
    of the method.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from slipgait.analyses.transition_example.branches import (
    Branches,
    completed,
    concat_branches,
    direct_branches,
    gait_names,
)
from slipgait.analyses.transition_example.steps import StepFn
from slipgait.params import Params

__all__ = ["SearchResult", "choose_solution", "medoid", "refine_search"]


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


@dataclass
class _Tried:
    """Initial conditions tried so far, level by level, and the completions found."""

    rh: list[NDArray] = field(default_factory=list)
    vh: list[NDArray] = field(default_factory=list)
    depth: list[NDArray] = field(default_factory=list)
    level: list[NDArray] = field(default_factory=list)
    found: list[Branches] = field(default_factory=list)
    n_found: int = 0
    offset: int = 0

    def add(self, rh: NDArray, vh: NDArray, b: Branches, done: NDArray, level: int) -> None:
        if done.size:
            c = b.select(done)
            c.start = c.start + self.offset  # index into every point tried
            self.found.append(c)
            self.n_found += done.size
        self.rh.append(rh)
        self.vh.append(vh)
        self.depth.append(b.depth)
        self.level.append(np.full(rh.size, level, dtype=np.int16))
        self.offset += rh.size

    def result(self, params: Params, n_steps: int) -> SearchResult:
        r0, vy0 = params.from_hat(np.concatenate(self.rh), np.concatenate(self.vh))
        comp = self.found[0] if self.found else _no_completions(n_steps)
        for c in self.found[1:]:
            comp = concat_branches(comp, c)
        return SearchResult(
            r0=np.asarray(r0),
            vy0=np.asarray(vy0),
            depth=np.concatenate(self.depth),
            level=np.concatenate(self.level),
            completions=comp,
            n_steps=n_steps,
        )


def _resample(rng, rh_all, vh_all, depth_all, keep, per_seed, width, L):  # noqa: N803
    """Gaussian clouds of width ``width`` [m, hat] around the ``keep`` deepest points."""
    order = np.lexsort((np.arange(depth_all.size), -depth_all.astype(np.int64)))[:keep]
    prh = np.repeat(rh_all[order], per_seed) + width * rng.standard_normal(order.size * per_seed)
    pvh = np.repeat(vh_all[order], per_seed) + width * rng.standard_normal(order.size * per_seed)
    inside = prh**2 + pvh**2 <= L**2
    return prh[inside], pvh[inside]


def _no_completions(n_steps: int) -> Branches:
    comp = Branches.start_at(np.zeros(0), np.zeros(0), record=True)
    comp.gaits = np.zeros((0, n_steps), dtype=np.int8)
    comp.states = np.zeros((0, n_steps, 2))
    return comp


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
        :func:`~.steps.interpolated_step_fn` (the paper's method) or
        :func:`~.steps.direct_step_fn`.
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
    tried = _Tried()
    for level in range(levels):
        r, vy = params.from_hat(cand_rh, cand_vh)
        b = direct_branches(alphas_deg, r, vy, step_fn, n_transitions, record=True)
        done = completed(b, n_steps, n_transitions if exact else None)
        tried.add(cand_rh, cand_vh, b, done, level)
        if tried.n_found >= enough or level == levels - 1:
            break
        cand_rh, cand_vh = _resample(
            rng,
            np.concatenate(tried.rh),
            np.concatenate(tried.vh),
            np.concatenate(tried.depth),
            keep,
            per_seed,
            sigma / shrink**level,
            L,
        )
    return tried.result(params, n_steps)


def medoid(points: NDArray, limit: int = 3000) -> int:
    """Index of the point with the smallest summed distance to the others.

    Parameters
    ----------
    points : numpy.ndarray
        Points, shape (n, 2) [any unit; hat coordinates here].
    limit : int
        Above this many points, an evenly spaced subset of ``limit`` is searched [-].

    Returns
    -------
    int
        Row of ``points``.
    """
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
    keys = [" ".join(gait_names(row)) for row in comp.gaits]
    counts = Counter(keys)
    best_key = sorted(counts.items(), key=lambda kv: (-kv[1], kv[0]))[0][0]
    members = np.flatnonzero(np.asarray(keys) == best_key)
    starts = comp.start[members]
    rh, vh = params.to_hat(result.r0[starts], result.vy0[starts])
    pick = members[medoid(np.stack([rh, vh], 1))]
    gaits = gait_names(comp.gaits[pick])
    named = {key: int(n) for key, n in sorted(counts.items(), key=lambda kv: (-kv[1], kv[0]))}
    return int(pick), gaits, np.asarray(comp.states[pick]), named
