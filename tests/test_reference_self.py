"""Checks of the independent reference (tests/reference.py) on its own.

These do not touch ``slipgait``: they establish that the reference itself conserves energy,
locates its events on the zero sets of the guards with the right directions, honours the
time-reversal symmetry of the SLIP, and that its Cartesian vector field is the paper's polar
one (so the reference is a check of the polar formulation, not a copy of it).
"""

import math

import numpy as np
import pytest
from reference import (
    CODE,
    HARD_CASES,
    TABLE_I,
    RefParams,
    mechanical_energy,
    reference_gait_step,
    reference_step,
)
from scipy.optimize import brentq


def _disk_points(p: RefParams, n: int, seed: int) -> list[tuple[float, float, float]]:
    """Uniform random (r, vy) in the energy disk (strictly inside) with alphas in [55, 90]."""
    rng = np.random.default_rng(seed)
    rho = 0.999 * p.L * np.sqrt(rng.random(n))
    phi = 2.0 * math.pi * rng.random(n)
    r, vy = p.from_hat(rho * np.cos(phi), rho * np.sin(phi))
    alpha = 55.0 + 35.0 * rng.random(n)
    return [(float(a), float(b), float(c)) for a, b, c in zip(r, vy, alpha, strict=True)]


@pytest.fixture(scope="module")
def sample():
    """About 200 reference steps at Table I (both families), plus a soft-leg set."""
    out = []
    for fam in ("R", "D"):
        for r, vy, alpha in _disk_points(TABLE_I, 80, seed=11):
            out.append((TABLE_I, fam, r, vy, alpha, reference_step(fam, r, vy, alpha)))
    soft = RefParams(k=2000.0)
    for fam in ("R", "D"):
        for r, vy, alpha in _disk_points(soft, 20, seed=12):
            out.append((soft, fam, r, vy, alpha, reference_step(fam, r, vy, alpha, soft)))
    return out


def test_sample_reaches_many_outcomes(sample):
    reached = {res.outcome_name for *_, res in sample}
    expected = {
        "success",
        "fell",
        "moved_backwards",
        "liftoff_before_touchdown",
        "liftoff_before_section",
        "no_touchdown",
        "outside_stance_domain",
    }
    assert expected <= reached, f"missing {expected - reached}"


def test_energy_conserved_along_reference(sample):
    """Relative energy drift below 1e-10 along every chart and at every switch."""
    checked = 0
    for p, fam, r, vy, alpha, res in sample:
        if not res.charts:
            continue
        checked += 1
        assert res.energy_drift / p.energy < 1e-10, (fam, r, vy, alpha, res.energy_drift)
        assert res.energy_error <= res.energy_drift
    assert checked > 100


def test_events_on_guard_zero_with_direction(sample):
    """Every located event has guard ~ 0 and crosses in its stated direction."""
    n_events = 0
    for _p, fam, r, vy, alpha, res in sample:
        for ev in res.events:
            n_events += 1
            assert abs(ev.guard) < 1e-11, (fam, r, vy, alpha, ev)
            assert np.sign(ev.rate) == ev.direction, (fam, r, vy, alpha, ev)
    assert n_events > 300


def test_event_chain_is_consistent(sample):
    """Charts follow one another: end of one = start of the next, and the switches are right."""
    for p, fam, _r, _vy, alpha, res in sample:
        if not res.ok:
            continue
        names = [ev.name for ev in res.events]
        if fam == "R":
            assert names == ["liftoff", "touchdown", "section"]
            assert [c.kind for c in res.charts] == ["single", "flight", "single"]
            # flight touchdown at the touchdown height, falling
            td = res.events[1]
            assert td.state[1] == pytest.approx(p.r0 * math.sin(math.radians(alpha)), abs=1e-12)
            assert td.state[3] < 0.0
        else:
            assert names == ["touchdown", "back_liftoff", "section"]
            assert [c.kind for c in res.charts] == ["single", "double", "single"]
            assert res.gait == ("W" if res.touchdown_rdot < 0 else "GR")
        for a, b in zip(res.charts[:-1], res.charts[1:], strict=True):
            assert a.t_end == b.t_start
        # on S: the mass is above the final foot, moving forward, with the energy of the start
        final = res.events[-1].state
        assert final[0] == pytest.approx(res.charts[-1].feet[0], abs=1e-12)
        assert res.vx > 0.0
        assert res.vx == pytest.approx(p.vx_from_energy(res.r, res.vy), rel=1e-9)
        assert res.step_length == pytest.approx(final[0], abs=1e-12)


def test_step_time_matches_dense_output(sample):
    """The step time is the sum of chart durations, and the dense output ends on S."""
    for _p, _fam, _r, _vy, _alpha, res in sample:
        if not res.ok:
            continue
        assert res.step_time == pytest.approx(sum(c.t_end - c.t_start for c in res.charts))
        last = res.charts[-1]
        end = last.sol(last.t_end - last.t_start)
        assert end[0] - last.feet[0] == pytest.approx(0.0, abs=1e-12)


def _symmetric_alpha(fam: str, r: float, lo: float, hi: float) -> float:
    """alpha in [lo, hi] [deg] where the step from (r, vy=0) lands on vy=0 (brentq)."""

    def vy_image(alpha):
        res = reference_step(fam, r, 0.0, alpha)
        assert res.ok, (fam, r, alpha, res.outcome_name)
        return res.vy

    return brentq(vy_image, lo, hi, xtol=1e-13, rtol=1e-15)


@pytest.mark.parametrize(
    ("fam", "r", "lo", "hi"),
    [("R", 0.8825, 81.0, 82.0), ("R", 0.87, 84.5, 85.5), ("D", 0.9575, 71.5, 72.5)],
)
def test_time_reversal_symmetry(fam, r, lo, hi):
    """(r, 0) -> (r', 0) under alpha implies (r', 0) -> (r, 0) under the mirrored angle.

    Reversing time and mirroring x maps a trajectory S -> S into one S -> S; a state on S
    with vy = 0 is its own mirror image. The old leg's take-off becomes the new leg's
    touchdown, at beta = asin(y_takeoff / r0).
    """
    alpha = _symmetric_alpha(fam, r, lo, hi)
    fwd = reference_step(fam, r, 0.0, alpha)
    assert abs(fwd.vy) < 1e-10
    beta = math.degrees(math.asin(fwd.liftoff_height / TABLE_I.r0))
    back = reference_step(fam, fwd.r, 0.0, beta)
    assert back.ok, back.outcome_name
    assert back.r == pytest.approx(r, abs=1e-9)
    assert back.vy == pytest.approx(0.0, abs=1e-9)
    assert back.step_time == pytest.approx(fwd.step_time, abs=1e-9)
    assert back.step_length == pytest.approx(fwd.step_length, abs=1e-9)
    if fam == "D":
        # the mirrored W/GR label follows the front leg's rdot at the back-leg take-off
        assert back.gait in ("W", "GR")
    # the mirrored take-off is the forward touchdown
    assert math.degrees(math.asin(back.liftoff_height / TABLE_I.r0)) == pytest.approx(
        alpha, abs=1e-8
    )


def _polar_accel_single(r, th, rd, thd, p):
    """Paper eq. (5): (r'', theta'')."""
    rdd = p.k / p.m * (p.r0 - r) + r * thd**2 - p.g * math.sin(th)
    thdd = -(2.0 * rd * thd + p.g * math.cos(th)) / r
    return rdd, thdd


def _polar_accel_double(r, th, rd, thd, x_to, p):
    """Paper eqs. (6)-(7): (r'', theta'') with the back foot x_to behind the front foot."""
    r_to = math.sqrt(r**2 + x_to**2 - 2.0 * r * x_to * math.cos(th))
    c = 1.0 - p.r0 / r_to
    rdd = p.k / p.m * ((p.r0 - r) + c * (x_to * math.cos(th) - r)) + r * thd**2 - p.g * math.sin(th)
    thdd = -(p.k / p.m * c * x_to * math.sin(th) + 2.0 * rd * thd + p.g * math.cos(th)) / r
    return rdd, thdd


def _cartesian_to_polar_accel(s, a, foot):
    """(r'', theta'') of the polar chart about ``foot`` from a Cartesian state and acceleration."""
    x, y, vx, vy = s
    ax, ay = a
    dx = x - foot
    r = math.hypot(dx, y)
    th = math.atan2(y, -dx)  # mass at (-r cos th, r sin th)
    er = (-math.cos(th), math.sin(th))
    et = (math.sin(th), math.cos(th))
    rd = vx * er[0] + vy * er[1]
    thd = (vx * et[0] + vy * et[1]) / r
    rdd = ax * er[0] + ay * er[1] + r * thd**2
    thdd = (ax * et[0] + ay * et[1] - 2.0 * rd * thd) / r
    return r, th, rd, thd, rdd, thdd


def test_cartesian_field_equals_paper_polar_equations():
    """The reference's vector-force field is the paper's polar s- and d-chart (eqs. 5-7)."""
    from reference import _make_rhs

    p = TABLE_I
    rng = np.random.default_rng(5)
    for _ in range(200):
        front = 0.3 + 0.2 * rng.random()
        back = front - (0.2 + 0.8 * rng.random())
        s = (rng.uniform(back, front + 0.3), rng.uniform(0.6, 1.0), rng.normal(), rng.normal())
        a1 = _make_rhs((front,), p)(0.0, s)[2:]
        r, th, rd, thd, rdd, thdd = _cartesian_to_polar_accel(s, a1, front)
        assert (rdd, thdd) == pytest.approx(_polar_accel_single(r, th, rd, thd, p), rel=1e-10)
        a2 = _make_rhs((back, front), p)(0.0, s)[2:]
        r, th, rd, thd, rdd, thdd = _cartesian_to_polar_accel(s, a2, front)
        expected = _polar_accel_double(r, th, rd, thd, front - back, p)
        assert (rdd, thdd) == pytest.approx(expected, rel=1e-10, abs=1e-9)


def test_energy_function_matches_section_formula():
    """Paper eq. (9) on S equals the reference's Cartesian energy, and the hat disk is exact."""
    p = TABLE_I
    for r, vy, _ in _disk_points(p, 50, seed=3):
        vx = p.vx_from_energy(r, vy)
        assert mechanical_energy((0.0, r, vx, vy), (0.0,), p) == pytest.approx(p.energy, rel=1e-14)
        rh, vyh = p.to_hat(r, vy)
        assert rh**2 + vyh**2 + (vx / p.omega) ** 2 == pytest.approx(p.L**2, rel=1e-12)


def test_start_point_codes():
    """Invalid and outside-domain starts are decided before any integration."""
    p = TABLE_I
    assert reference_step("R", math.nan, 0.0, 70.0).outcome == CODE["invalid_state"]
    assert reference_step("D", 0.95, math.inf, 70.0).outcome == CODE["invalid_state"]
    r_out, vy_out = p.from_hat(1.01 * p.L, 0.0)
    assert reference_step("R", float(r_out), float(vy_out), 70.0).outcome == CODE["invalid_state"]
    r_in, vy_in = p.from_hat(0.9 * p.L, 0.0)  # r_hat = 0.078 > r0 - mg/k = 0.052
    assert float(r_in) > p.r0
    res = reference_step("D", float(r_in), float(vy_in), 70.0)
    assert res.outcome == CODE["outside_stance_domain"]


def test_time_limit_and_wrong_gait_labels():
    """A short chart time limit is reported as time_limit; W/GR mislabels as wrong_gait."""
    res = reference_step("D", 0.9575, 0.0, 72.0, t_max=0.05)
    assert res.outcome == CODE["time_limit"]
    code_w, res = reference_gait_step("W", 0.9575, 0.0, 72.0)
    code_gr, _ = reference_gait_step("GR", 0.9575, 0.0, 72.0)
    assert res.ok
    assert {code_w, code_gr} == {CODE["success"], CODE["wrong_gait"]}


@pytest.mark.parametrize(("energy", "gait", "r", "vy", "alpha", "excursion"), HARD_CASES)
def test_hard_cases_independent_of_step_size(energy, gait, r, vy, alpha, excursion):
    """With 1 ms steps no excursion can hide inside a step: same outcome and events."""
    p = RefParams(energy=energy)
    code, free = reference_gait_step(gait, r, vy, alpha, p)
    code_small, small = reference_gait_step(gait, r, vy, alpha, p, max_step=1e-3)
    assert code == code_small, excursion
    assert [e.name for e in free.events] == [e.name for e in small.events]
    for a, b in zip(free.events, small.events, strict=True):
        assert a.t == pytest.approx(b.t, abs=1e-9)


@pytest.mark.parametrize(
    ("fam", "r", "lo", "hi"), [("R", 0.8825, 78.0, 78.5), ("D", 0.9575, 73.0, 73.5)]
)
def test_boundary_rule_flags_outcome_boundaries(fam, r, lo, hi):
    """Bisecting alpha onto an outcome boundary ends in cases flagged as near the boundary."""
    code_lo = reference_step(fam, r, 0.0, lo).outcome
    code_hi = reference_step(fam, r, 0.0, hi).outcome
    assert code_lo != code_hi
    assert not reference_step(fam, r, 0.0, lo).near_boundary()
    for _ in range(45):
        mid = 0.5 * (lo + hi)
        if reference_step(fam, r, 0.0, mid).outcome == code_lo:
            lo = mid
        else:
            hi = mid
    assert hi - lo < 1e-10
    assert reference_step(fam, r, 0.0, lo).near_boundary()
    assert reference_step(fam, r, 0.0, hi).near_boundary()
