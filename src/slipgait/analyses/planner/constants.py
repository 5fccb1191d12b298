"""Tolerances of the planner."""

from __future__ import annotations

from slipgait.analyses.terms import STABLE_VY_TOL

__all__ = ["GOAL_VY_TOL", "MERGE_CELL", "WINDOW_TOL"]

#: Half-width of the goal band around vy = 0 [m/s]: the stable set of
#: :mod:`slipgait.analyses.terms` (the paper's neighbourhood of E_inf).
GOAL_VY_TOL = STABLE_VY_TOL
#: Bisection tolerance of the ends of a viable window [degree].
WINDOW_TOL = 1e-4
#: States closer than this fraction of L are merged in the beam [-].
MERGE_CELL = 0.02
