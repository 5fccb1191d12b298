"""Event location on the dense output: which active guard fires first in a step, and when.

A guard fires when it crosses zero in its stated direction. Within an accepted
step the crossing is found on the method's dense output: directly when the
guard changes sign between the ends of the step, and, under the default event
rule (``EVENTS_DENSE``), also when it does not but its rate shows an excursion
(towards zero at the start, away at the end), in which case the extremum is
located first and, if it lies past zero, the crossing before it. Under
``EVENTS_STEP_ENDS`` (``step_ends`` true) only sign changes between step ends
count, as in MATLAB's ode45 and SciPy's solve_ivp: a guard that crosses zero
and comes back within one step goes unseen. Roots are found with Brent's
method (:mod:`slipgait.core.roots`) to :data:`EVENT_TIME_TOL` in time.
"""

import numpy as np
from numba import njit

from .charts import chart_event_allowed, chart_guard_rates, chart_guards, chart_rhs
from .dense import dense_eval
from .dop853 import N_STATE
from .methods import method_dense_coefficients
from .roots import (
    BRENT_MAX_ITER,
    ROOT_CONVERGED,
    ROOT_EXACT,
    ROOT_MAX_ITER,
    brent_next,
    brent_start,
)

#: Accuracy of a located event [s] (as a fraction of the step: EVENT_TIME_TOL / h).
EVENT_TIME_TOL = 1e-15

#: What :func:`guard_on_dense` evaluates: the guard, or its time derivative.
GUARD_VALUE = 0
GUARD_RATE = 1

#: Rows of the guard buffer passed to :func:`earliest_event`: the guards and their time
#: derivatives at the start and the end of the step, and a scratch row.
G_OLD = 0
G_NEW = 1
RATE_OLD = 2
RATE_NEW = 3
G_TMP = 4
N_GUARD_ROWS = 5

#: Step fraction returned by :func:`crossing_in_step` when the guard does not fire.
NO_CROSSING = -1.0


@njit(cache=True)
def fraction_tolerance(h):
    """Root-finding tolerance in step fractions for a step of ``h`` [s]."""
    return EVENT_TIME_TOL / h if h > 0.0 else EVENT_TIME_TOL


@njit(cache=True)
def guard_on_dense(chart, index, what, theta, y_old, F, p, ytmp, gtmp):
    """Guard ``index`` (``what = GUARD_VALUE``) or its rate (``GUARD_RATE``) at a step fraction."""
    dense_eval(theta, y_old, F, ytmp)
    if what == GUARD_RATE:
        f = np.empty(N_STATE)
        chart_rhs(chart, ytmp, p, f)
        chart_guard_rates(chart, ytmp, f, p, gtmp)
    else:
        chart_guards(chart, ytmp, p, gtmp)
    return gtmp[index]


@njit(cache=True)
def locate_on_dense(chart, index, what, lo, hi, g_lo, g_hi, y_old, F, p, ytmp, gtmp, xtol):
    """Zero of guard ``index`` (or of its rate) on the dense output; returns (status, fraction).

    ``g_lo`` and ``g_hi`` are the values at the step fractions ``lo`` and
    ``hi``, of opposite signs (or ``g_hi == 0``). The fraction lies in [lo, hi]
    and is accurate to ``xtol``; the status is a ``ROOT_*`` code of
    :mod:`slipgait.core.roots` (after ``ROOT_MAX_ITER`` the best estimate is
    returned, as Brent's method keeps the root bracketed).
    """
    if g_hi == 0.0:
        return ROOT_EXACT, hi
    a, b, c, fa, fb, fc, d, e = brent_start(lo, hi, g_lo, g_hi)
    for _ in range(BRENT_MAX_ITER):
        done, a, b, c, fa, fb, fc, d, e = brent_next(a, b, c, fa, fb, fc, d, e, xtol)
        if done:
            return ROOT_CONVERGED, min(max(b, lo), hi)
        fb = guard_on_dense(chart, index, what, b, y_old, F, p, ytmp, gtmp)
    return ROOT_MAX_ITER, min(max(b, lo), hi)


@njit(cache=True)
def sign_change(direction, g_lo, g_hi):
    """Whether the guard crosses zero between the ends of the step in ``direction``."""
    if direction > 0:
        return g_lo < 0.0 and g_hi >= 0.0
    return g_lo > 0.0 and g_hi <= 0.0


@njit(cache=True)
def excursion(direction, g_lo, g_hi, rate_lo, rate_hi):
    """Whether the guard, on the same side at both ends, may have crossed and come back.

    True when its rate points towards zero at the start and away at the end: an
    extremum lies inside the step.
    """
    if direction > 0:
        return g_lo < 0.0 and g_hi < 0.0 and rate_lo > 0.0 and rate_hi < 0.0
    return g_lo > 0.0 and g_hi > 0.0 and rate_lo < 0.0 and rate_hi > 0.0


@njit(cache=True)
def may_fire(direction, g_lo, g_hi, rate_lo, rate_hi, step_ends):
    """Cheap test before the dense output is built: a sign change or a possible excursion.

    With ``step_ends`` only a sign change counts.
    """
    if step_ends:
        return sign_change(direction, g_lo, g_hi)
    if direction > 0:
        return g_lo < 0.0 and (g_hi >= 0.0 or (rate_lo > 0.0 and rate_hi < 0.0))
    return g_lo > 0.0 and (g_hi <= 0.0 or (rate_lo < 0.0 and rate_hi > 0.0))


@njit(cache=True)
def crossing_in_step(
    chart,
    index,
    direction,
    hi,
    g_lo,
    g_hi,
    rate_lo,
    rate_hi,
    y_old,
    F,
    p,
    ytmp,
    gtmp,
    xtol,
    step_ends,
):
    """Step fraction in [0, hi] where guard ``index`` first crosses zero in ``direction``.

    A sign change between the ends is located directly; an excursion (see
    :func:`excursion`) through its extremum, unless ``step_ends``. Returns
    :data:`NO_CROSSING` when the guard does not fire in the step.
    """
    if sign_change(direction, g_lo, g_hi):
        _, theta = locate_on_dense(
            chart, index, GUARD_VALUE, 0.0, hi, g_lo, g_hi, y_old, F, p, ytmp, gtmp, xtol
        )
        return theta
    if step_ends or not excursion(direction, g_lo, g_hi, rate_lo, rate_hi):
        return NO_CROSSING
    _, peak = locate_on_dense(
        chart, index, GUARD_RATE, 0.0, hi, rate_lo, rate_hi, y_old, F, p, ytmp, gtmp, xtol
    )
    g_peak = guard_on_dense(chart, index, GUARD_VALUE, peak, y_old, F, p, ytmp, gtmp)
    if (direction > 0 and g_peak >= 0.0) or (direction < 0 and g_peak <= 0.0):
        _, theta = locate_on_dense(
            chart, index, GUARD_VALUE, 0.0, peak, g_lo, g_peak, y_old, F, p, ytmp, gtmp, xtol
        )
        return theta
    return NO_CROSSING


@njit(cache=True)
def earliest_event(
    method,
    step_ends,
    chart,
    active,
    directions,
    gbuf,
    h,
    y,
    y_new,
    f_new,
    K,
    p,
    F,
    ytmp,
    have_dense,
):
    """Earliest active guard that fires in the accepted step from ``y`` to ``y_new``.

    ``method`` is the integration method's code (its dense output is used),
    ``step_ends`` the event rule (true: sign changes at step ends only).
    ``gbuf`` holds the guards and their rates at both ends of the step (rows
    ``G_OLD``, ``G_NEW``, ``RATE_OLD``, ``RATE_NEW``) and a scratch row
    ``G_TMP``. The dense output ``F`` is built only when a guard may fire
    (``have_dense`` says whether it already is). Returns ``(guard index or -1,
    step fraction, have_dense)``.
    """
    best = -1
    best_theta = 2.0
    xtol = fraction_tolerance(h)
    gtmp = gbuf[G_TMP]
    for gi in range(directions.shape[0]):
        if not active[gi]:
            continue
        d = directions[gi]
        go, gn = gbuf[G_OLD, gi], gbuf[G_NEW, gi]
        ro, rn = gbuf[RATE_OLD, gi], gbuf[RATE_NEW, gi]
        if not may_fire(d, go, gn, ro, rn, step_ends):
            continue
        if not have_dense:
            method_dense_coefficients(method, chart, h, y, y_new, f_new, K, p, F, ytmp)
            have_dense = True
        theta = crossing_in_step(
            chart, gi, d, 1.0, go, gn, ro, rn, y, F, p, ytmp, gtmp, xtol, step_ends
        )
        if theta < 0.0:
            continue
        dense_eval(theta, y, F, ytmp)
        if not chart_event_allowed(chart, gi, ytmp, p):
            continue
        if theta < best_theta:
            best_theta = theta
            best = gi
    return best, best_theta, have_dense
