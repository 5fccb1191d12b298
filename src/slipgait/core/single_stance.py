"""Single stance chart: one spring leg on the ground.

State ``u = (r, theta, rdot, thetadot)`` in polar coordinates about the stance
foot: ``r`` [m] is the leg length, ``theta`` [rad] the leg angle from the
horizontal growing clockwise, the mass at ``(-r cos theta, r sin theta)``
relative to the foot (paper eq. 5).

Every chart module exposes the same kernel signatures:
``rhs(u, p, out)``, ``guards(u, p, out)``, ``guard_rates(u, f, p, out)`` (the
guards' time derivatives, ``f = rhs(u)``), ``event_allowed(index, u, p)``,
``energy(u, p)`` and ``to_cartesian(u, p, out)``, with ``p`` the chart
parameter vector of :mod:`slipgait.core.layout`.
"""

import numpy as np
from numba import njit

from .layout import P_GRAVITY, P_MASS, P_REST_LENGTH, P_SIN_ALPHA, P_STIFFNESS

HALF_PI = 0.5 * np.pi

# guard indices
LIFTOFF = 0  # r - r0, crossing upwards: the leg reaches its rest length
SECTION = 1  # theta - pi/2, crossing upwards: the leg is vertical (the section S)
GROUND = 2  # y = r sin(theta), crossing downwards: the body hits the ground
BACKWARDS = 3  # vx, crossing downwards: the body starts moving backwards
SWING_TOUCHDOWN = 4  # r sin(theta) - r0 sin(alpha), downwards with theta > pi/2
N_GUARDS = 5

#: Direction in which each guard must cross zero to fire (+1 upwards, -1 downwards).
DIRECTIONS = np.array([1, 1, -1, -1, -1], dtype=np.int64)


@njit(cache=True)
def rhs(u, p, out):
    """Single stance equations of motion (paper eq. 5) [SI units]."""
    r, theta, rdot, thetadot = u[0], u[1], u[2], u[3]
    k_over_m = p[P_STIFFNESS] / p[P_MASS]
    g = p[P_GRAVITY]
    out[0] = rdot
    out[1] = thetadot
    out[2] = k_over_m * (p[P_REST_LENGTH] - r) + r * thetadot * thetadot - g * np.sin(theta)
    out[3] = -(2.0 * rdot * thetadot + g * np.cos(theta)) / r


@njit(cache=True)
def swing_clearance(r, theta, p):
    """Height of the body above the swing foot's touchdown height [m], the guard SWING_TOUCHDOWN.

    ``r sin(theta) - r0 sin(alpha)``; the angle sweeps evaluate it on recorded steps too.
    """
    return r * np.sin(theta) - p[P_REST_LENGTH] * p[P_SIN_ALPHA]


@njit(cache=True)
def vertical_speed(r, theta, rdot, thetadot):
    """Vertical speed of the body [m/s]: the rate of the guards GROUND and SWING_TOUCHDOWN."""
    return rdot * np.sin(theta) + r * thetadot * np.cos(theta)


@njit(cache=True)
def guards(u, p, out):
    """Evaluate every single stance guard at ``u`` into ``out`` [m, rad, m/s]."""
    r, theta, rdot, thetadot = u[0], u[1], u[2], u[3]
    s = np.sin(theta)
    c = np.cos(theta)
    out[LIFTOFF] = r - p[P_REST_LENGTH]
    out[SECTION] = theta - HALF_PI
    out[GROUND] = r * s
    out[BACKWARDS] = -rdot * c + r * thetadot * s
    out[SWING_TOUCHDOWN] = swing_clearance(r, theta, p)


@njit(cache=True)
def guard_rates(u, f, p, out):
    """Time derivative of every guard at ``u``, where ``f = rhs(u)``, into ``out``."""
    r, theta, rdot, thetadot = u[0], u[1], u[2], u[3]
    s = np.sin(theta)
    c = np.cos(theta)
    height_rate = vertical_speed(r, theta, rdot, thetadot)
    out[LIFTOFF] = rdot
    out[SECTION] = thetadot
    out[GROUND] = height_rate
    out[BACKWARDS] = (
        -f[2] * c + 2.0 * rdot * thetadot * s + r * f[3] * s + r * thetadot * thetadot * c
    )
    out[SWING_TOUCHDOWN] = height_rate


@njit(cache=True)
def event_allowed(index, u, p):
    """Extra condition of a guard: the swing foot lands only ahead of the body."""
    if index == SWING_TOUCHDOWN:
        return u[1] > HALF_PI
    return True


@njit(cache=True)
def energy(u, p):
    """Total mechanical energy [J] of a single stance state."""
    r, theta, rdot, thetadot = u[0], u[1], u[2], u[3]
    m = p[P_MASS]
    stretch = p[P_REST_LENGTH] - r
    kinetic = 0.5 * m * (rdot * rdot + r * r * thetadot * thetadot)
    return kinetic + m * p[P_GRAVITY] * r * np.sin(theta) + 0.5 * p[P_STIFFNESS] * stretch * stretch


@njit(cache=True)
def to_cartesian(u, p, out):
    """Position relative to the stance foot and velocity: ``out = (x, y, vx, vy)`` [m, m/s]."""
    r, theta, rdot, thetadot = u[0], u[1], u[2], u[3]
    s = np.sin(theta)
    c = np.cos(theta)
    out[0] = -r * c
    out[1] = r * s
    out[2] = -rdot * c + r * thetadot * s
    out[3] = rdot * s + r * thetadot * c


@njit(cache=True)
def from_cartesian(x, y, vx, vy, out):
    """Polar state about a foot at the origin from the relative position and velocity."""
    r = np.sqrt(x * x + y * y)
    theta = np.arctan2(y, -x)
    s = np.sin(theta)
    c = np.cos(theta)
    out[0] = r
    out[1] = theta
    out[2] = -vx * c + vy * s
    out[3] = (vx * s + vy * c) / r
