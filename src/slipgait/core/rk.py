"""Adaptive Dormand-Prince 8(5,3) integrator with dense output and event location.

The tableau is Hairer's DOP853, read from SciPy so that the coefficients are
the published ones. The integrator is written for the charts of this package:
it dispatches on an integer chart id (numba caches such kernels, unlike kernels
taking functions as arguments), integrates until the earliest active guard
crosses zero in its stated direction, and locates that crossing on the
seventh-order dense output with Brent's method to the precision of the
integrator.

Status codes returned by :func:`integrate_chart`:
:data:`EVENT` (a guard fired), :data:`TIME_LIMIT` (the chart's time limit was
reached), :data:`STEP_UNDERFLOW`, :data:`TOO_MANY_STEPS`.
"""

import numpy as np
from numba import njit
from scipy.integrate._ivp import dop853_coefficients as _dop

from . import double_stance, flight, single_stance
from .layout import T_ATOL, T_MAX_CHART_TIME, T_MAX_STEPS, T_RTOL
from .outcomes import CHART_DOUBLE_STANCE, CHART_SINGLE_STANCE

EVENT = 0
TIME_LIMIT = 1
STEP_UNDERFLOW = 2
TOO_MANY_STEPS = 3

N_STATE = 4
N_STAGES = 12
N_STAGES_EXTENDED = 16
N_DENSE = 7
MAX_GUARDS = 5

# Copies as contiguous float64 arrays: numba freezes global arrays into the compiled code.
RK_A = np.ascontiguousarray(_dop.A, dtype=np.float64)
RK_B = np.ascontiguousarray(_dop.B, dtype=np.float64)
RK_C = np.ascontiguousarray(_dop.C, dtype=np.float64)
RK_E3 = np.ascontiguousarray(_dop.E3, dtype=np.float64)
RK_E5 = np.ascontiguousarray(_dop.E5, dtype=np.float64)
RK_D = np.ascontiguousarray(_dop.D, dtype=np.float64)

SAFETY = 0.9
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0
ERROR_EXPONENT = -1.0 / 8.0


@njit(cache=True)
def chart_rhs(chart, u, p, out):
    """Right-hand side of chart ``chart`` (one of the ``CHART_*`` ids)."""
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
    """Firing direction of each guard of ``chart``."""
    if chart == CHART_SINGLE_STANCE:
        return single_stance.DIRECTIONS
    if chart == CHART_DOUBLE_STANCE:
        return double_stance.DIRECTIONS
    return flight.DIRECTIONS


@njit(cache=True)
def rms_norm(v, scale):
    total = 0.0
    for i in range(v.shape[0]):
        q = v[i] / scale[i]
        total += q * q
    return np.sqrt(total / v.shape[0])


@njit(cache=True)
def initial_step(chart, t_span, y0, f0, p, rtol, atol, work, f1):
    """Hairer's starting step-size heuristic (Solving ODEs I, II.4) [s]."""
    n = y0.shape[0]
    scale = work
    for i in range(n):
        scale[i] = atol + rtol * abs(y0[i])
    d0 = rms_norm(y0, scale)
    d1 = rms_norm(f0, scale)
    if d0 < 1e-5 or d1 < 1e-5:
        h0 = 1e-6
    else:
        h0 = 0.01 * d0 / d1
    h0 = min(h0, t_span)
    y1 = np.empty(n)
    for i in range(n):
        y1[i] = y0[i] + h0 * f0[i]
    chart_rhs(chart, y1, p, f1)
    d2 = 0.0
    for i in range(n):
        q = (f1[i] - f0[i]) / scale[i]
        d2 += q * q
    d2 = np.sqrt(d2 / n) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 8.0)
    return min(100.0 * h0, h1, t_span)


@njit(cache=True)
def dense_coefficients(chart, t_old, h, y_old, y_new, f_new, K, p, F, ytmp):
    """Fill ``F`` (7 x n) with the DOP853 dense-output coefficients of the last step."""
    n = y_old.shape[0]
    for s in range(N_STAGES + 1, N_STAGES_EXTENDED):
        for i in range(n):
            acc = 0.0
            for j in range(s):
                acc += RK_A[s, j] * K[j, i]
            ytmp[i] = y_old[i] + h * acc
        chart_rhs(chart, ytmp, p, K[s])
    for i in range(n):
        delta = y_new[i] - y_old[i]
        F[0, i] = delta
        F[1, i] = h * K[0, i] - delta
        F[2, i] = 2.0 * delta - h * (f_new[i] + K[0, i])
        for d in range(N_DENSE - 3):
            acc = 0.0
            for j in range(N_STAGES_EXTENDED):
                acc += RK_D[d, j] * K[j, i]
            F[3 + d, i] = h * acc


@njit(cache=True)
def dense_eval(theta, y_old, F, out):
    """Dense output at the fraction ``theta`` in [0, 1] of the last step."""
    n = y_old.shape[0]
    for i in range(n):
        acc = 0.0
        for q in range(N_DENSE - 1, -1, -1):
            acc += F[q, i]
            # the interpolant alternates factors theta and (1 - theta), innermost first
            if (N_DENSE - 1 - q) % 2 == 0:
                acc *= theta
            else:
                acc *= 1.0 - theta
        out[i] = y_old[i] + acc


#: Row layout of a recorded step: t_old, h, y_old (4), F (7 x 4).
SEGMENT_SIZE = 2 + N_STATE + N_DENSE * N_STATE


@njit(cache=True)
def store_segment(row, t_old, h, y_old, F):
    """Write one accepted step's dense output into a segment row."""
    row[0] = t_old
    row[1] = h
    for i in range(N_STATE):
        row[2 + i] = y_old[i]
    for q in range(N_DENSE):
        for i in range(N_STATE):
            row[2 + N_STATE + q * N_STATE + i] = F[q, i]


@njit(cache=True)
def load_segment(row, y_old, F):
    """Read a segment row back; returns (t_old, h)."""
    for i in range(N_STATE):
        y_old[i] = row[2 + i]
    for q in range(N_DENSE):
        for i in range(N_STATE):
            F[q, i] = row[2 + N_STATE + q * N_STATE + i]
    return row[0], row[1]


GUARD_VALUE = 0
GUARD_RATE = 1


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
def locate_event(chart, index, lo, hi, g_lo, g_hi, y_old, F, p, ytmp, gtmp, xtol, what=0):
    """Brent's method for the zero of guard ``index`` on the dense output.

    ``g_lo`` and ``g_hi`` are the guard values at the step fractions ``lo`` and
    ``hi``, of opposite signs (or ``g_hi == 0``). Returns the step fraction in
    [lo, hi] of the crossing, accurate to ``xtol``. With ``what = GUARD_RATE``
    the zero of the guard's time derivative is found instead (an extremum).
    """
    a = lo
    b = hi
    fa = g_lo
    fb = g_hi
    if fb == 0.0:
        return hi
    c = a
    fc = fa
    d = b - a
    e = d
    for _ in range(100):
        if (fb > 0.0) == (fc > 0.0):
            c = a
            fc = fa
            d = b - a
            e = d
        if abs(fc) < abs(fb):
            a = b
            b = c
            c = a
            fa = fb
            fb = fc
            fc = fa
        tol = 2.0 * 2.2e-16 * abs(b) + 0.5 * xtol
        m = 0.5 * (c - b)
        if abs(m) <= tol or fb == 0.0:
            break
        if abs(e) >= tol and abs(fa) > abs(fb):
            s = fb / fa
            if a == c:
                pp = 2.0 * m * s
                q = 1.0 - s
            else:
                q = fa / fc
                rr = fb / fc
                pp = s * (2.0 * m * q * (q - rr) - (b - a) * (rr - 1.0))
                q = (q - 1.0) * (rr - 1.0) * (s - 1.0)
            if pp > 0.0:
                q = -q
            else:
                pp = -pp
            if 2.0 * pp < min(3.0 * m * q - abs(tol * q), abs(e * q)):
                e = d
                d = pp / q
            else:
                d = m
                e = d
        else:
            d = m
            e = d
        a = b
        fa = fb
        if abs(d) > tol:
            b += d
        elif m > 0.0:
            b += tol
        else:
            b -= tol
        fb = guard_on_dense(chart, index, what, b, y_old, F, p, ytmp, gtmp)
    return min(max(b, lo), hi)


@njit(cache=True)
def crossing_in_step(
    chart, index, direction, hi, g_lo, g_hi, rate_lo, rate_hi, y_old, F, p, ytmp, gtmp, xtol
):
    """Step fraction in [0, hi] where guard ``index`` first crosses zero in ``direction``.

    A sign change between the ends is located directly. Without one, the guard
    may still have crossed and come back inside the step: when its rate points
    towards zero at the start and away at the end, the extremum between is
    located on the dense output and, if it lies past zero, the crossing before
    it. Returns -1.0 when the guard does not fire in the step.
    """
    if direction > 0:
        if g_lo < 0.0 and g_hi >= 0.0:
            return locate_event(chart, index, 0.0, hi, g_lo, g_hi, y_old, F, p, ytmp, gtmp, xtol)
        excursion = g_lo < 0.0 and g_hi < 0.0 and rate_lo > 0.0 and rate_hi < 0.0
    else:
        if g_lo > 0.0 and g_hi <= 0.0:
            return locate_event(chart, index, 0.0, hi, g_lo, g_hi, y_old, F, p, ytmp, gtmp, xtol)
        excursion = g_lo > 0.0 and g_hi > 0.0 and rate_lo < 0.0 and rate_hi > 0.0
    if not excursion:
        return -1.0
    peak = locate_event(
        chart, index, 0.0, hi, rate_lo, rate_hi, y_old, F, p, ytmp, gtmp, xtol, GUARD_RATE
    )
    g_peak = guard_on_dense(chart, index, GUARD_VALUE, peak, y_old, F, p, ytmp, gtmp)
    if (direction > 0 and g_peak >= 0.0) or (direction < 0 and g_peak <= 0.0):
        return locate_event(chart, index, 0.0, peak, g_lo, g_peak, y_old, F, p, ytmp, gtmp, xtol)
    return -1.0


@njit(cache=True)
def integrate_chart(chart, u0, p, active, tol, out_u, samples, sample_dt, segments):
    """Integrate ``chart`` from ``u0`` until the earliest active guard fires.

    Parameters
    ----------
    chart : int
        Chart id (``CHART_SINGLE_STANCE`` or ``CHART_DOUBLE_STANCE``).
    u0 : ndarray (4,)
        Initial state.
    p : ndarray
        Chart parameters (:mod:`slipgait.core.layout`).
    active : ndarray of bool
        Which guards may fire. A guard fires only on a sign change in its
        direction; one that starts at zero or past zero does not fire at the start.
    tol : ndarray
        Tolerances (rtol, atol, time limit [s], step limit).
    out_u : ndarray (4,)
        State at the end (the event, or the time limit).
    samples : ndarray (n, 5)
        Buffer for dense samples ``(t, u)`` every ``sample_dt`` [s]; pass a
        zero-row array for none. Rows beyond the buffer are dropped.
    sample_dt : float
        Sampling interval [s].
    segments : ndarray (n, SEGMENT_SIZE)
        Buffer for the dense output of every accepted step (see
        :func:`store_segment`), so that other guards can be searched later
        without integrating again; zero rows for none. When it is full, the
        integration stops with ``TOO_MANY_STEPS``.

    Returns
    -------
    status : int
        ``EVENT``, ``TIME_LIMIT``, ``STEP_UNDERFLOW`` or ``TOO_MANY_STEPS``.
    event : int
        Index of the guard that fired (-1 if none).
    t_end : float
        Chart time at the end [s].
    n_samples : int
        Number of sample rows written.
    n_segments : int
        Number of segment rows written.
    """
    n = N_STATE
    rtol = tol[T_RTOL]
    atol = tol[T_ATOL]
    t_max = tol[T_MAX_CHART_TIME]
    max_steps = int(tol[T_MAX_STEPS])
    directions = chart_directions(chart)
    n_guards = directions.shape[0]

    K = np.empty((N_STAGES_EXTENDED, n))
    F = np.empty((N_DENSE, n))
    y = np.empty(n)
    y_new = np.empty(n)
    f_new = np.empty(n)
    ytmp = np.empty(n)
    scale = np.empty(n)
    g_old = np.empty(MAX_GUARDS)
    g_new = np.empty(MAX_GUARDS)
    rate_old = np.empty(MAX_GUARDS)
    rate_new = np.empty(MAX_GUARDS)
    gtmp = np.empty(MAX_GUARDS)
    err5 = np.empty(n)
    err3 = np.empty(n)

    for i in range(n):
        y[i] = u0[i]
    chart_guards(chart, y, p, g_old)
    chart_rhs(chart, y, p, K[0])
    chart_guard_rates(chart, y, K[0], p, rate_old)

    recording = segments.shape[0] > 0
    n_segments = 0
    sampling = samples.shape[0] > 0 and sample_dt > 0.0
    n_samples = 0
    t_next_sample = 0.0
    if sampling:
        samples[0, 0] = 0.0
        for i in range(n):
            samples[0, 1 + i] = y[i]
        n_samples = 1
        t_next_sample = sample_dt

    t = 0.0
    h = initial_step(chart, t_max, y, K[0], p, rtol, atol, scale, f_new)
    rejected = False
    n_steps = 0
    while True:
        if n_steps >= max_steps:
            for i in range(n):
                out_u[i] = y[i]
            return TOO_MANY_STEPS, -1, t, n_samples, n_segments
        h_min = 10.0 * 2.2e-16 * max(abs(t), 1e-3)
        if h < h_min:
            for i in range(n):
                out_u[i] = y[i]
            return STEP_UNDERFLOW, -1, t, n_samples, n_segments
        if t + h > t_max:
            h = t_max - t
        # one Runge-Kutta step: stages 1..11, solution, and f at the new point (FSAL)
        for s in range(1, N_STAGES):
            for i in range(n):
                acc = 0.0
                for j in range(s):
                    acc += RK_A[s, j] * K[j, i]
                ytmp[i] = y[i] + h * acc
            chart_rhs(chart, ytmp, p, K[s])
        for i in range(n):
            acc = 0.0
            for j in range(N_STAGES):
                acc += RK_B[j] * K[j, i]
            y_new[i] = y[i] + h * acc
        chart_rhs(chart, y_new, p, f_new)
        for i in range(n):
            K[N_STAGES, i] = f_new[i]
        # error estimate of DOP853 (blend of the 5th- and 3rd-order estimators)
        for i in range(n):
            scale[i] = atol + rtol * max(abs(y[i]), abs(y_new[i]))
            acc5 = 0.0
            acc3 = 0.0
            for j in range(N_STAGES + 1):
                acc5 += RK_E5[j] * K[j, i]
                acc3 += RK_E3[j] * K[j, i]
            err5[i] = acc5 / scale[i]
            err3[i] = acc3 / scale[i]
        e5 = 0.0
        e3 = 0.0
        for i in range(n):
            e5 += err5[i] * err5[i]
            e3 += err3[i] * err3[i]
        if e5 == 0.0 and e3 == 0.0:
            error_norm = 0.0
        else:
            error_norm = abs(h) * e5 / np.sqrt((e5 + 0.01 * e3) * n)
        if not (error_norm < 1.0):
            # reject (NaN counts as a rejection)
            if error_norm != error_norm:
                h *= MIN_FACTOR
            else:
                h *= max(MIN_FACTOR, SAFETY * error_norm**ERROR_EXPONENT)
            rejected = True
            continue
        n_steps += 1
        t_new = t + h
        chart_guards(chart, y_new, p, g_new)
        chart_guard_rates(chart, y_new, f_new, p, rate_new)
        # earliest active guard crossing in this step
        have_dense = False
        best = -1
        best_theta = 2.0
        xtol = 1e-15 / h if h > 0.0 else 1e-15
        for gi in range(n_guards):
            if not active[gi]:
                continue
            d = directions[gi]
            go, gn, ro, rn = g_old[gi], g_new[gi], rate_old[gi], rate_new[gi]
            if d > 0:
                candidate = go < 0.0 and (gn >= 0.0 or (ro > 0.0 and rn < 0.0))
            else:
                candidate = go > 0.0 and (gn <= 0.0 or (ro < 0.0 and rn > 0.0))
            if not candidate:
                continue
            if not have_dense:
                dense_coefficients(chart, t, h, y, y_new, f_new, K, p, F, ytmp)
                have_dense = True
            theta = crossing_in_step(chart, gi, d, 1.0, go, gn, ro, rn, y, F, p, ytmp, gtmp, xtol)
            if theta < 0.0:
                continue
            dense_eval(theta, y, F, ytmp)
            if not chart_event_allowed(chart, gi, ytmp, p):
                continue
            if theta < best_theta:
                best_theta = theta
                best = gi
        if recording:
            if n_segments >= segments.shape[0]:
                for i in range(n):
                    out_u[i] = y[i]
                return TOO_MANY_STEPS, -1, t, n_samples, n_segments
            if not have_dense:
                dense_coefficients(chart, t, h, y, y_new, f_new, K, p, F, ytmp)
                have_dense = True
            store_segment(segments[n_segments], t, h, y, F)
            n_segments += 1
        t_stop = t_new
        if best >= 0:
            t_stop = t + best_theta * h
        if sampling:
            if not have_dense:
                dense_coefficients(chart, t, h, y, y_new, f_new, K, p, F, ytmp)
                have_dense = True
            while t_next_sample < t_stop and n_samples < samples.shape[0]:
                dense_eval((t_next_sample - t) / h, y, F, ytmp)
                samples[n_samples, 0] = t_next_sample
                for i in range(n):
                    samples[n_samples, 1 + i] = ytmp[i]
                n_samples += 1
                t_next_sample += sample_dt
        if best >= 0:
            dense_eval(best_theta, y, F, out_u)
            if sampling and n_samples < samples.shape[0]:
                samples[n_samples, 0] = t_stop
                for i in range(n):
                    samples[n_samples, 1 + i] = out_u[i]
                n_samples += 1
            return EVENT, best, t_stop, n_samples, n_segments
        for i in range(n):
            y[i] = y_new[i]
            K[0, i] = f_new[i]
        for gi in range(n_guards):
            g_old[gi] = g_new[gi]
            rate_old[gi] = rate_new[gi]
        t = t_new
        if t >= t_max:
            for i in range(n):
                out_u[i] = y[i]
            return TIME_LIMIT, -1, t, n_samples, n_segments
        if error_norm == 0.0:
            factor = MAX_FACTOR
        else:
            factor = min(MAX_FACTOR, SAFETY * error_norm**ERROR_EXPONENT)
        if rejected:
            factor = min(1.0, factor)
        rejected = False
        h *= factor
