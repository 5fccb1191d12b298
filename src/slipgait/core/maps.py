"""One-step maps on the section S and their batched, parallel forms.

``R_alpha`` (running) and ``D_alpha`` (double support, which is a walking step W
or a grounded-running step GR depending on the sign of the stance leg's radial
speed at the swing foot's touchdown), as fixed in DESIGN.md §1. Every kernel
takes floats and arrays, writes into caller-allocated buffers and returns an
integer outcome code from :mod:`slipgait.core.outcomes`; none raises.
"""

import numpy as np
from numba import njit, prange

from . import double_stance, flight, single_stance
from .layout import (
    M_ENERGY,
    M_GRAVITY,
    M_MASS,
    M_REST_LENGTH,
    M_STIFFNESS,
    N_CHART,
    N_OUT,
    N_SAMPLE,
    OUT_ENERGY_ERROR,
    OUT_GAIT,
    OUT_R,
    OUT_STEP_LENGTH,
    OUT_STEP_TIME,
    OUT_VX,
    OUT_VY,
    P_COS_ALPHA,
    P_FEET_DISTANCE,
    P_GRAVITY,
    P_MASS,
    P_REST_LENGTH,
    P_SIN_ALPHA,
    P_STIFFNESS,
    S_BACK_FOOT,
    S_CHART,
    S_ENERGY,
    S_FOOT,
    S_TIME,
    S_VX,
    S_VY,
    S_X,
    S_Y,
    T_MAX_CHART_TIME,
)
from .outcomes import (
    CHART_DOUBLE_STANCE,
    CHART_FLIGHT,
    CHART_SINGLE_STANCE,
    FELL,
    FRONT_LIFTOFF_IN_DOUBLE_STANCE,
    GAIT_GR,
    GAIT_NONE,
    GAIT_R,
    GAIT_W,
    INTEGRATOR_FAILURE,
    INVALID_STATE,
    LIFTOFF_BEFORE_SECTION,
    LIFTOFF_BEFORE_TOUCHDOWN,
    MOVED_BACKWARDS,
    NO_TOUCHDOWN,
    OUTSIDE_STANCE_DOMAIN,
    SECTION_IN_DOUBLE_STANCE,
    SUCCESS,
    TIME_LIMIT,
    WRONG_GAIT,
)
from .rk import (
    EVENT,
    SEGMENT_SIZE,
    crossing_in_step,
    dense_eval,
    integrate_chart,
    load_segment,
)
from .rk import TIME_LIMIT as RK_TIME_LIMIT

HALF_PI = 0.5 * np.pi

# map families
FAMILY_RUNNING = 0
FAMILY_DOUBLE_SUPPORT = 1


@njit(cache=True)
def disk_radius_squared(model):
    """L^2 [m^2]: squared radius of the section disk in hat coordinates (paper eq. 11)."""
    m = model[M_MASS]
    k = model[M_STIFFNESS]
    g = model[M_GRAVITY]
    return 2.0 / k * (model[M_ENERGY] - m * g * (model[M_REST_LENGTH] - m * g / (2.0 * k)))


@njit(cache=True)
def section_state(r, vy, model, u):
    """Single stance state ``u`` on S for the section point (r [m], vy [m/s]).

    Returns SUCCESS, INVALID_STATE (not finite, or off the energy disk) or
    OUTSIDE_STANCE_DOMAIN (r >= r0).
    """
    if not (np.isfinite(r) and np.isfinite(vy)) or r <= 0.0:
        return INVALID_STATE
    m = model[M_MASS]
    k = model[M_STIFFNESS]
    g = model[M_GRAVITY]
    omega = np.sqrt(k / m)
    l2 = disk_radius_squared(model)
    r_hat = r - (model[M_REST_LENGTH] - m * g / k)
    vy_hat = vy / omega
    q = l2 - r_hat * r_hat - vy_hat * vy_hat
    if q < -1e-12 * max(l2, 1e-300) or l2 <= 0.0:
        return INVALID_STATE
    if r >= model[M_REST_LENGTH]:
        return OUTSIDE_STANCE_DOMAIN
    vx = omega * np.sqrt(max(q, 0.0))
    u[0] = r
    u[1] = HALF_PI
    u[2] = vy
    u[3] = vx / r
    return SUCCESS


@njit(cache=True)
def chart_parameters(model, alpha, p):
    """Fill the chart parameter vector ``p`` for the angle of attack ``alpha`` [rad]."""
    p[P_MASS] = model[M_MASS]
    p[P_STIFFNESS] = model[M_STIFFNESS]
    p[P_REST_LENGTH] = model[M_REST_LENGTH]
    p[P_GRAVITY] = model[M_GRAVITY]
    p[P_SIN_ALPHA] = np.sin(alpha)
    p[P_COS_ALPHA] = np.cos(alpha)
    p[P_FEET_DISTANCE] = 0.0


@njit(cache=True)
def integration_outcome(status):
    """Outcome code for an integrator status that is not an event."""
    if status == RK_TIME_LIMIT:
        return TIME_LIMIT
    return INTEGRATOR_FAILURE


@njit(cache=True)
def fail(out, outcome, gait):
    for i in range(N_OUT):
        out[i] = np.nan
    out[OUT_GAIT] = gait
    return outcome


@njit(cache=True)
def touchdown_state(vx, vy, p, u):
    """Stance state of a leg landing at its rest length and the angle of attack."""
    s = p[P_SIN_ALPHA]
    c = p[P_COS_ALPHA]
    r0 = p[P_REST_LENGTH]
    u[0] = r0
    u[1] = np.arctan2(s, c)
    u[2] = -vx * c + vy * s
    u[3] = (vx * s + vy * c) / r0


@njit(cache=True)
def finish_on_section(u, model, p, step_time, step_length, gait, out):
    """Write the section point reached by the stance state ``u`` into ``out``."""
    out[OUT_R] = u[0]
    out[OUT_VY] = u[2]
    out[OUT_VX] = u[0] * u[3]
    out[OUT_STEP_TIME] = step_time
    out[OUT_STEP_LENGTH] = step_length
    out[OUT_ENERGY_ERROR] = abs(single_stance.energy(u, p) - model[M_ENERGY])
    out[OUT_GAIT] = gait
    return SUCCESS


@njit(cache=True)
def stance_until_section(u, p, tol, u_end, scratch, sample_dt):
    """Single stance from ``u`` until the leg is vertical (S); returns (outcome, time, samples).

    The leg reaching r0 first is a lift-off before the section; the body hitting the
    ground or moving backwards fail as everywhere.
    """
    active = np.zeros(single_stance.N_GUARDS, dtype=np.bool_)
    active[single_stance.LIFTOFF] = True
    active[single_stance.SECTION] = True
    active[single_stance.GROUND] = True
    active[single_stance.BACKWARDS] = True
    status, event, t, n, _ = integrate_chart(
        CHART_SINGLE_STANCE,
        u,
        p,
        active,
        tol,
        u_end,
        scratch,
        sample_dt,
        np.empty((0, SEGMENT_SIZE)),
    )
    if status != EVENT:
        return integration_outcome(status), t, n
    if event == single_stance.LIFTOFF:
        return LIFTOFF_BEFORE_SECTION, t, n
    if event == single_stance.GROUND:
        return FELL, t, n
    if event == single_stance.BACKWARDS:
        return MOVED_BACKWARDS, t, n
    return SUCCESS, t, n


# ---------------------------------------------------------------- trajectory samples


@njit(cache=True)
def append_sample(rec, count, t, x, y, vx, vy, chart, energy, foot, back_foot):
    i = count[0]
    if i >= rec.shape[0]:
        return
    rec[i, S_TIME] = t
    rec[i, S_X] = x
    rec[i, S_Y] = y
    rec[i, S_VX] = vx
    rec[i, S_VY] = vy
    rec[i, S_CHART] = chart
    rec[i, S_ENERGY] = energy
    rec[i, S_FOOT] = foot
    rec[i, S_BACK_FOOT] = back_foot
    count[0] = i + 1


@njit(cache=True)
def emit_stance_samples(scratch, n, chart, p, t0, foot, back_foot, rec, count):
    """Convert integrator samples ``(t, u)`` of a stance chart into global samples."""
    u = np.empty(4)
    xy = np.empty(4)
    for i in range(n):
        for j in range(4):
            u[j] = scratch[i, 1 + j]
        if chart == CHART_DOUBLE_STANCE:
            single_stance.to_cartesian(u, p, xy)
            e = double_stance.energy(u, p)
        else:
            single_stance.to_cartesian(u, p, xy)
            e = single_stance.energy(u, p)
        append_sample(
            rec,
            count,
            t0 + scratch[i, 0],
            foot + xy[0],
            xy[1],
            xy[2],
            xy[3],
            chart,
            e,
            foot,
            back_foot,
        )


@njit(cache=True)
def emit_flight_samples(start, duration, p, t0, foot_old, sample_dt, rec, count):
    """Samples of the closed-form flight from ``start = (x, y, vx, vy)`` (relative to foot_old)."""
    s = np.empty(4)
    t = sample_dt
    while t < duration:
        flight.state_at(start, t, p[P_GRAVITY], s)
        e = flight.energy(s, p)
        append_sample(
            rec, count, t0 + t, foot_old + s[0], s[1], s[2], s[3], CHART_FLIGHT, e, np.nan, np.nan
        )
        t += sample_dt


# ---------------------------------------------------------------- running map R


@njit(cache=True)
def stance_until_liftoff(u_start, p, tol, u_liftoff, scratch, sample_dt, segments):
    """Single stance from S until the leg reaches r0 (the swing leg is not looked at).

    Returns (outcome, time [s], samples, recorded steps): SUCCESS at lift-off, else the
    failure. ``segments`` receives the dense output of every step (zero rows for none).
    """
    active = np.zeros(single_stance.N_GUARDS, dtype=np.bool_)
    active[single_stance.LIFTOFF] = True
    active[single_stance.GROUND] = True
    active[single_stance.BACKWARDS] = True
    status, event, t, n, n_seg = integrate_chart(
        CHART_SINGLE_STANCE, u_start, p, active, tol, u_liftoff, scratch, sample_dt, segments
    )
    if status != EVENT:
        return integration_outcome(status), t, n, n_seg
    if event == single_stance.GROUND:
        return FELL, t, n, n_seg
    if event == single_stance.BACKWARDS:
        return MOVED_BACKWARDS, t, n, n_seg
    return SUCCESS, t, n, n_seg


@njit(cache=True)
def running_after_liftoff(
    u_liftoff, t_liftoff, model, p, tol, out, rec, count, t0, foot0, sample_dt
):
    """Flight and second stance of R from the lift-off state; writes ``out``."""
    r0 = p[P_REST_LENGTH]
    g = p[P_GRAVITY]
    sampling = rec.shape[0] > 0
    lo = np.empty(4)
    single_stance.to_cartesian(u_liftoff, p, lo)
    if lo[2] < 0.0:
        return fail(out, MOVED_BACKWARDS, GAIT_NONE)
    status, t_flight = flight.touchdown_time(lo[1], lo[3], g, r0 * p[P_SIN_ALPHA])
    if status != flight.FOUND:
        return fail(out, NO_TOUCHDOWN, GAIT_NONE)
    if t_flight > tol[T_MAX_CHART_TIME]:
        return fail(out, TIME_LIMIT, GAIT_NONE)
    td = np.empty(4)
    flight.state_at(lo, t_flight, g, td)
    if sampling:
        emit_flight_samples(lo, t_flight, p, t0 + t_liftoff, foot0, sample_dt, rec, count)
    foot_new = foot0 + td[0] + r0 * p[P_COS_ALPHA]
    u = np.empty(4)
    touchdown_state(td[2], td[3], p, u)
    t_touchdown = t_liftoff + t_flight
    if u[1] >= HALF_PI:
        # alpha = 90 deg: the leg lands vertical, so touchdown is already on S
        if sampling:
            xy = np.empty(4)
            single_stance.to_cartesian(u, p, xy)
            append_sample(
                rec,
                count,
                t0 + t_touchdown,
                foot_new + xy[0],
                xy[1],
                xy[2],
                xy[3],
                CHART_SINGLE_STANCE,
                single_stance.energy(u, p),
                foot_new,
                np.nan,
            )
        return finish_on_section(u, model, p, t_touchdown, foot_new - foot0, GAIT_R, out)
    scratch = np.empty((rec.shape[0], 5))
    u_end = np.empty(4)
    outcome, t, n = stance_until_section(u, p, tol, u_end, scratch, sample_dt)
    if sampling:
        emit_stance_samples(
            scratch, n, CHART_SINGLE_STANCE, p, t0 + t_touchdown, foot_new, np.nan, rec, count
        )
    if outcome != SUCCESS:
        return fail(out, outcome, GAIT_NONE)
    return finish_on_section(u_end, model, p, t_touchdown + t, foot_new - foot0, GAIT_R, out)


@njit(cache=True)
def running_map(r, vy, alpha, model, tol, out, rec, count, t0, foot0, sample_dt):
    """R_alpha: one running step from the section point (r [m], vy [m/s]).

    ``alpha`` [rad]. Results go into ``out`` (layout ``OUT_*``); trajectory
    samples into ``rec`` (zero rows for none), starting at time ``t0`` [s] and
    stance foot ``foot0`` [m]. Returns the outcome code.
    """
    p = np.empty(N_CHART)
    chart_parameters(model, alpha, p)
    u = np.empty(4)
    outcome = section_state(r, vy, model, u)
    if outcome != SUCCESS:
        return fail(out, outcome, GAIT_NONE)
    scratch = np.empty((rec.shape[0], 5))
    u_lo = np.empty(4)
    outcome, t_lo, n, _ = stance_until_liftoff(
        u, p, tol, u_lo, scratch, sample_dt, np.empty((0, SEGMENT_SIZE))
    )
    if rec.shape[0] > 0:
        emit_stance_samples(scratch, n, CHART_SINGLE_STANCE, p, t0, foot0, np.nan, rec, count)
    if outcome != SUCCESS:
        return fail(out, outcome, GAIT_NONE)
    outcome = running_after_liftoff(
        u_lo, t_lo, model, p, tol, out, rec, count, t0, foot0, sample_dt
    )
    return outcome


# ---------------------------------------------------------------- double-support map D


@njit(cache=True)
def double_support_map(r, vy, alpha, model, tol, out, rec, count, t0, foot0, sample_dt):
    """D_alpha: one double-support step (W or GR) from the section point (r, vy).

    The gait label goes into ``out[OUT_GAIT]``: W when the stance leg is
    shortening at the swing foot's touchdown (rdot < 0), GR otherwise.
    Arguments as for :func:`running_map`.
    """
    p = np.empty(N_CHART)
    chart_parameters(model, alpha, p)
    u = np.empty(4)
    outcome = section_state(r, vy, model, u)
    if outcome != SUCCESS:
        return fail(out, outcome, GAIT_NONE)
    sampling = rec.shape[0] > 0
    scratch = np.empty((rec.shape[0], 5))

    # single stance until the swing foot touches down
    active = np.zeros(single_stance.N_GUARDS, dtype=np.bool_)
    active[single_stance.LIFTOFF] = True
    active[single_stance.GROUND] = True
    active[single_stance.BACKWARDS] = True
    active[single_stance.SWING_TOUCHDOWN] = True
    u_td = np.empty(4)
    status, event, t1, n, _ = integrate_chart(
        CHART_SINGLE_STANCE,
        u,
        p,
        active,
        tol,
        u_td,
        scratch,
        sample_dt,
        np.empty((0, SEGMENT_SIZE)),
    )
    if sampling:
        emit_stance_samples(scratch, n, CHART_SINGLE_STANCE, p, t0, foot0, np.nan, rec, count)
    if status != EVENT:
        return fail(out, integration_outcome(status), GAIT_NONE)
    if event == single_stance.LIFTOFF:
        return fail(out, LIFTOFF_BEFORE_TOUCHDOWN, GAIT_NONE)
    if event == single_stance.GROUND:
        return fail(out, FELL, GAIT_NONE)
    if event == single_stance.BACKWARDS:
        return fail(out, MOVED_BACKWARDS, GAIT_NONE)
    return double_support_after_touchdown(
        u_td, t1, model, p, tol, out, rec, count, t0, foot0, sample_dt
    )


@njit(cache=True)
def double_support_after_touchdown(u_td, t1, model, p, tol, out, rec, count, t0, foot0, sample_dt):
    """Double stance and the final single stance of D, from the swing foot's touchdown.

    ``u_td`` is the old stance leg's state at touchdown, reached at time ``t1``
    [s] after S; writes ``out`` and returns the outcome.
    """
    sampling = rec.shape[0] > 0
    scratch = np.empty((rec.shape[0], 5))
    r0 = p[P_REST_LENGTH]
    gait = GAIT_W if u_td[2] < 0.0 else GAIT_GR

    # double stance about the new front foot
    xy = np.empty(4)
    single_stance.to_cartesian(u_td, p, xy)
    x_to = r0 * p[P_COS_ALPHA] - u_td[0] * np.cos(u_td[1])
    p[P_FEET_DISTANCE] = x_to
    foot_new = foot0 + x_to
    u2 = np.empty(4)
    touchdown_state(xy[2], xy[3], p, u2)
    active2 = np.ones(double_stance.N_GUARDS, dtype=np.bool_)
    u_lo = np.empty(4)
    status, event, t2, n, _ = integrate_chart(
        CHART_DOUBLE_STANCE,
        u2,
        p,
        active2,
        tol,
        u_lo,
        scratch,
        sample_dt,
        np.empty((0, SEGMENT_SIZE)),
    )
    if sampling:
        emit_stance_samples(
            scratch, n, CHART_DOUBLE_STANCE, p, t0 + t1, foot_new, foot0, rec, count
        )
    if status != EVENT:
        return fail(out, integration_outcome(status), gait)
    if event == double_stance.FRONT_LIFTOFF:
        return fail(out, FRONT_LIFTOFF_IN_DOUBLE_STANCE, gait)
    if event == double_stance.SECTION:
        return fail(out, SECTION_IN_DOUBLE_STANCE, gait)
    if event == double_stance.GROUND:
        return fail(out, FELL, gait)
    if event == double_stance.BACKWARDS:
        return fail(out, MOVED_BACKWARDS, gait)

    # single stance on the front leg until S (the d -> s switch is the identity)
    u_end = np.empty(4)
    outcome, t3, n = stance_until_section(u_lo, p, tol, u_end, scratch, sample_dt)
    if sampling:
        emit_stance_samples(
            scratch, n, CHART_SINGLE_STANCE, p, t0 + t1 + t2, foot_new, np.nan, rec, count
        )
    if outcome != SUCCESS:
        return fail(out, outcome, gait)
    return finish_on_section(u_end, model, p, t1 + t2 + t3, x_to, gait, out)


# ---------------------------------------------------------------- one gait, batches


@njit(cache=True)
def gait_map(gait, r, vy, alpha, model, tol, out, rec, count, t0, foot0, sample_dt):
    """One step of ``gait`` (GAIT_R, GAIT_W or GAIT_GR); a D-step of the other label fails.

    A wrong label is reported as WRONG_GAIT with the label that happened in
    ``out[OUT_GAIT]`` and NaN for the state.
    """
    if gait == GAIT_R:
        return running_map(r, vy, alpha, model, tol, out, rec, count, t0, foot0, sample_dt)
    outcome = double_support_map(r, vy, alpha, model, tol, out, rec, count, t0, foot0, sample_dt)
    if outcome == SUCCESS and int(out[OUT_GAIT]) != gait:
        return fail(out, WRONG_GAIT, out[OUT_GAIT])
    return outcome


@njit(parallel=True, cache=True)
def map_elementwise(gait, r, vy, alpha, model, tol, out, outcome):
    """``gait`` step for each triple (r[i], vy[i], alpha[i]) [m, m/s, rad], in parallel."""
    n = r.shape[0]
    for i in prange(n):
        rec = np.empty((0, N_SAMPLE))
        count = np.zeros(1, dtype=np.int64)
        outcome[i] = gait_map(
            gait, r[i], vy[i], alpha[i], model, tol, out[i], rec, count, 0.0, 0.0, 0.0
        )


@njit(parallel=True, cache=True)
def sweep_running(r, vy, alphas, model, tol, out, outcome):
    """R_alpha for every point and angle: ``out`` (n_alpha, n_point, N_OUT).

    The first stance, from S to lift-off, does not depend on alpha, so it is
    integrated once per point and shared by every angle.
    """
    n_point = r.shape[0]
    n_alpha = alphas.shape[0]
    for j in prange(n_point):
        rec = np.empty((0, N_SAMPLE))
        scratch = np.empty((0, 5))
        count = np.zeros(1, dtype=np.int64)
        p = np.empty(N_CHART)
        chart_parameters(model, alphas[0], p)
        u = np.empty(4)
        u_lo = np.empty(4)
        first = section_state(r[j], vy[j], model, u)
        t_lo = 0.0
        if first == SUCCESS:
            first, t_lo, _, _ = stance_until_liftoff(
                u, p, tol, u_lo, scratch, 0.0, np.empty((0, SEGMENT_SIZE))
            )
        for i in range(n_alpha):
            if first != SUCCESS:
                outcome[i, j] = fail(out[i, j], first, GAIT_NONE)
                continue
            chart_parameters(model, alphas[i], p)
            outcome[i, j] = running_after_liftoff(
                u_lo, t_lo, model, p, tol, out[i, j], rec, count, 0.0, 0.0, 0.0
            )


#: Steps of the first stance kept for the angle sweep; a point needing more falls back.
MAX_SEGMENTS = 4096


@njit(cache=True)
def first_stance_segments(u, p, tol, segments, u_end):
    """Single stance from S until lift-off or failure, keeping every step's dense output.

    The swing foot is not looked at: its touchdown, which depends on alpha, is
    searched afterwards in the recorded steps by :func:`find_swing_touchdown`.
    Returns (outcome if no touchdown happens, end time [s], recorded steps).
    """
    outcome, t_end, _, n_seg = stance_until_liftoff(
        u, p, tol, u_end, np.empty((0, 5)), 0.0, segments
    )
    if outcome == SUCCESS:
        outcome = LIFTOFF_BEFORE_TOUCHDOWN
    return outcome, t_end, n_seg


@njit(cache=True)
def find_swing_touchdown(segments, n_seg, t_end, u_end, p, u_td):
    """First downward crossing of the touchdown height, ahead of the body, in recorded steps.

    The same test and root finder as the integrator's event location, applied to
    the stored dense output; returns (found, time of touchdown [s]).
    """
    height = p[P_REST_LENGTH] * p[P_SIN_ALPHA]
    y_old = np.empty(4)
    F = np.empty((7, 4))
    ytmp = np.empty(4)
    gtmp = np.empty(single_stance.N_GUARDS)
    for k in range(n_seg):
        t_old, h = load_segment(segments[k], y_old, F)
        g_lo = y_old[0] * np.sin(y_old[1]) - height
        if k + 1 < n_seg:
            r_hi = segments[k + 1, 2]
            th_hi = segments[k + 1, 3]
            rd_hi = segments[k + 1, 4]
            thd_hi = segments[k + 1, 5]
            frac_hi = 1.0
        else:
            r_hi = u_end[0]
            th_hi = u_end[1]
            rd_hi = u_end[2]
            thd_hi = u_end[3]
            frac_hi = min(max((t_end - t_old) / h, 0.0), 1.0)
        g_hi = r_hi * np.sin(th_hi) - height
        # rate of the guard (the body's vertical speed) depends on the state only
        rate_lo = y_old[2] * np.sin(y_old[1]) + y_old[0] * y_old[3] * np.cos(y_old[1])
        rate_hi = rd_hi * np.sin(th_hi) + r_hi * thd_hi * np.cos(th_hi)
        xtol = 1e-15 / h if h > 0.0 else 1e-15
        frac = crossing_in_step(
            CHART_SINGLE_STANCE,
            single_stance.SWING_TOUCHDOWN,
            -1,
            frac_hi,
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
        )
        if frac < 0.0:
            continue
        dense_eval(frac, y_old, F, u_td)
        if u_td[1] > HALF_PI:
            return True, t_old + frac * h
    return False, np.nan


@njit(parallel=True, cache=True)
def sweep_double_support(r, vy, alphas, model, tol, out, outcome):
    """D_alpha for every point and angle: ``out`` (n_alpha, n_point, N_OUT).

    The first stance does not depend on alpha until the swing foot lands, so it
    is integrated once per point with its dense output kept; each angle then
    only searches its touchdown in the stored steps and integrates the rest.
    """
    n_point = r.shape[0]
    n_alpha = alphas.shape[0]
    for j in prange(n_point):
        rec = np.empty((0, N_SAMPLE))
        count = np.zeros(1, dtype=np.int64)
        segments = np.empty((MAX_SEGMENTS, SEGMENT_SIZE))
        p = np.empty(N_CHART)
        chart_parameters(model, alphas[0], p)
        u = np.empty(4)
        u_end = np.empty(4)
        u_td = np.empty(4)
        first = section_state(r[j], vy[j], model, u)
        no_touchdown = first
        t_end = 0.0
        n_seg = 0
        if first == SUCCESS:
            no_touchdown, t_end, n_seg = first_stance_segments(u, p, tol, segments, u_end)
        fallback = n_seg >= MAX_SEGMENTS
        for i in range(n_alpha):
            if first != SUCCESS:
                outcome[i, j] = fail(out[i, j], first, GAIT_NONE)
                continue
            if fallback:
                outcome[i, j] = double_support_map(
                    r[j], vy[j], alphas[i], model, tol, out[i, j], rec, count, 0.0, 0.0, 0.0
                )
                continue
            chart_parameters(model, alphas[i], p)
            found, t_td = find_swing_touchdown(segments, n_seg, t_end, u_end, p, u_td)
            if not found:
                outcome[i, j] = fail(out[i, j], no_touchdown, GAIT_NONE)
                continue
            outcome[i, j] = double_support_after_touchdown(
                u_td, t_td, model, p, tol, out[i, j], rec, count, 0.0, 0.0, 0.0
            )


@njit(parallel=True, cache=True)
def constant_alpha_steps(gait, r, vy, alphas, model, tol, max_steps, steps):
    """Consecutive successful ``gait`` steps under each constant angle, capped at max_steps.

    ``steps`` (n_alpha, n_point) int16 is written for every point and angle.
    """
    n_point = r.shape[0]
    n_alpha = alphas.shape[0]
    for j in prange(n_point):
        rec = np.empty((0, N_SAMPLE))
        count = np.zeros(1, dtype=np.int64)
        out = np.empty(N_OUT)
        for i in range(n_alpha):
            rr = r[j]
            vv = vy[j]
            n = 0
            while n < max_steps:
                code = gait_map(gait, rr, vv, alphas[i], model, tol, out, rec, count, 0.0, 0.0, 0.0)
                if code != SUCCESS:
                    break
                rr = out[OUT_R]
                vv = out[OUT_VY]
                n += 1
            steps[i, j] = n
