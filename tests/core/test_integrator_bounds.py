"""Every loop of the integrator is bounded, rejected steps included (issue: huge ``atol`` hung).

The tolerances here are far outside what ``slipgait.Tolerances`` accepts, so the kernels are
called directly. The hazardous calls run in a subprocess with a timeout, so that a regression
fails the test instead of hanging the suite; the kernels are compiled (and cached) in this
process first, so the subprocess only loads them.
"""

import math
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import slipgait
from slipgait.core import layout, rk, sweeps
from slipgait.core.dense import SEGMENT_SIZE
from slipgait.core.maps import gait_map
from slipgait.core.outcomes import (
    CHART_SINGLE_STANCE,
    GAIT_GR,
    GAIT_R,
    GAIT_W,
    INTEGRATOR_FAILURE,
    LIFTOFF_BEFORE_TOUCHDOWN,
    SUCCESS,
)
from slipgait.core.section import chart_parameters

P = slipgait.Params()
R_HANG, VY_HANG, ALPHA_HANG = 0.9087020925540583, 0.0, 70.0  # the reported case (gait W)
#: Generous: the kernels are cached, one call takes milliseconds [s].
SUBPROCESS_TIMEOUT = 300


def _tol(rtol=1e-10, atol=1e-12, t_max=5.0, max_steps=100_000):
    tol = np.empty(layout.N_TOL)
    tol[layout.T_RTOL] = rtol
    tol[layout.T_ATOL] = atol
    tol[layout.T_MAX_CHART_TIME] = t_max
    tol[layout.T_MAX_STEPS] = max_steps
    tol[layout.T_METHOD] = layout.METHOD_DOP853
    tol[layout.T_EVENTS] = layout.EVENTS_DENSE
    return tol


def _step(gait, r, vy, alpha_deg, tol):
    out = np.empty(layout.N_OUT)
    rec = np.empty((0, layout.N_SAMPLE))
    count = np.zeros(1, dtype=np.int64)
    args = (r, vy, math.radians(alpha_deg), P.model_array(), tol, out, rec, count, 0.0, 0.0, 0.0)
    return gait_map(gait, *args), out


def test_normal_tolerances():
    """Compiles (and caches) the kernel; at normal tolerances the reported point is a plain
    failure of the model (the stance leg lifts off before the swing foot lands), and a
    nearby one a successful W step."""
    code, _ = _step(GAIT_W, R_HANG, VY_HANG, ALPHA_HANG, _tol())
    assert code == LIFTOFF_BEFORE_TOUCHDOWN
    code, out = _step(GAIT_W, 0.9575, 0.0, 72.05, _tol())
    assert code == SUCCESS and np.isfinite(out[layout.OUT_R])


@pytest.mark.parametrize("atol", [1e300, 1e100])
def test_huge_atol_returns_integrator_failure(atol):
    script = textwrap.dedent(
        f"""
        import sys
        sys.path.insert(0, {str(Path(__file__).parent)!r})
        from test_integrator_bounds import _step, _sweep_codes, _tol, R_HANG, VY_HANG, ALPHA_HANG
        for gait in ({GAIT_R}, {GAIT_W}, {GAIT_GR}):
            code, _ = _step(gait, R_HANG, VY_HANG, ALPHA_HANG, _tol(atol={atol!r}))
            print(gait, code)
        print("sweep", *_sweep_codes(_tol(atol={atol!r})))
        """
    )
    done = subprocess.run(
        [sys.executable, "-c", script],
        capture_output=True,
        text=True,
        timeout=SUBPROCESS_TIMEOUT,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    lines = done.stdout.split("\n")
    codes = dict(tuple(map(int, line.split())) for line in lines if line and line[0].isdigit())
    assert set(codes) == {GAIT_R, GAIT_W, GAIT_GR}
    assert codes[GAIT_W] == INTEGRATOR_FAILURE, done.stdout
    assert any(line.startswith("sweep") for line in lines), done.stdout


def _sweep_codes(tol):
    """Outcome codes of the parallel sweep kernels (both families) around the reported point."""
    r = np.array([R_HANG, 0.95, 0.9575])
    vy = np.array([VY_HANG, 0.1, 0.0])
    alphas = np.radians([60.0, 70.0, 72.05, 90.0])
    codes = set()
    for kernel in (sweeps.sweep_running, sweeps.sweep_double_support):
        out = np.empty((alphas.size, r.size, layout.N_OUT))
        outcome = np.empty((alphas.size, r.size), dtype=np.int64)
        kernel(r, vy, alphas, P.model_array(), tol, out, outcome)
        codes |= set(outcome.ravel().tolist())
    return sorted(codes)


def _integrate(u0, tol, samples=None, sample_dt=0.0):
    p = np.empty(layout.N_CHART)
    chart_parameters(P.model_array(), math.radians(70.0), p)
    active = np.ones(5, dtype=np.bool_)
    out_u = np.empty(4)
    samples = np.empty((0, rk.SAMPLE_COLUMNS)) if samples is None else samples
    segments = np.empty((0, SEGMENT_SIZE))
    res = rk.integrate_chart(
        CHART_SINGLE_STANCE, u0, p, active, tol, out_u, samples, sample_dt, segments
    )
    return res, out_u


def _section_start():
    return np.array([R_HANG, 0.5 * math.pi, 0.0, 1.15857911])


def test_rejections_are_counted():
    """Tolerances no step can meet: the rejections end the chart, not an endless loop."""
    (status, event, t, _, _), _ = _integrate(_section_start(), _tol(1e-30, 1e-30, max_steps=3))
    assert status == rk.TOO_MANY_REJECTIONS and event == -1 and t == 0.0
    (status, *_), _ = _integrate(_section_start(), _tol(1e-30, 1e-30))
    assert status in (rk.TOO_MANY_REJECTIONS, rk.TOO_MANY_STEPS, rk.STEP_UNDERFLOW)


def test_accepted_steps_are_counted():
    (status, event, t, _, _), out_u = _integrate(_section_start(), _tol(max_steps=2))
    assert status == rk.TOO_MANY_STEPS and event == -1 and t > 0.0
    assert np.all(np.isfinite(out_u))


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_non_finite_start_ends_the_chart(bad):
    u0 = _section_start()
    u0[3] = bad
    (status, event, t, n_samples, _), _ = _integrate(
        u0, _tol(), np.empty((10, rk.SAMPLE_COLUMNS)), 0.01
    )
    assert (status, event, t, n_samples) == (rk.NOT_FINITE, -1, 0.0, 0)


def test_nan_step_size_ends_the_chart():
    """A NaN tolerance makes the first step size NaN: the loop ends at once (it used to spin)."""
    (status, event, t, _, _), _ = _integrate(_section_start(), _tol(atol=math.nan))
    assert (status, event, t) == (rk.NOT_FINITE, -1, 0.0)
