"""Flight chart: ballistic motion, solved in closed form.

State ``u = (x, y, vx, vy)`` in Cartesian coordinates [m, m/s] (paper eq. 4).
The right-hand side and guards share the chart signature of
:mod:`slipgait.core.single_stance`; the maps never integrate flight, they use
:func:`touchdown_time` and :func:`state_at`.
"""

import numpy as np
from numba import njit

from .layout import P_GRAVITY, P_MASS, P_REST_LENGTH, P_SIN_ALPHA

# guard indices
TOUCHDOWN = 0  # y - r0 sin(alpha) downwards: the leg, held at alpha, touches the ground
GROUND = 1  # y downwards: the body hits the ground
N_GUARDS = 2

#: Direction in which each guard must cross zero to fire (+1 upwards, -1 downwards).
DIRECTIONS = np.array([-1, -1], dtype=np.int64)

# status of touchdown_time
FOUND = 0
APEX_BELOW_TOUCHDOWN = 1


@njit(cache=True)
def rhs(u, p, out):
    """Flight equations of motion (paper eq. 4) [SI units]."""
    out[0] = u[2]
    out[1] = u[3]
    out[2] = 0.0
    out[3] = -p[P_GRAVITY]


@njit(cache=True)
def guards(u, p, out):
    """Evaluate the flight guards at ``u`` into ``out`` [m]."""
    out[TOUCHDOWN] = u[1] - p[P_REST_LENGTH] * p[P_SIN_ALPHA]
    out[GROUND] = u[1]


@njit(cache=True)
def guard_rates(u, f, p, out):
    """Time derivative of every flight guard at ``u`` into ``out`` [m/s]."""
    out[TOUCHDOWN] = u[3]
    out[GROUND] = u[3]


@njit(cache=True)
def event_allowed(index, u, p):
    """Flight guards carry no extra condition."""
    return True


@njit(cache=True)
def energy(u, p):
    """Total mechanical energy [J] in flight (no spring is loaded)."""
    m = p[P_MASS]
    return 0.5 * m * (u[2] * u[2] + u[3] * u[3]) + m * p[P_GRAVITY] * u[1]


@njit(cache=True)
def to_cartesian(u, p, out):
    """Flight already is Cartesian: copy ``u`` into ``out``."""
    for i in range(4):
        out[i] = u[i]


@njit(cache=True)
def touchdown_time(y0, vy0, g, height):
    """Time [s] until the body falls through ``height`` [m], with a status code.

    A crossing upwards does not count (events fire in their direction only), so
    the falling root of ``y0 + vy0 t - g t^2 / 2 = height`` is returned; status
    :data:`APEX_BELOW_TOUCHDOWN` when the apex stays below ``height``.
    """
    discriminant = vy0 * vy0 + 2.0 * g * (y0 - height)
    if discriminant < 0.0:
        return APEX_BELOW_TOUCHDOWN, np.nan
    root = np.sqrt(discriminant)
    # falling root, written to avoid cancellation when vy0 < 0
    if vy0 >= 0.0:
        t = (vy0 + root) / g
    else:
        t = 2.0 * (y0 - height) / (root - vy0)
    if t < 0.0 or (t == 0.0 and vy0 >= 0.0):
        return APEX_BELOW_TOUCHDOWN, np.nan
    return FOUND, t


@njit(cache=True)
def state_at(u0, t, g, out):
    """Ballistic state ``out`` at time ``t`` [s] after ``u0 = (x, y, vx, vy)``."""
    out[0] = u0[0] + u0[2] * t
    out[1] = u0[1] + u0[3] * t - 0.5 * g * t * t
    out[2] = u0[2]
    out[3] = u0[3] - g * t
