"""Gait-transition planner: angle sequences that bring the SLIP into a fixed point of a gait.

Modules: :mod:`~slipgait.analyses.planner.targets` (the target set),
:mod:`~slipgait.analyses.planner.cells` (steps to go on a grid of the disk),
:mod:`~slipgait.analyses.planner.beam` (the :class:`Planner` and its beam search),
:mod:`~slipgait.analyses.planner.results` (plans),
:mod:`~slipgait.analyses.planner.monte_carlo` (noise and feedback) and
:mod:`~slipgait.analyses.planner.example` (the paper's four transitions, as the book shows
them; the workflow's rule ``planner``). The one-step results are
:class:`~slipgait.analyses.table.OneStepTable` s, the windows and margins come from
:mod:`slipgait.analyses.windows`, the steps-to-go field and the beam driver from
:mod:`slipgait.analyses.search`.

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

from slipgait.analyses.planner.beam import Planner, plan_transition
from slipgait.analyses.planner.constants import GOAL_VY_TOL, WINDOW_TOL
from slipgait.analyses.planner.results import MonteCarloResult, Plan, PlannedStep
from slipgait.analyses.planner.targets import TargetSet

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
