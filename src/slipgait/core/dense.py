"""DOP853's 7th-order dense output: its construction, evaluation and storage.

After an accepted step, three more stages give the coefficients of a
polynomial that interpolates the solution over the step to 7th order (Hairer's
``dop853.f``, ``contd8``). Events are located on it and trajectory samples
read from it. A step's dense output can be stored as one row of a segment
buffer, so that guards that were not active can be searched later without
integrating again.
"""

from numba import njit

from .charts import chart_rhs
from .dop853 import N_STAGES, N_STAGES_EXTENDED, N_STATE, RK_A, RK_D
from .dop853_tableau import INTERPOLATOR_POWER

#: Coefficients of the dense-output polynomial (rows of ``F``).
N_DENSE = INTERPOLATOR_POWER

#: Row layout of a recorded step: t_old, h, y_old (N_STATE), F (N_DENSE x N_STATE).
SEGMENT_T_OLD = 0
SEGMENT_H = 1
SEGMENT_Y_OLD = 2
SEGMENT_F = SEGMENT_Y_OLD + N_STATE
SEGMENT_SIZE = SEGMENT_F + N_DENSE * N_STATE


@njit(cache=True)
def dense_coefficients(chart, h, y_old, y_new, f_new, K, p, F, ytmp):
    """Fill ``F`` (N_DENSE x n) with the dense-output coefficients of the last step.

    ``K`` holds the 13 stages of the step of size ``h`` [s] from ``y_old`` to
    ``y_new`` (``f_new = f(y_new)``); the three extra stages are written into
    ``K[13..15]``. ``ytmp`` is scratch.
    """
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
    """Dense output at the fraction ``theta`` in [0, 1] of the last step, into ``out``."""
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


@njit(cache=True)
def store_segment(row, t_old, h, y_old, F):
    """Write one accepted step's dense output into a segment row."""
    row[SEGMENT_T_OLD] = t_old
    row[SEGMENT_H] = h
    for i in range(N_STATE):
        row[SEGMENT_Y_OLD + i] = y_old[i]
    for q in range(N_DENSE):
        for i in range(N_STATE):
            row[SEGMENT_F + q * N_STATE + i] = F[q, i]


@njit(cache=True)
def load_segment(row, y_old, F):
    """Read a segment row back into ``y_old`` and ``F``; returns (t_old [s], h [s])."""
    for i in range(N_STATE):
        y_old[i] = row[SEGMENT_Y_OLD + i]
    for q in range(N_DENSE):
        for i in range(N_STATE):
            F[q, i] = row[SEGMENT_F + q * N_STATE + i]
    return row[SEGMENT_T_OLD], row[SEGMENT_H]
