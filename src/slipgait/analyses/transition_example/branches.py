"""Branching over gait assignments: every gait that succeeds spawns a child.

All gait assignments of an angle sequence are explored at once: from every branch, each of R,
W, GR that succeeds spawns a child, and branches with more than ``max_transitions``
transitions are dropped (R and the one D label are the only options at a point, so a branch
has at most two children). The *depth* of a start point is the largest number of steps any of
its branches takes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from slipgait.analyses.transition_example.steps import StepFn
from slipgait.vocabulary import GAITS, Gait

_NO_STEP = 0  # the gait code of "no step taken yet" (the kernels' 'no gait' label)

__all__ = [
    "Branches",
    "advance",
    "completed",
    "concat_branches",
    "deepest_branch",
    "direct_branches",
    "gait_names",
]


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
        Gait codes (:class:`slipgait.vocabulary.Gait` values) of the steps taken, int8
        (n_branch, n_steps_taken).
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


def gait_names(codes: Sequence[int] | NDArray) -> list[str]:
    """Gait names of a row of gait codes (``[1, 3] -> ["R", "GR"]``)."""
    return [Gait(int(c)).name for c in codes]


def _children(branches: Branches, step_fn: StepFn, k, alpha_b, max_transitions, gaits) -> list:
    """(branch indices, gait code, r', vy', transitions) of every successful gait."""
    n = branches.size
    n_taken = branches.gaits.shape[1]
    last = branches.gaits[:, -1] if n_taken else np.full(n, _NO_STEP, dtype=np.int8)
    parts: list[tuple] = []
    for gait in gaits:
        code = Gait.parse(gait).code
        # the first step is not a transition
        nt = branches.n_transitions + ((last != _NO_STEP) & (last != code)).astype(np.int16)
        cand = np.flatnonzero(nt <= max_transitions) if max_transitions is not None else None
        if cand is None:
            cand = np.arange(n)
        if cand.size == 0:
            continue
        ok, r2, v2 = step_fn(code, branches.r[cand], branches.vy[cand], k, alpha_b[cand])
        sel = cand[ok]
        if sel.size:
            parts.append((sel, code, r2[ok], v2[ok], nt[sel]))
    return parts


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
    parts = _children(branches, step_fn, k, alpha_b, max_transitions, gaits)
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
        :func:`~.steps.direct_step_fn` or :func:`~.steps.interpolated_step_fn`.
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


def completed(b: Branches, n_steps: int, n_transitions: int | None) -> NDArray:
    """Branches that took all ``n_steps`` steps with exactly ``n_transitions`` (None: any)."""
    if b.gaits.shape[1] < n_steps:
        return np.zeros(0, dtype=np.int64)
    if n_transitions is None:
        return np.arange(b.size)
    return np.flatnonzero(b.n_transitions == n_transitions)


def concat_branches(a: Branches, b: Branches) -> Branches:
    """The branches of ``a`` followed by those of ``b`` (depths of ``a``)."""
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
    return gait_names(best.gaits[0]), np.asarray(best.states[0])
