"""The section S and the pieces every one-step map shares.

The section point (r, vy) as a stance state, the chart parameters for an angle
of attack, the touchdown of a new leg, and the writing of a step's result or
failure into the caller's ``out`` buffer (layout ``OUT_*`` of
:mod:`slipgait.core.layout`).
"""

import numpy as np
from numba import njit

from . import single_stance
from .layout import (
    M_ENERGY,
    M_GRAVITY,
    M_MASS,
    M_REST_LENGTH,
    M_STIFFNESS,
    N_OUT,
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
)
from .outcomes import INTEGRATOR_FAILURE, INVALID_STATE, OUTSIDE_STANCE_DOMAIN, SUCCESS, TIME_LIMIT
from .rk import TIME_LIMIT as RK_TIME_LIMIT

HALF_PI = 0.5 * np.pi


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
