"""The one search module: a steps-to-go field by backward induction, and a beam search.

Steps to go
    On a finite set of states (grid cells, mesh vertices) with one-step edges ``s -> t`` (a step
    from state s lands nearest to state t), the number of steps still needed to reach a goal set
    is the fixed point of ``level[s] = min(level[s], 1 + min_{s -> t} level[t])`` started from
    ``level0`` (0 or 1 on the goal set, inf elsewhere) (:func:`steps_to_go`). Dense images, one
    index array per gait of shape (n_alpha, n_state) with -1 for "no edge", become edges with
    :func:`image_edges`.
Angle to the stable set
    :func:`angle_to_vy_zero`: the angle of attack in a bracket at which one step lands on vy = 0
    (Brent's method on single steps), shared by the fixed-point continuation and the planner.
Beam search
    :func:`beam_search` grows a frontier depth by depth: ``expand`` makes the children of the
    frontier, ``select`` keeps a few of them; ``stop`` ends the search early. The caller's nodes,
    ranking and goals are its own; two ranking helpers are shared: :func:`first_unique` (the
    best-ranked states, one per key, e.g. per cell of the disk) and :func:`farthest_point_fill`
    (farthest-point sampling of the rest, for exploration).
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import brentq

from slipgait.maps import step
from slipgait.params import Params, Tolerances

__all__ = [
    "BeamResult",
    "VyZero",
    "angle_to_vy_zero",
    "beam_search",
    "farthest_point_fill",
    "first_unique",
    "image_edges",
    "steps_to_go",
]


def image_edges(images: Sequence[ArrayLike]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Edges ``(source, target)`` of dense one-step images.

    Parameters
    ----------
    images : sequence of array_like of int
        One array per gait (or any family of steps), shape (n_alpha, n_state): the index of the
        state a step from state ``s`` at angle ``a`` lands on, -1 for none.

    Returns
    -------
    source, target : numpy.ndarray
        int64 state indices of every edge.
    """
    src, dst = [], []
    for img in images:
        img = np.asarray(img, dtype=np.int64)
        a, s = np.nonzero(img >= 0)
        src.append(s)
        dst.append(img[a, s])
    if not src:
        return np.empty(0, dtype=np.int64), np.empty(0, dtype=np.int64)
    return np.concatenate(src), np.concatenate(dst)


def steps_to_go(
    level0: ArrayLike, source: ArrayLike, target: ArrayLike, max_iter: int
) -> NDArray[np.float64]:
    """Steps to go [-] by backward induction over one-step edges.

    Iterates ``level[s] <- min(level[s], 1 + min over edges s -> t of level[t])`` (all states at
    once, from the previous iterate) at most ``max_iter`` times, stopping when nothing changes.

    Parameters
    ----------
    level0 : array_like
        Initial levels, shape (n_state,): e.g. 0 or 1 on the goal set, inf elsewhere.
    source, target : array_like of int
        Edges (:func:`image_edges`).
    max_iter : int
        Most iterations, i.e. the largest number of steps added to ``level0`` [-].

    Returns
    -------
    numpy.ndarray
        float64 levels, shape (n_state,); inf where the goal is not reached.
    """
    level = np.array(level0, dtype=np.float64)
    src = np.asarray(source, dtype=np.int64)
    dst = np.asarray(target, dtype=np.int64)
    for _ in range(int(max_iter)):
        best = np.full(level.size, np.inf)
        np.minimum.at(best, src, level[dst])
        new = np.minimum(level, 1.0 + best)
        if np.array_equal(new, level):
            break
        level = new
    return level


# --------------------------------------------------------------------------------------------
# beam search


@dataclass(frozen=True)
class BeamResult:
    """End of a :func:`beam_search`.

    Attributes
    ----------
    frontier : list
        The last frontier (after ``select``), or the children on which ``stop`` held.
    depth : int
        The depth at which the search ended [-].
    reason : str
        ``"stopped"`` (``stop`` held), ``"empty"`` (no children at ``depth``) or ``"depth"``
        (``max_depth`` reached).
    """

    frontier: list
    depth: int
    reason: str


def beam_search(
    start: Sequence[Any],
    expand: Callable[[list, int], list],
    select: Callable[[list, int], list],
    max_depth: int,
    stop: Callable[[int, list], bool] | None = None,
) -> BeamResult:
    """Grow a beam depth by depth.

    At each depth 1..``max_depth``: ``children = expand(frontier, depth)``; the search ends if
    ``stop(depth, children)`` holds or there are no children; else
    ``frontier = select(children, depth)``.

    Parameters
    ----------
    start : sequence
        The initial frontier (the caller's nodes).
    expand : callable
        ``(frontier, depth) -> children``.
    select : callable
        ``(children, depth) -> frontier`` (the beam).
    max_depth : int
        Most depths [-].
    stop : callable, optional
        ``(depth, children) -> bool``, checked after every expansion.

    Returns
    -------
    BeamResult
    """
    frontier = list(start)
    for depth in range(1, int(max_depth) + 1):
        children = expand(frontier, depth)
        if stop is not None and stop(depth, children):
            return BeamResult(list(children), depth, "stopped")
        if not children:
            return BeamResult([], depth, "empty")
        frontier = select(children, depth)
    return BeamResult(frontier, int(max_depth), "depth")


def first_unique(order: ArrayLike, keys: Sequence[Hashable], limit: int) -> list[int]:
    """The first ``limit`` indices of ``order`` whose key has not been taken yet.

    Parameters
    ----------
    order : array_like of int
        Candidate indices, best first.
    keys : sequence of hashable
        Key of every candidate (e.g. its cell of the disk); one candidate per key is kept.
    limit : int
        Most indices returned.
    """
    seen: set = set()
    out: list[int] = []
    for i in order:
        key = keys[int(i)]
        if key in seen:
            continue
        seen.add(key)
        out.append(int(i))
        if len(out) >= limit:
            break
    return out


def farthest_point_fill(
    points: ArrayLike, chosen: list[int], limit: int, min_distance: float
) -> list[int]:
    """Add points farthest from those chosen (farthest-point sampling) up to ``limit``.

    Parameters
    ----------
    points : array_like
        Coordinates, shape (n, d) (e.g. hat coordinates over L) [any unit].
    chosen : list of int
        Indices already chosen (non-empty); extended in place and returned.
    limit : int
        Most indices in total.
    min_distance : float
        A point closer than this to every chosen one ends the sampling [unit of ``points``].
    """
    pts = np.asarray(points, dtype=np.float64)
    d = np.min(np.linalg.norm(pts[:, None, :] - pts[None, chosen, :], axis=2), axis=1)
    while len(chosen) < min(limit, pts.shape[0]):
        i = int(np.argmax(d))
        if d[i] <= min_distance:
            break
        chosen.append(i)
        d = np.minimum(d, np.linalg.norm(pts - pts[i], axis=1))
    return chosen


#: Brent's tolerances of :func:`angle_to_vy_zero`: absolute [degree] and relative.
ANGLE_XTOL = 1e-13
ANGLE_RTOL = 4.0 * np.finfo(float).eps


class _StepFailed(Exception):
    """A step inside the bracket failed: there is no continuous vy' to solve."""


@dataclass(frozen=True)
class VyZero:
    """Where a step lands on vy' = 0: the angle and vy' at the bracket's two ends."""

    alpha: float  # [degree]
    vy_lo: float  # vy' of the step at alpha_lo [m/s]
    vy_hi: float  # vy' of the step at alpha_hi [m/s]


def angle_to_vy_zero(
    gait: str,
    r: float,
    vy: float,
    alpha_lo: float,
    alpha_hi: float,
    params: Params,
    tol: Tolerances,
) -> VyZero | None:
    """Angle in [alpha_lo, alpha_hi] whose step from (r, vy) lands on vy' = 0.

    Brent's method (xtol :data:`ANGLE_XTOL` degree, rtol :data:`ANGLE_RTOL`) on single steps;
    the two ends must give a sign change of vy' (or one of them a zero).

    Parameters
    ----------
    gait : {"R", "W", "GR"}
        Gait of the step.
    r, vy : float
        Start point on the section [m], [m/s].
    alpha_lo, alpha_hi : float
        Bracket of the angle of attack [degree].
    params : Params
        Model parameters.
    tol : Tolerances
        Integrator tolerances.

    Returns
    -------
    VyZero or None
        The angle [degree] and vy' at the bracket's ends [m/s]; None without a sign change or
        if a step in the bracket fails.
    """

    def vy_image(alpha: float) -> float:
        res = step(gait, r, vy, alpha, params, tol)
        if not res.ok:
            raise _StepFailed
        return res.vy

    try:
        f_lo, f_hi = vy_image(alpha_lo), vy_image(alpha_hi)
        if f_lo == 0.0:
            alpha = float(alpha_lo)
        elif f_hi == 0.0:
            alpha = float(alpha_hi)
        elif np.sign(f_lo) == np.sign(f_hi):
            return None
        else:
            alpha = float(brentq(vy_image, alpha_lo, alpha_hi, xtol=ANGLE_XTOL, rtol=ANGLE_RTOL))
    except _StepFailed:
        return None
    return VyZero(alpha, f_lo, f_hi)
