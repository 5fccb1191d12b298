"""One RK45 step (Dormand-Prince 5(4)): the stages, the error norm, step-size control, dense output.

The pair of MATLAB's ``ode45`` (Shampine & Reichelt 1997) with the tableau of
:mod:`slipgait.core.rk45_tableau`. The choices that MATLAB and SciPy make
differently follow SciPy's ``solve_ivp(method="RK45")``, so that the package
can be tested against it: the error of a step is the RMS norm of ``h * sum_j
E[j] K[j]`` scaled by ``atol + rtol * max(|y|, |y_new|)`` (ode45 takes the max
norm against ``rtol`` with the threshold ``atol / rtol``), the next step is
scaled by ``SAFETY * err**(-1/5)`` within [MIN_FACTOR, MAX_FACTOR] (DOP853's controller,
:func:`slipgait.core.dop853.acceptance_factor`, with this exponent) with no
growth right after a rejection, and the first step comes from the same
heuristic as DOP853's (:func:`slipgait.core.dop853.initial_step`, exponent
1/5; ode45 has its own).

What ode45 does otherwise (Shampine & Reichelt 1997; not reproduced): its
first step is ``min(hmax, t_span, 0.8 rtol**(1/5) / max|f0 / max(|y0|,
atol/rtol)|)``; after a rejection it shrinks h by ``max(0.1, 0.8 (rtol /
err)**(1/5))`` the first time and halves it after that, and after an accepted
step it grows h by at most 5 (safety 0.8); its default ``MaxStep`` is a tenth
of the time span; it writes 4 interpolated output points per step (Refine),
which change the output, not the steps or the events. These shift the steps,
and so the images, by amounts of the order of the tolerances, but not the event
rule: ode45 also looks for sign changes of event functions between step ends
only and locates the root on the same interpolant.

The dense output is Shampine's quartic continuous extension, rewritten in the
nested basis that :func:`slipgait.core.dense.dense_eval` evaluates (the
higher rows zero), so that event location, samples and recorded steps work
unchanged for both methods.
"""

import numpy as np
from numba import njit

from . import rk45_tableau as tableau
from .dop853 import explicit_rk_step

N_STAGES = tableau.N_STAGES
N_STAGES_EXTENDED = tableau.N_STAGES_EXTENDED

# Copies as contiguous float64 arrays: numba freezes global arrays into the compiled code.
RK45_A = np.ascontiguousarray(tableau.A, dtype=np.float64)
RK45_B = np.ascontiguousarray(tableau.B, dtype=np.float64)
RK45_E = np.ascontiguousarray(tableau.E, dtype=np.float64)
RK45_P = np.ascontiguousarray(tableau.P, dtype=np.float64)

#: -1 / (order of the error estimator + 1): the exponent of the step-size factor.
ERROR_EXPONENT = -1.0 / (tableau.ERROR_ESTIMATOR_ORDER + 1)
#: Exponent of the starting step heuristic, 1 / (order of the error estimator + 1).
INITIAL_STEP_EXPONENT = 1.0 / (tableau.ERROR_ESTIMATOR_ORDER + 1)


@njit(cache=True)
def rk45_step(chart, h, y, p, K, y_new, f_new, ytmp):
    """One RK45 step of size ``h`` [s] from ``y`` (with ``K[0] = f(y)``).

    Fills the stages ``K[1..5]``, the 5th-order solution ``y_new``, and
    ``f_new = f(y_new)``, which is also stored as ``K[6]`` (first same as last).
    """
    explicit_rk_step(RK45_A, RK45_B, chart, h, y, p, K, y_new, f_new, ytmp)


@njit(cache=True)
def rk45_error_norm(h, y, y_new, K, rtol, atol, scale):
    """RMS norm of the scaled error of the last step (< 1: accept); ``inf`` if not finite.

    The scale ``atol + rtol * max(|y|, |y_new|)`` is written into ``scale``;
    a NaN error is returned as it is and rejects the step too.
    """
    n = y.shape[0]
    for i in range(n):
        if not np.isfinite(y_new[i]):
            return np.inf
    total = 0.0
    for i in range(n):
        scale[i] = atol + rtol * max(abs(y[i]), abs(y_new[i]))
        acc = 0.0
        for j in range(N_STAGES_EXTENDED):
            acc += RK45_E[j] * K[j, i]
        q = h * acc / scale[i]
        total += q * q
    return np.sqrt(total / n)


@njit(cache=True)
def rk45_dense_coefficients(h, K, F):
    """Fill ``F`` with Shampine's quartic dense output of the last step, in the nested basis.

    With ``q_k = h * sum_j K[j] P[j, k-1]`` the interpolant is ``y_old + q_1
    theta + q_2 theta^2 + q_3 theta^3 + q_4 theta^4``; written as
    ``theta (F0 + (1 - theta) (F1 + theta (F2 + (1 - theta) F3)))``, the form of
    :func:`slipgait.core.dense.dense_eval`, its coefficients are F0 = q1 + q2 +
    q3 + q4, F1 = -(q2 + q3 + q4), F2 = -(q3 + 2 q4), F3 = q4; the rows beyond
    are zero. No extra stages are needed.
    """
    n = K.shape[1]
    for i in range(n):
        q1 = 0.0
        q2 = 0.0
        q3 = 0.0
        q4 = 0.0
        for j in range(N_STAGES_EXTENDED):
            kj = K[j, i]
            q1 += RK45_P[j, 0] * kj
            q2 += RK45_P[j, 1] * kj
            q3 += RK45_P[j, 2] * kj
            q4 += RK45_P[j, 3] * kj
        q1 *= h
        q2 *= h
        q3 *= h
        q4 *= h
        F[0, i] = q1 + q2 + q3 + q4
        F[1, i] = -(q2 + q3 + q4)
        F[2, i] = -(q3 + 2.0 * q4)
        F[3, i] = q4
        for q in range(4, F.shape[0]):
            F[q, i] = 0.0
