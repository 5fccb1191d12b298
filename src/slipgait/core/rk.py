"""Adaptive Runge-Kutta integration of one chart until its earliest active guard fires.

The driver loop of the integrator. Its parts live in their own modules: one
DOP853 step and its error and step-size control in :mod:`slipgait.core.dop853`
(the tableau in :mod:`slipgait.core.dop853_tableau`), its dense output in
:mod:`slipgait.core.dense`, the same for RK45 (Dormand-Prince 5(4), MATLAB's
ode45) in :mod:`slipgait.core.rk45`, the dispatch on the method code of
``tol[T_METHOD]`` in :mod:`slipgait.core.methods`, event location (with the
event rule of ``tol[T_EVENTS]``) in :mod:`slipgait.core.events` and the root
finder in :mod:`slipgait.core.roots`. The integrator dispatches on an
integer chart id (:mod:`slipgait.core.charts`): numba caches such kernels,
unlike kernels taking functions as arguments.

Every loop is bounded: at most ``max_steps`` accepted and ``max_steps``
rejected steps per chart; a step size that is not finite or falls below
:func:`slipgait.core.dop853.step_floor`, or a start state that is not finite,
ends the integration.

Status codes returned by :func:`integrate_chart`: :data:`EVENT` (a guard
fired), :data:`TIME_LIMIT` (the chart's time limit was reached), and the
failures :data:`STEP_UNDERFLOW`, :data:`TOO_MANY_STEPS`,
:data:`TOO_MANY_REJECTIONS` and :data:`NOT_FINITE`.
"""

import numpy as np
from numba import njit

from .charts import MAX_GUARDS, chart_directions, chart_guard_rates, chart_guards, chart_rhs
from .dense import N_DENSE, dense_eval, store_segment
from .dop853 import N_STAGES_EXTENDED, N_STATE, step_floor
from .events import G_NEW, G_OLD, N_GUARD_ROWS, RATE_NEW, RATE_OLD, earliest_event
from .layout import (
    EVENTS_STEP_ENDS,
    T_ATOL,
    T_EVENTS,
    T_MAX_CHART_TIME,
    T_MAX_STEPS,
    T_METHOD,
    T_RTOL,
)
from .methods import (
    method_acceptance_factor,
    method_dense_coefficients,
    method_error_norm,
    method_initial_step,
    method_rejection_factor,
    method_step,
)

EVENT = 0
TIME_LIMIT = 1
STEP_UNDERFLOW = 2  # the step size fell below step_floor(t)
TOO_MANY_STEPS = 3  # max_steps accepted steps, or the segment buffer is full
TOO_MANY_REJECTIONS = 4  # max_steps rejected steps
NOT_FINITE = 5  # the start state or the step size is not finite

#: Columns of a sample row written by :func:`integrate_chart`: t [s], then the state.
SAMPLE_COLUMNS = 1 + N_STATE

# Rows of the state buffer of the step loop.
W_Y = 0  # state at the start of the step
W_Y_NEW = 1  # state at the end of the step
W_F_NEW = 2  # right-hand side at the end of the step
W_TMP = 3  # scratch (stage arguments, dense-output evaluations)
W_SCALE = 4  # error scale
N_WORK_ROWS = 5


@njit(cache=True)
def finish(status, t, y, out_u, n_samples, n_segments):
    """Copy the current state ``y`` to ``out_u`` and return a result without an event."""
    for i in range(N_STATE):
        out_u[i] = y[i]
    return status, -1, t, n_samples, n_segments


@njit(cache=True)
def start_samples(samples, sample_dt, y):
    """Write the start state as the first sample; returns (rows written, next sample time)."""
    if not (samples.shape[0] > 0 and sample_dt > 0.0):
        return 0, 0.0
    samples[0, 0] = 0.0
    for i in range(N_STATE):
        samples[0, 1 + i] = y[i]
    return 1, sample_dt


@njit(cache=True)
def write_samples(samples, n_samples, t_next, sample_dt, t, t_stop, h, y, F, ytmp):
    """Dense samples every ``sample_dt`` [s] before ``t_stop`` in the step from ``t``.

    Returns (rows written so far, next sample time [s]); rows beyond the buffer are dropped.
    """
    while t_next < t_stop and n_samples < samples.shape[0]:
        dense_eval((t_next - t) / h, y, F, ytmp)
        samples[n_samples, 0] = t_next
        for i in range(N_STATE):
            samples[n_samples, 1 + i] = ytmp[i]
        n_samples += 1
        t_next += sample_dt
    return n_samples, t_next


@njit(cache=True)
def append_sample(samples, n_samples, t, u):
    """Append the sample ``(t, u)`` if the buffer has room; returns the rows written."""
    if n_samples >= samples.shape[0]:
        return n_samples
    samples[n_samples, 0] = t
    for i in range(N_STATE):
        samples[n_samples, 1 + i] = u[i]
    return n_samples + 1


@njit(cache=True)
def advance(work, f_new, K, gbuf):
    """Make the accepted step's end the start of the next (state, FSAL stage, guards)."""
    for i in range(N_STATE):
        work[W_Y, i] = work[W_Y_NEW, i]
        K[0, i] = f_new[i]
    for gi in range(MAX_GUARDS):
        gbuf[G_OLD, gi] = gbuf[G_NEW, gi]
        gbuf[RATE_OLD, gi] = gbuf[RATE_NEW, gi]


@njit(cache=True)
def integrate_chart(chart, u0, p, active, tol, out_u, samples, sample_dt, segments):
    """Integrate ``chart`` from ``u0`` until the earliest active guard fires.

    Parameters
    ----------
    chart : int
        Chart id (``CHART_SINGLE_STANCE`` or ``CHART_DOUBLE_STANCE``).
    u0 : ndarray (N_STATE,)
        Initial state.
    p : ndarray
        Chart parameters (:mod:`slipgait.core.layout`).
    active : ndarray of bool
        Which guards may fire. A guard fires only on a sign change in its
        direction; one that starts at zero or past zero does not fire at the start.
    tol : ndarray
        Tolerances (rtol, atol, time limit [s], step limit, method code, event
        rule code; slots ``T_*`` of :mod:`slipgait.core.layout`).
    out_u : ndarray (N_STATE,)
        State at the end (the event, or the time limit; the last state on failure).
    samples : ndarray (n, SAMPLE_COLUMNS)
        Buffer for dense samples ``(t, u)`` every ``sample_dt`` [s]; pass a
        zero-row array for none. Rows beyond the buffer are dropped.
    sample_dt : float
        Sampling interval [s].
    segments : ndarray (n, SEGMENT_SIZE)
        Buffer for the dense output of every accepted step
        (:func:`slipgait.core.dense.store_segment`), so that other guards can be
        searched later without integrating again; zero rows for none. When it
        is full, the integration stops with ``TOO_MANY_STEPS``.

    Returns
    -------
    status : int
        ``EVENT``, ``TIME_LIMIT`` or a failure code (see the module).
    event : int
        Index of the guard that fired (-1 if none).
    t_end : float
        Chart time at the end [s].
    n_samples : int
        Number of sample rows written.
    n_segments : int
        Number of segment rows written.
    """
    work = np.empty((N_WORK_ROWS, N_STATE))
    y = work[W_Y]
    for i in range(N_STATE):
        y[i] = u0[i]
    if not np.all(np.isfinite(y)):
        return finish(NOT_FINITE, 0.0, y, out_u, 0, 0)
    K = np.empty((N_STAGES_EXTENDED, N_STATE))
    gbuf = np.empty((N_GUARD_ROWS, MAX_GUARDS))
    chart_guards(chart, y, p, gbuf[G_OLD])
    chart_rhs(chart, y, p, K[0])
    chart_guard_rates(chart, y, K[0], p, gbuf[RATE_OLD])
    n_samples, t_next_sample = start_samples(samples, sample_dt, y)
    return step_loop(
        chart,
        p,
        active,
        tol,
        work,
        K,
        gbuf,
        out_u,
        samples,
        sample_dt,
        segments,
        n_samples,
        t_next_sample,
    )


@njit(cache=True)
def step_loop(
    chart, p, active, tol, work, K, gbuf, out_u, samples, sample_dt, segments, n_samples, t_next
):
    """The step loop of :func:`integrate_chart` from ``work[W_Y]`` (with ``K[0] = f(y)``)."""
    rtol, atol, t_max = tol[T_RTOL], tol[T_ATOL], tol[T_MAX_CHART_TIME]
    max_steps = int(tol[T_MAX_STEPS])
    method = int(tol[T_METHOD])
    step_ends = int(tol[T_EVENTS]) == EVENTS_STEP_ENDS
    directions = chart_directions(chart)
    y, y_new, f_new = work[W_Y], work[W_Y_NEW], work[W_F_NEW]
    ytmp, scale = work[W_TMP], work[W_SCALE]
    F = np.empty((N_DENSE, N_STATE))
    sampling = samples.shape[0] > 0 and sample_dt > 0.0
    n_seg = 0
    t = 0.0
    h = method_initial_step(method, chart, t_max, y, K[0], p, rtol, atol, scale, f_new)
    rejected = False
    n_steps = 0
    n_rejected = 0
    while True:
        if n_steps >= max_steps:
            return finish(TOO_MANY_STEPS, t, y, out_u, n_samples, n_seg)
        if n_rejected >= max_steps:
            return finish(TOO_MANY_REJECTIONS, t, y, out_u, n_samples, n_seg)
        if not np.isfinite(h):
            return finish(NOT_FINITE, t, y, out_u, n_samples, n_seg)
        if h < step_floor(t):
            return finish(STEP_UNDERFLOW, t, y, out_u, n_samples, n_seg)
        if t + h > t_max:
            h = t_max - t
        method_step(method, chart, h, y, p, K, y_new, f_new, ytmp)
        err = method_error_norm(method, h, y, y_new, K, rtol, atol, scale)
        if not (err < 1.0):  # NaN counts as a rejection
            h *= method_rejection_factor(method, err)
            rejected = True
            n_rejected += 1
            continue
        n_steps += 1
        chart_guards(chart, y_new, p, gbuf[G_NEW])
        chart_guard_rates(chart, y_new, f_new, p, gbuf[RATE_NEW])
        best, theta, dense = earliest_event(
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
            False,
        )
        if (segments.shape[0] > 0 or sampling) and not dense:
            method_dense_coefficients(method, chart, h, y, y_new, f_new, K, p, F, ytmp)
        if segments.shape[0] > 0:
            if n_seg >= segments.shape[0]:
                return finish(TOO_MANY_STEPS, t, y, out_u, n_samples, n_seg)
            store_segment(segments[n_seg], t, h, y, F)
            n_seg += 1
        t_stop = t + h if best < 0 else t + theta * h
        if sampling:
            n_samples, t_next = write_samples(
                samples, n_samples, t_next, sample_dt, t, t_stop, h, y, F, ytmp
            )
        if best >= 0:
            dense_eval(theta, y, F, out_u)
            if sampling:
                n_samples = append_sample(samples, n_samples, t_stop, out_u)
            return EVENT, best, t_stop, n_samples, n_seg
        advance(work, f_new, K, gbuf)
        t = t + h
        if t >= t_max:
            return finish(TIME_LIMIT, t, y, out_u, n_samples, n_seg)
        h *= method_acceptance_factor(method, err, rejected)
        rejected = False
