"""Dispatch on an integer chart id to the chart modules' right-hand sides and guards.

The integrator takes a chart id rather than functions as arguments because
numba caches kernels that dispatch on integers, not kernels that take other
kernels as arguments.
"""

from numba import njit

from . import double_stance, flight, single_stance
from .outcomes import CHART_DOUBLE_STANCE, CHART_SINGLE_STANCE

#: Length of the guard buffers: the most guards any chart has.
MAX_GUARDS = max(single_stance.N_GUARDS, double_stance.N_GUARDS, flight.N_GUARDS)


@njit(cache=True)
def chart_rhs(chart, u, p, out):
    """Right-hand side of chart ``chart`` (one of the ``CHART_*`` ids) into ``out``."""
    if chart == CHART_SINGLE_STANCE:
        single_stance.rhs(u, p, out)
    elif chart == CHART_DOUBLE_STANCE:
        double_stance.rhs(u, p, out)
    else:
        flight.rhs(u, p, out)


@njit(cache=True)
def chart_guards(chart, u, p, out):
    """Guards of chart ``chart`` evaluated at ``u`` into ``out``."""
    if chart == CHART_SINGLE_STANCE:
        single_stance.guards(u, p, out)
    elif chart == CHART_DOUBLE_STANCE:
        double_stance.guards(u, p, out)
    else:
        flight.guards(u, p, out)


@njit(cache=True)
def chart_guard_rates(chart, u, f, p, out):
    """Time derivatives of the guards of ``chart`` at ``u`` (``f = rhs(u)``) into ``out``."""
    if chart == CHART_SINGLE_STANCE:
        single_stance.guard_rates(u, f, p, out)
    elif chart == CHART_DOUBLE_STANCE:
        double_stance.guard_rates(u, f, p, out)
    else:
        flight.guard_rates(u, f, p, out)


@njit(cache=True)
def chart_event_allowed(chart, index, u, p):
    """Extra condition under which guard ``index`` of ``chart`` may fire at ``u``."""
    if chart == CHART_SINGLE_STANCE:
        return single_stance.event_allowed(index, u, p)
    if chart == CHART_DOUBLE_STANCE:
        return double_stance.event_allowed(index, u, p)
    return flight.event_allowed(index, u, p)


@njit(cache=True)
def chart_directions(chart):
    """Firing direction of each guard of ``chart`` (+1 upwards, -1 downwards)."""
    if chart == CHART_SINGLE_STANCE:
        return single_stance.DIRECTIONS
    if chart == CHART_DOUBLE_STANCE:
        return double_stance.DIRECTIONS
    return flight.DIRECTIONS
