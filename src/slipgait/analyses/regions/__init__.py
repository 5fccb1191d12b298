"""Region analyses of the paper's Results: finite stability, viability, one step to the stable set
and transition regions.

Modules: :mod:`~slipgait.analyses.regions.finite_stability`,
:mod:`~slipgait.analyses.regions.stable_step`, :mod:`~slipgait.analyses.regions.transitions`
and :mod:`~slipgait.analyses.regions.compute` (the dataset). The one-step results are read
through :class:`slipgait.analyses.table.OneStepTable`, the windows through
:mod:`slipgait.analyses.windows`.

Every quantity is computed per gait (R, W, GR) and per mesh vertex of the section S, from the
one-step maps tabulated on the mesh (``maps``, dims ``alpha`` x ``point``) and, where the paper's
interpolation would only approximate it, by direct simulation with the public API.

Definitions (the exact choices; the book repeats them)
------------------------------------------------------
Finite stability, ``steps`` (gait, point)
    For every angle alpha of the maps' grid, the number of consecutive successful steps of the
    gait under the constant angle alpha, counted by *direct simulation*
    (:func:`slipgait.constant_alpha_steps`) and capped at ``max_steps``; ``steps`` is the largest
    count over the grid. A point has ``steps = n`` iff it is in the paper's E_n (n >= 1); E_0
    (``steps = 0``) are the points where every angle fails the first step; ``steps = max_steps``
    is this package's stand-in for E_inf. Pairs (alpha, point) whose tabulated first step failed
    are not re-simulated (their count is 0); points already at the cap are not re-simulated at
    further angles (the maximum cannot grow).
Finite stability by interpolation, ``steps_interp`` (gait, point)
    The same maximum, but the steps after the first are taken with the paper's linear
    interpolation of the tabulated one-step map inside the mesh triangles
    (:func:`slipgait.analyses.interpolation.iterate_constant_alpha`): a point whose triangle has a
    vertex
    that failed at that angle fails (conservative rule). The agreement with ``steps`` is stored in
    the attributes of ``steps_interp`` (fraction of points equal, within one step, mean signed
    difference, per gait).
Viability, ``viability`` (gait, point) [degree]
    The longest run of *consecutive* grid angles whose one-step map succeeds; its width is
    ``alpha_last - alpha_first`` of the run, i.e. (n - 1) * d_alpha for a run of n grid points
    on a uniform grid (the length of the real interval known to be viable, the paper's
    ||I_alpha||). A single successful angle has width 0; points with no successful angle have
    NaN width and window ends. Ties: the run with the smallest angles. ``viability_alpha_min``
    and ``viability_alpha_max`` are the run's end angles [degree]. V(d) is ``viability >= d``.
One step to the stable set, ``alpha_to_stable`` (gait, point) [degree]
    An angle alpha with a successful step whose image has |vy| < ``STABLE_VY_TOL`` = 1e-3 m/s
    (:mod:`slipgait.analyses.terms`; the paper's neighbourhood of E_inf). Candidates are grid
    angles with |vy'| < tol and brackets of two consecutive successful grid angles where vy'
    changes sign. Choice: the candidate in the longest viable run; ties by the largest distance
    to that run's ends (the most robust angle). The chosen bracket is refined by vectorised
    Illinois regula falsi in alpha with :func:`slipgait.step_arrays` to |vy'| <= 1e-9 m/s or a
    bracket below 1e-10 degree (at most 60 iterations). If the refinement leaves the successful
    set (a failing angle inside the bracket) the better bracket end is kept when it satisfies
    the tolerance. NaN where no candidate satisfies |vy'| < tol. ``vy_after_stable_step``
    [m/s] is the image's vy.
Transitions, ``transition_alpha`` (pair, point) [degree]
    For a pair i -> j, a start point x must be in E_n^i with n >= ``TRANSITION_MIN_STEPS`` = 1
    (``steps`` of gait i >= 1: gait i can be walked/run at x). The *transition step* is one step
    of the objective gait j taken from x, y = J_alpha(x), at a grid angle alpha (the first step
    of the new gait is the transition). It counts if it succeeds and the landing point y is in
    V^j(2 degree): the viability of gait j, linearly interpolated on the mesh triangles at y
    (vertices with no successful angle enter with width 0), is >= ``VIABILITY_THRESHOLD`` = 2
    degree. Among the valid angles the one with the largest landing viability is reported (ties:
    the smallest angle); NaN where there is none. A sample of reported transitions is checked by
    direct simulation of the landing point's viability; the fraction confirmed is stored in the
    attributes of ``transition_alpha``.
"""

from __future__ import annotations

from slipgait.analyses.regions.compute import compute_regions
from slipgait.analyses.regions.finite_stability import max_consecutive_steps_direct
from slipgait.analyses.regions.stable_step import (
    one_step_to_stable,
    refine_stable_alpha,
    select_stable_brackets,
)
from slipgait.analyses.regions.transitions import TRANSITION_MIN_STEPS, transition_angles
from slipgait.analyses.table import gait_tables
from slipgait.analyses.windows import viability_windows

__all__ = [
    "TRANSITION_MIN_STEPS",
    "compute_regions",
    "gait_tables",
    "max_consecutive_steps_direct",
    "one_step_to_stable",
    "refine_stable_alpha",
    "select_stable_brackets",
    "transition_angles",
    "viability_windows",
]
