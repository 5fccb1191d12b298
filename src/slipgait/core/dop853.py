"""One DOP853 step: the stages, the error norm and the step-size control.

The tableau is the package's own (:mod:`slipgait.core.dop853_tableau`); the
step-size control is Hairer's (Solving ODEs I, II.4): the error of a step is
the DOP853 blend of its 5th- and 3rd-order estimators, and the next step is
scaled by ``SAFETY * err**(-1/8)`` within [MIN_FACTOR, MAX_FACTOR].
"""

import numpy as np
from numba import njit

from . import dop853_tableau as tableau
from .charts import chart_rhs

#: Length of the state of every stance chart (r, theta, rdot, thetadot).
N_STATE = 4
N_STAGES = tableau.N_STAGES
N_STAGES_EXTENDED = tableau.N_STAGES_EXTENDED

# Copies as contiguous float64 arrays: numba freezes global arrays into the compiled code.
RK_A = np.ascontiguousarray(tableau.A, dtype=np.float64)
RK_B = np.ascontiguousarray(tableau.B, dtype=np.float64)
RK_C = np.ascontiguousarray(tableau.C, dtype=np.float64)
RK_E3 = np.ascontiguousarray(tableau.E3, dtype=np.float64)
RK_E5 = np.ascontiguousarray(tableau.E5, dtype=np.float64)
RK_D = np.ascontiguousarray(tableau.D, dtype=np.float64)

#: Step-size control: safety factor and bounds of the factor between steps.
SAFETY = 0.9
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0
#: -1 / (order of the error estimator + 1).
ERROR_EXPONENT = -1.0 / 8.0
#: Weight of the 3rd-order estimator in DOP853's error blend.
E3_WEIGHT = 0.01

#: Rounding unit used for the step-size floor and the root finder's tolerance.
ROUNDOFF = 2.2e-16
#: A step below ``STEP_FLOOR_ULPS * ROUNDOFF * max(|t|, STEP_FLOOR_TIME)`` underflows.
STEP_FLOOR_ULPS = 10.0
STEP_FLOOR_TIME = 1e-3  # [s]

#: Exponent of the starting step heuristic for DOP853, 1 / (order of the error estimator + 1).
INITIAL_STEP_EXPONENT = 1.0 / 8.0

# Constants of the starting step heuristic (Hairer's dop853.f, hinit).
INITIAL_SMALL_NORM = 1e-5
INITIAL_FALLBACK_STEP = 1e-6  # [s]
INITIAL_TINY_NORM = 1e-15


@njit(cache=True)
def rms_norm(v, scale):
    """Root-mean-square norm of ``v / scale``."""
    total = 0.0
    for i in range(v.shape[0]):
        q = v[i] / scale[i]
        total += q * q
    return np.sqrt(total / v.shape[0])


@njit(cache=True)
def initial_step(chart, t_span, y0, f0, p, rtol, atol, work, f1, exponent):
    """Hairer's starting step-size heuristic (Solving ODEs I, II.4) [s].

    ``exponent`` is 1 / (order of the method's error estimator + 1)
    (:data:`INITIAL_STEP_EXPONENT` for DOP853). ``work`` and ``f1`` are scratch
    buffers of the state's length.
    """
    n = y0.shape[0]
    scale = work
    for i in range(n):
        scale[i] = atol + rtol * abs(y0[i])
    d0 = rms_norm(y0, scale)
    d1 = rms_norm(f0, scale)
    if d0 < INITIAL_SMALL_NORM or d1 < INITIAL_SMALL_NORM:
        h0 = INITIAL_FALLBACK_STEP
    else:
        h0 = 0.01 * d0 / d1
    h0 = min(h0, t_span)
    y1 = np.empty(n)
    for i in range(n):
        y1[i] = y0[i] + h0 * f0[i]
    chart_rhs(chart, y1, p, f1)
    d2 = 0.0
    for i in range(n):
        q = (f1[i] - f0[i]) / scale[i]
        d2 += q * q
    d2 = np.sqrt(d2 / n) / h0
    if d1 <= INITIAL_TINY_NORM and d2 <= INITIAL_TINY_NORM:
        h1 = max(INITIAL_FALLBACK_STEP, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** exponent
    return min(100.0 * h0, h1, t_span)


@njit(cache=True)
def step_floor(t):
    """Smallest step [s] the integrator takes at chart time ``t`` [s]."""
    return STEP_FLOOR_ULPS * ROUNDOFF * max(abs(t), STEP_FLOOR_TIME)


@njit(cache=True)
def explicit_rk_step(a, b, chart, h, y, p, K, y_new, f_new, ytmp):
    """One step of the explicit Runge-Kutta tableau ``(a, b)`` of size ``h`` [s] from ``y``.

    ``K[0]`` holds ``f(y)``. Fills the stages ``K[1..s-1]`` (``s = len(b)``), the
    solution ``y_new`` and ``f_new = f(y_new)``, also stored as ``K[s]`` (first
    same as last). Both methods' steps are this one with their own tableau.
    """
    n = y.shape[0]
    n_stages = b.shape[0]
    for s in range(1, n_stages):
        for i in range(n):
            acc = 0.0
            for j in range(s):
                acc += a[s, j] * K[j, i]
            ytmp[i] = y[i] + h * acc
        chart_rhs(chart, ytmp, p, K[s])
    for i in range(n):
        acc = 0.0
        for j in range(n_stages):
            acc += b[j] * K[j, i]
        y_new[i] = y[i] + h * acc
    chart_rhs(chart, y_new, p, f_new)
    for i in range(n):
        K[n_stages, i] = f_new[i]


@njit(cache=True)
def rk_step(chart, h, y, p, K, y_new, f_new, ytmp):
    """One DOP853 step of size ``h`` [s] from ``y`` (with ``K[0] = f(y)``).

    Fills the stages ``K[1..11]``, the 8th-order solution ``y_new``, and
    ``f_new = f(y_new)``, which is also stored as ``K[12]`` (first same as last).
    """
    explicit_rk_step(RK_A, RK_B, chart, h, y, p, K, y_new, f_new, ytmp)


@njit(cache=True)
def error_norm(h, y, y_new, K, rtol, atol, scale):
    """Scaled error of the last step (< 1: accept); ``inf`` if ``y_new`` is not finite.

    DOP853's blend of the 5th- and 3rd-order estimators, with the scale
    ``atol + rtol * max(|y|, |y_new|)`` per component (written into ``scale``).
    A NaN error (NaN stages) is returned as it is and rejects the step too.
    """
    n = y.shape[0]
    for i in range(n):
        if not np.isfinite(y_new[i]):
            return np.inf
    e5 = 0.0
    e3 = 0.0
    for i in range(n):
        scale[i] = atol + rtol * max(abs(y[i]), abs(y_new[i]))
        acc5 = 0.0
        acc3 = 0.0
        for j in range(N_STAGES + 1):
            acc5 += RK_E5[j] * K[j, i]
            acc3 += RK_E3[j] * K[j, i]
        err5 = acc5 / scale[i]
        err3 = acc3 / scale[i]
        e5 += err5 * err5
        e3 += err3 * err3
    if e5 == 0.0 and e3 == 0.0:
        return 0.0
    return abs(h) * e5 / np.sqrt((e5 + E3_WEIGHT * e3) * n)


@njit(cache=True)
def rejection_factor(err, exponent):
    """Factor on the step size after a rejected step of error ``err`` (>= 1, inf or NaN).

    ``exponent`` is -1 / (order of the method's error estimator + 1)
    (:data:`ERROR_EXPONENT` for DOP853).
    """
    if err != err:
        return MIN_FACTOR
    return max(MIN_FACTOR, SAFETY * err**exponent)


@njit(cache=True)
def acceptance_factor(err, after_rejection, exponent):
    """Factor on the step size after an accepted step of error ``err`` (< 1).

    ``exponent`` as in :func:`rejection_factor`. No growth right after a
    rejection (Hairer's rule against oscillating steps; SciPy's RK45 does the same).
    """
    if err == 0.0:
        factor = MAX_FACTOR
    else:
        factor = min(MAX_FACTOR, SAFETY * err**exponent)
    if after_rejection:
        factor = min(1.0, factor)
    return factor
