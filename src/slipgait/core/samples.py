"""Trajectory samples of a step: integrator samples turned into global Cartesian rows.

``rec`` (n, N_SAMPLE) is the caller's buffer, ``count[0]`` the rows written so
far; rows beyond the buffer are dropped. Columns: ``S_*`` of
:mod:`slipgait.core.layout`.
"""

import numpy as np
from numba import njit

from . import double_stance, flight, single_stance
from .dop853 import N_STATE
from .layout import (
    P_GRAVITY,
    S_BACK_FOOT,
    S_CHART,
    S_ENERGY,
    S_FOOT,
    S_TIME,
    S_VX,
    S_VY,
    S_X,
    S_Y,
)
from .outcomes import CHART_DOUBLE_STANCE, CHART_FLIGHT


@njit(cache=True)
def append_sample(rec, count, t, x, y, vx, vy, chart, energy, foot, back_foot):
    """Append one global sample (layout ``S_*``) to ``rec`` if it has room; ``count[0]`` rows."""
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
    u = np.empty(N_STATE)
    xy = np.empty(N_STATE)
    for i in range(n):
        for j in range(N_STATE):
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
    """Samples of the closed-form flight from ``start = (x, y, vx, vy)`` (relative to foot_old).

    Stops when ``rec`` is full, so that the loop is bounded by the buffer.
    """
    s = np.empty(N_STATE)
    t = sample_dt
    while t < duration and count[0] < rec.shape[0]:
        flight.state_at(start, t, p[P_GRAVITY], s)
        e = flight.energy(s, p)
        append_sample(
            rec, count, t0 + t, foot_old + s[0], s[1], s[2], s[3], CHART_FLIGHT, e, np.nan, np.nan
        )
        t += sample_dt
