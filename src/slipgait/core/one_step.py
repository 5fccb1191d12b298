"""One-step maps on the section S: R_alpha, D_alpha, and a step of one gait.

``R_alpha`` (running) and ``D_alpha`` (double support, which is a walking step W
or a grounded-running step GR depending on the sign of the stance leg's radial
speed at the swing foot's touchdown), as the paper defines them, each written as
its phases (stances integrated by :func:`slipgait.core.rk.integrate_chart`,
flight in closed form). Every kernel takes floats and arrays, writes into
caller-allocated buffers and returns an integer outcome code from
:mod:`slipgait.core.outcomes`; none raises.
"""

import numpy as np
from numba import njit

from . import double_stance, flight, single_stance
from .dense import SEGMENT_SIZE
from .dop853 import N_STATE
from .layout import (
    N_CHART,
    OUT_GAIT,
    P_COS_ALPHA,
    P_FEET_DISTANCE,
    P_GRAVITY,
    P_REST_LENGTH,
    P_SIN_ALPHA,
    T_MAX_CHART_TIME,
)
from .outcomes import (
    CHART_DOUBLE_STANCE,
    CHART_SINGLE_STANCE,
    FELL,
    FRONT_LIFTOFF_IN_DOUBLE_STANCE,
    GAIT_GR,
    GAIT_NONE,
    GAIT_R,
    GAIT_W,
    LIFTOFF_BEFORE_SECTION,
    LIFTOFF_BEFORE_TOUCHDOWN,
    MOVED_BACKWARDS,
    NO_TOUCHDOWN,
    SECTION_IN_DOUBLE_STANCE,
    SUCCESS,
    TIME_LIMIT,
    WRONG_GAIT,
)
from .rk import EVENT, SAMPLE_COLUMNS, integrate_chart
from .samples import append_sample, emit_flight_samples, emit_stance_samples
from .section import (
    HALF_PI,
    chart_parameters,
    fail,
    finish_on_section,
    integration_outcome,
    section_state,
    touchdown_state,
)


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
    lo = np.empty(N_STATE)
    single_stance.to_cartesian(u_liftoff, p, lo)
    if lo[2] < 0.0:
        return fail(out, MOVED_BACKWARDS, GAIT_NONE)
    status, t_flight = flight.touchdown_time(lo[1], lo[3], g, r0 * p[P_SIN_ALPHA])
    if status != flight.FOUND:
        return fail(out, NO_TOUCHDOWN, GAIT_NONE)
    if t_flight > tol[T_MAX_CHART_TIME]:
        return fail(out, TIME_LIMIT, GAIT_NONE)
    td = np.empty(N_STATE)
    flight.state_at(lo, t_flight, g, td)
    if sampling:
        emit_flight_samples(lo, t_flight, p, t0 + t_liftoff, foot0, sample_dt, rec, count)
    foot_new = foot0 + td[0] + r0 * p[P_COS_ALPHA]
    u = np.empty(N_STATE)
    touchdown_state(td[2], td[3], p, u)
    t_touchdown = t_liftoff + t_flight
    if u[1] >= HALF_PI:
        # alpha = 90 deg: the leg lands vertical, so touchdown is already on S
        if sampling:
            xy = np.empty(N_STATE)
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
    scratch = np.empty((rec.shape[0], SAMPLE_COLUMNS))
    u_end = np.empty(N_STATE)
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
    u = np.empty(N_STATE)
    outcome = section_state(r, vy, model, u)
    if outcome != SUCCESS:
        return fail(out, outcome, GAIT_NONE)
    scratch = np.empty((rec.shape[0], SAMPLE_COLUMNS))
    u_lo = np.empty(N_STATE)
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
    u = np.empty(N_STATE)
    outcome = section_state(r, vy, model, u)
    if outcome != SUCCESS:
        return fail(out, outcome, GAIT_NONE)
    sampling = rec.shape[0] > 0
    scratch = np.empty((rec.shape[0], SAMPLE_COLUMNS))

    # single stance until the swing foot touches down
    active = np.zeros(single_stance.N_GUARDS, dtype=np.bool_)
    active[single_stance.LIFTOFF] = True
    active[single_stance.GROUND] = True
    active[single_stance.BACKWARDS] = True
    active[single_stance.SWING_TOUCHDOWN] = True
    u_td = np.empty(N_STATE)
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
    scratch = np.empty((rec.shape[0], SAMPLE_COLUMNS))
    r0 = p[P_REST_LENGTH]
    gait = GAIT_W if u_td[2] < 0.0 else GAIT_GR

    # double stance about the new front foot
    xy = np.empty(N_STATE)
    single_stance.to_cartesian(u_td, p, xy)
    x_to = r0 * p[P_COS_ALPHA] - u_td[0] * np.cos(u_td[1])
    p[P_FEET_DISTANCE] = x_to
    foot_new = foot0 + x_to
    u2 = np.empty(N_STATE)
    touchdown_state(xy[2], xy[3], p, u2)
    active2 = np.ones(double_stance.N_GUARDS, dtype=np.bool_)
    u_lo = np.empty(N_STATE)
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
    u_end = np.empty(N_STATE)
    outcome, t3, n = stance_until_section(u_lo, p, tol, u_end, scratch, sample_dt)
    if sampling:
        emit_stance_samples(
            scratch, n, CHART_SINGLE_STANCE, p, t0 + t1 + t2, foot_new, np.nan, rec, count
        )
    if outcome != SUCCESS:
        return fail(out, outcome, gait)
    return finish_on_section(u_end, model, p, t1 + t2 + t3, x_to, gait, out)


# ---------------------------------------------------------------- one gait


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
