"""Batched and parallel drivers of the one-step maps.

Elementwise steps, the (angle x point) sweeps of R_alpha and D_alpha, which
integrate the alpha-independent first stance once per point, and the count of
consecutive steps under a constant angle (one chain per point and angle). Each
parallel kernel loops with ``prange`` and writes into caller-allocated arrays.
"""

import numpy as np
from numba import njit, prange

from . import single_stance
from .dense import N_DENSE, SEGMENT_SIZE, SEGMENT_Y_OLD, dense_eval, load_segment
from .dop853 import N_STATE
from .events import crossing_in_step, fraction_tolerance
from .layout import (
    EVENTS_STEP_ENDS,
    N_CHART,
    N_OUT,
    N_SAMPLE,
    OUT_R,
    OUT_VY,
    T_EVENTS,
)
from .one_step import (
    double_support_after_touchdown,
    double_support_map,
    gait_map,
    running_after_liftoff,
    stance_until_liftoff,
)
from .outcomes import CHART_SINGLE_STANCE, GAIT_NONE, LIFTOFF_BEFORE_TOUCHDOWN, SUCCESS
from .rk import SAMPLE_COLUMNS
from .section import HALF_PI, chart_parameters, fail, section_state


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
        scratch = np.empty((0, SAMPLE_COLUMNS))
        count = np.zeros(1, dtype=np.int64)
        p = np.empty(N_CHART)
        chart_parameters(model, alphas[0], p)
        u = np.empty(N_STATE)
        u_lo = np.empty(N_STATE)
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
        u, p, tol, u_end, np.empty((0, SAMPLE_COLUMNS)), 0.0, segments
    )
    if outcome == SUCCESS:
        outcome = LIFTOFF_BEFORE_TOUCHDOWN
    return outcome, t_end, n_seg


@njit(cache=True)
def find_swing_touchdown(segments, n_seg, t_end, u_end, p, u_td, step_ends):
    """First downward crossing of the touchdown height, ahead of the body, in recorded steps.

    The same test, event rule (``step_ends``: sign changes at step ends only) and
    root finder as the integrator's event location, applied to the stored dense
    output; returns (found, time of touchdown [s]).
    """
    y_old = np.empty(N_STATE)
    F = np.empty((N_DENSE, N_STATE))
    ytmp = np.empty(N_STATE)
    gtmp = np.empty(single_stance.N_GUARDS)
    for k in range(n_seg):
        t_old, h = load_segment(segments[k], y_old, F)
        g_lo = single_stance.swing_clearance(y_old[0], y_old[1], p)
        if k + 1 < n_seg:
            # the next step starts where this one ends
            r_hi = segments[k + 1, SEGMENT_Y_OLD]
            th_hi = segments[k + 1, SEGMENT_Y_OLD + 1]
            rd_hi = segments[k + 1, SEGMENT_Y_OLD + 2]
            thd_hi = segments[k + 1, SEGMENT_Y_OLD + 3]
            frac_hi = 1.0
        else:
            r_hi = u_end[0]
            th_hi = u_end[1]
            rd_hi = u_end[2]
            thd_hi = u_end[3]
            frac_hi = min(max((t_end - t_old) / h, 0.0), 1.0)
        g_hi = single_stance.swing_clearance(r_hi, th_hi, p)
        # rate of the guard (the body's vertical speed) depends on the state only
        rate_lo = single_stance.vertical_speed(y_old[0], y_old[1], y_old[2], y_old[3])
        rate_hi = single_stance.vertical_speed(r_hi, th_hi, rd_hi, thd_hi)
        xtol = fraction_tolerance(h)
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
            step_ends,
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
        u = np.empty(N_STATE)
        u_end = np.empty(N_STATE)
        u_td = np.empty(N_STATE)
        first = section_state(r[j], vy[j], model, u)
        no_touchdown = first
        t_end = 0.0
        n_seg = 0
        if first == SUCCESS:
            no_touchdown, t_end, n_seg = first_stance_segments(u, p, tol, segments, u_end)
        fallback = n_seg >= MAX_SEGMENTS
        step_ends = int(tol[T_EVENTS]) == EVENTS_STEP_ENDS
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
            found, t_td = find_swing_touchdown(segments, n_seg, t_end, u_end, p, u_td, step_ends)
            if not found:
                outcome[i, j] = fail(out[i, j], no_touchdown, GAIT_NONE)
                continue
            outcome[i, j] = double_support_after_touchdown(
                u_td, t_td, model, p, tol, out[i, j], rec, count, 0.0, 0.0, 0.0
            )


@njit(parallel=True, cache=True)
def constant_alpha_chains(gait, r, vy, alpha, model, tol, max_steps, steps):
    """Consecutive successful ``gait`` steps from each (r[i], vy[i]) under its own alpha[i].

    One chain per triple, so that the chains of many angles and points share one
    parallel loop (a caller shuffles them to spread long chains over the threads).
    ``steps`` (n,) int16 is written for every triple, capped at ``max_steps`` (0 is
    allowed: nothing is simulated).
    """
    n = r.shape[0]
    for i in prange(n):
        rec = np.empty((0, N_SAMPLE))
        count = np.zeros(1, dtype=np.int64)
        out = np.empty(N_OUT)
        rr = r[i]
        vv = vy[i]
        k = 0
        while k < max_steps:
            code = gait_map(gait, rr, vv, alpha[i], model, tol, out, rec, count, 0.0, 0.0, 0.0)
            if code != SUCCESS:
                break
            rr = out[OUT_R]
            vv = out[OUT_VY]
            k += 1
        steps[i] = k
