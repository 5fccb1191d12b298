"""The package's own RK45 (Dormand-Prince 5(4)) tableau against SciPy's, bit for bit.

Also: one kernel step, its error norm and its dense output (rewritten in the nested
basis of ``dense_eval``) against SciPy's ``RK45`` class on the same problem.
"""

import math

import numpy as np
import pytest
from scipy.integrate import RK45

import slipgait
from slipgait.core import layout, methods, rk45, rk45_tableau
from slipgait.core.dense import N_DENSE, dense_eval
from slipgait.core.dop853 import N_STAGES_EXTENDED as DOP853_STAGES
from slipgait.core.outcomes import CHART_SINGLE_STANCE
from slipgait.core.section import chart_parameters
from slipgait.core.single_stance import rhs


@pytest.mark.parametrize("name", ["A", "B", "C", "E", "P"])
def test_tableau_equals_scipy_bitwise(name):
    ours = getattr(rk45_tableau, name)
    theirs = np.asarray(getattr(RK45, name), dtype=np.float64)
    assert ours.dtype == np.float64 and ours.shape == theirs.shape
    assert np.array_equal(ours.view(np.uint64), theirs.view(np.uint64))


def test_sizes_and_order():
    assert rk45_tableau.N_STAGES == RK45.n_stages
    assert rk45_tableau.ERROR_ESTIMATOR_ORDER == RK45.error_estimator_order
    # the shared buffers are sized for DOP853 and hold RK45's stages and dense rows
    assert rk45_tableau.N_STAGES_EXTENDED <= DOP853_STAGES
    assert rk45_tableau.INTERPOLATOR_POWER <= N_DENSE
    # consistency: rows of A sum to C, weights sum to 1, the error weights to 0
    t = rk45_tableau
    np.testing.assert_allclose(t.A.sum(axis=1), t.C, atol=1e-15)
    assert math.isclose(t.B.sum(), 1.0, abs_tol=1e-15)
    assert abs(t.E.sum()) < 1e-15


def _problem():
    p = np.empty(layout.N_CHART)
    chart_parameters(slipgait.Params().model_array(), math.radians(68.0), p)
    y0 = np.array([0.95, 0.5 * math.pi, 0.3, 1.1])

    def fun(t, y):
        out = np.empty(4)
        rhs(y, p, out)
        return out

    return p, y0, fun


def test_step_and_dense_output_match_scipy():
    p, y0, fun = _problem()
    solver = RK45(fun, 0.0, y0, 1.0, rtol=1e-6, atol=1e-8)
    h = solver.h_abs
    K = np.zeros((DOP853_STAGES, 4))
    K[0] = fun(0.0, y0)
    y_new, f_new, ytmp, scale = np.empty(4), np.empty(4), np.empty(4), np.empty(4)
    rk45.rk45_step(CHART_SINGLE_STANCE, h, y0, p, K, y_new, f_new, ytmp)
    err = rk45.rk45_error_norm(h, y0, y_new, K, 1e-6, 1e-8, scale)
    solver.step()
    assert solver.t == h  # the first step was accepted in SciPy too
    assert err < 1.0
    np.testing.assert_allclose(y_new, solver.y, rtol=1e-15, atol=1e-15)
    F = np.empty((N_DENSE, 4))
    rk45.rk45_dense_coefficients(h, K, F)
    dense = solver.dense_output()
    out = np.empty(4)
    for theta in (0.0, 0.1, 0.37, 0.5, 0.9, 1.0):
        dense_eval(theta, y0, F, out)
        np.testing.assert_allclose(out, dense(theta * h), rtol=1e-14, atol=1e-15)


def test_initial_step_matches_scipy():
    p, y0, fun = _problem()
    for t_span in (1.0, 5.0, 1e-3):
        solver = RK45(fun, 0.0, y0, t_span, rtol=1e-6, atol=1e-8)
        h = methods.method_initial_step(
            layout.METHOD_RK45,
            CHART_SINGLE_STANCE,
            t_span,
            y0,
            fun(0.0, y0),
            p,
            1e-6,
            1e-8,
            np.empty(4),
            np.empty(4),
        )
        assert math.isclose(h, solver.h_abs, rel_tol=1e-13)
