"""Dispatch on the integration method code (``METHOD_*`` of :mod:`slipgait.core.layout`).

The driver loop (:mod:`slipgait.core.rk`) and event location
(:mod:`slipgait.core.events`) call these, so that one loop serves both
methods: DOP853 (:mod:`slipgait.core.dop853`, :mod:`slipgait.core.dense`),
the default, and RK45 (:mod:`slipgait.core.rk45`), the pair of MATLAB's
``ode45``. Any code other than ``METHOD_RK45`` means DOP853. Both methods
share the buffers sized for DOP853 (16 stages, 7 dense-output rows); RK45
uses the first 7 stages and 4 rows.
"""

from numba import njit

from . import dop853, rk45
from .dense import dense_coefficients
from .layout import METHOD_RK45


@njit(cache=True)
def method_initial_step(method, chart, t_span, y0, f0, p, rtol, atol, work, f1):
    """First step size [s] of ``method`` (Hairer's heuristic with the method's exponent)."""
    if method == METHOD_RK45:
        exponent = rk45.INITIAL_STEP_EXPONENT
    else:
        exponent = dop853.INITIAL_STEP_EXPONENT
    return dop853.initial_step(chart, t_span, y0, f0, p, rtol, atol, work, f1, exponent)


@njit(cache=True)
def method_step(method, chart, h, y, p, K, y_new, f_new, ytmp):
    """One step of ``method``; fills the stages ``K``, ``y_new`` and ``f_new = f(y_new)``."""
    if method == METHOD_RK45:
        rk45.rk45_step(chart, h, y, p, K, y_new, f_new, ytmp)
    else:
        dop853.rk_step(chart, h, y, p, K, y_new, f_new, ytmp)


@njit(cache=True)
def method_error_norm(method, h, y, y_new, K, rtol, atol, scale):
    """Scaled error of the last step of ``method`` (< 1: accept)."""
    if method == METHOD_RK45:
        return rk45.rk45_error_norm(h, y, y_new, K, rtol, atol, scale)
    return dop853.error_norm(h, y, y_new, K, rtol, atol, scale)


@njit(cache=True)
def method_rejection_factor(method, err):
    """Factor on the step size after a rejected step of ``method``."""
    if method == METHOD_RK45:
        return dop853.rejection_factor(err, rk45.ERROR_EXPONENT)
    return dop853.rejection_factor(err, dop853.ERROR_EXPONENT)


@njit(cache=True)
def method_acceptance_factor(method, err, after_rejection):
    """Factor on the step size after an accepted step of ``method``."""
    if method == METHOD_RK45:
        return dop853.acceptance_factor(err, after_rejection, rk45.ERROR_EXPONENT)
    return dop853.acceptance_factor(err, after_rejection, dop853.ERROR_EXPONENT)


@njit(cache=True)
def method_dense_coefficients(method, chart, h, y_old, y_new, f_new, K, p, F, ytmp):
    """Dense output ``F`` of the last accepted step of ``method`` (the form of ``dense_eval``)."""
    if method == METHOD_RK45:
        rk45.rk45_dense_coefficients(h, K, F)
    else:
        dense_coefficients(chart, h, y_old, y_new, f_new, K, p, F, ytmp)
