"""Double stance chart: both legs on the ground.

State ``u = (r, theta, rdot, thetadot)`` in polar coordinates about the front
(newest) foot, exactly as the single stance chart; the back foot lies the
distance ``x_TO`` (``p[P_FEET_DISTANCE]``) behind the front foot, and the back
leg length is ``r_TO = sqrt(r^2 + x_TO^2 - 2 r x_TO cos theta)`` (paper eqs. 7-8).
Signatures as in :mod:`slipgait.core.single_stance`.
"""

import numpy as np
from numba import njit

from .layout import P_FEET_DISTANCE, P_GRAVITY, P_MASS, P_REST_LENGTH, P_STIFFNESS

# The state is in the same polar coordinates about the front foot as single stance's,
# so its Cartesian form is the same function.
from .single_stance import to_cartesian as to_cartesian

HALF_PI = 0.5 * np.pi

# guard indices
BACK_LIFTOFF = 0  # r_TO - r0 upwards: the back leg leaves the ground (back to single stance)
FRONT_LIFTOFF = 1  # r - r0 upwards: forbidden, the front leg would leave the ground
SECTION = 2  # theta - pi/2 upwards: forbidden, the section is reached in double stance
GROUND = 3  # y downwards: the body hits the ground
BACKWARDS = 4  # vx downwards: the body moves backwards
N_GUARDS = 5

#: Direction in which each guard must cross zero to fire (+1 upwards, -1 downwards).
DIRECTIONS = np.array([1, 1, 1, -1, -1], dtype=np.int64)


@njit(cache=True)
def back_leg_length(r, theta, x_to):
    """Length of the back leg r_TO [m] (paper eq. 8)."""
    return np.sqrt(r * r + x_to * x_to - 2.0 * r * x_to * np.cos(theta))


@njit(cache=True)
def rhs(u, p, out):
    """Double stance equations of motion (paper eq. 7) [SI units]."""
    r, theta, rdot, thetadot = u[0], u[1], u[2], u[3]
    k_over_m = p[P_STIFFNESS] / p[P_MASS]
    g = p[P_GRAVITY]
    r0 = p[P_REST_LENGTH]
    x_to = p[P_FEET_DISTANCE]
    s = np.sin(theta)
    c = np.cos(theta)
    back_factor = 1.0 - r0 / back_leg_length(r, theta, x_to)
    out[0] = rdot
    out[1] = thetadot
    out[2] = k_over_m * ((r0 - r) + back_factor * (x_to * c - r)) + r * thetadot * thetadot - g * s
    out[3] = -(k_over_m * back_factor * x_to * s + 2.0 * rdot * thetadot + g * c) / r


@njit(cache=True)
def guards(u, p, out):
    """Evaluate every double stance guard at ``u`` into ``out`` [m, rad, m/s]."""
    r, theta, rdot, thetadot = u[0], u[1], u[2], u[3]
    s = np.sin(theta)
    c = np.cos(theta)
    r0 = p[P_REST_LENGTH]
    out[BACK_LIFTOFF] = back_leg_length(r, theta, p[P_FEET_DISTANCE]) - r0
    out[FRONT_LIFTOFF] = r - r0
    out[SECTION] = theta - HALF_PI
    out[GROUND] = r * s
    out[BACKWARDS] = -rdot * c + r * thetadot * s


@njit(cache=True)
def guard_rates(u, f, p, out):
    """Time derivative of every guard at ``u``, where ``f = rhs(u)``, into ``out``."""
    r, theta, rdot, thetadot = u[0], u[1], u[2], u[3]
    s = np.sin(theta)
    c = np.cos(theta)
    x_to = p[P_FEET_DISTANCE]
    out[BACK_LIFTOFF] = (r * rdot - x_to * (rdot * c - r * thetadot * s)) / back_leg_length(
        r, theta, x_to
    )
    out[FRONT_LIFTOFF] = rdot
    out[SECTION] = thetadot
    out[GROUND] = rdot * s + r * thetadot * c
    out[BACKWARDS] = (
        -f[2] * c + 2.0 * rdot * thetadot * s + r * f[3] * s + r * thetadot * thetadot * c
    )


@njit(cache=True)
def event_allowed(index, u, p):
    """Double stance guards carry no extra condition."""
    return True


@njit(cache=True)
def energy(u, p):
    """Total mechanical energy [J] of a double stance state (both springs)."""
    r, theta, rdot, thetadot = u[0], u[1], u[2], u[3]
    m = p[P_MASS]
    k = p[P_STIFFNESS]
    r0 = p[P_REST_LENGTH]
    front = r0 - r
    back = r0 - back_leg_length(r, theta, p[P_FEET_DISTANCE])
    kinetic = 0.5 * m * (rdot * rdot + r * r * thetadot * thetadot)
    potential = m * p[P_GRAVITY] * r * np.sin(theta) + 0.5 * k * (front * front + back * back)
    return kinetic + potential
