"""Physical invariants of the public kernels (``slipgait.step``, ``sweep``, ``trajectory``).

No reference integrator here: energy conservation (recomputed from the sampled states and
foot positions, not read from the kernel), event guards at every chart switch and failure,
the first-crossing rule (no guard crossed earlier in its chart), the time-reversal symmetry
of the SLIP, and the reachability of every outcome code.
"""

import math

import numpy as np
import pytest
from reference import HARD_CASES
from scipy.optimize import brentq

import slipgait

P = slipgait.Params()
CODE = {name: i for i, name in enumerate(slipgait.OUTCOME_NAMES)}
FLIGHT, SINGLE, DOUBLE = 0, 1, 2
GUARD_TOL = 1e-9  # [m] or [m/s]: an event located to the kernels' accuracy
ENERGY_RTOL = 1e-9  # the model chapter: energy conserved to 1e-9 relative


def _energy(traj, i, p, chart=None):
    """Energy [J] of sample i with the legs of ``chart`` (default: the sample's own chart)."""
    chart = int(traj.chart[i]) if chart is None else chart
    x, y, vx, vy = traj.x[i], traj.y[i], traj.vx[i], traj.vy[i]
    e = 0.5 * p.m * (vx**2 + vy**2) + p.m * p.g * y
    if chart in (SINGLE, DOUBLE):
        e += 0.5 * p.k * (p.r0 - math.hypot(x - traj.foot[i], y)) ** 2
    if chart == DOUBLE:
        e += 0.5 * p.k * (p.r0 - math.hypot(x - traj.back_foot[i], y)) ** 2
    return e


def _leg(traj, i, foot):
    return math.hypot(traj.x[i] - foot, traj.y[i])


def _leg_rate(traj, i, foot):
    dx, y = traj.x[i] - foot, traj.y[i]
    return (dx * traj.vx[i] + y * traj.vy[i]) / math.hypot(dx, y)


def _sweep_cases():
    """(gait, r, vy, alpha) of successful and failed steps at Table I from a coarse sweep."""
    rng = np.random.default_rng(4)
    n = 300
    rho = 0.98 * P.L * np.sqrt(rng.random(n))
    phi = 2 * math.pi * rng.random(n)
    r, vy = P.from_hat(rho * np.cos(phi), rho * np.sin(phi))
    alphas = np.linspace(56.0, 89.0, 12)
    out = slipgait.sweep(r, vy, alphas, params=P)
    picked: dict[tuple[str, int], list] = {}
    for gait in ("R", "W", "GR"):
        view = slipgait.gait_view(out, gait)
        for ia, ip in zip(*np.nonzero(np.ones_like(view["outcome"], dtype=bool)), strict=True):
            code = int(view["outcome"][ia, ip])
            if code in (CODE["outside_stance_domain"], CODE["wrong_gait"]):
                continue
            bucket = picked.setdefault((gait, code), [])
            if len(bucket) < (10 if code == 0 else 4):
                bucket.append((gait, float(r[ip]), float(vy[ip]), float(alphas[ia])))
    return [c for bucket in picked.values() for c in bucket]


@pytest.fixture(scope="module")
def trajectories():
    """Single-step trajectories of every gait and outcome, plus a few multi-step ones."""
    out = []
    for gait, r, vy, alpha in _sweep_cases():
        out.append((gait, [alpha], slipgait.trajectory(r, vy, [alpha], gait, params=P)))
    for gait, r, alpha in (("W", 0.9575, 72.05), ("GR", 0.97, 63.45), ("R", 0.8825, 81.25)):
        alphas = [alpha] * 4
        out.append((gait, alphas, slipgait.trajectory(r, 0.0, alphas, gait, params=P)))
    return out


def test_trajectory_set_covers_outcomes(trajectories):
    codes = {traj.steps[-1].outcome for _, _, traj in trajectories}
    for name in (
        "success",
        "moved_backwards",
        "liftoff_before_touchdown",
        "liftoff_before_section",
        "front_liftoff_in_double_stance",
        "section_in_double_stance",
        "no_touchdown",
    ):
        assert CODE[name] in codes, name
    assert max(len(traj.steps) for _, _, traj in trajectories) >= 3


def test_energy_conserved_along_trajectories(trajectories):
    """|E(t) - E| / E < 1e-9 at every sample of every chart (energy recomputed here)."""
    worst = 0.0
    for gait, alphas, traj in trajectories:
        for i in range(len(traj.t)):
            err = abs(_energy(traj, i, P) - P.energy) / P.energy
            worst = max(worst, err)
            assert err < ENERGY_RTOL, (gait, alphas, i, traj.t[i], int(traj.chart[i]), err)
        assert np.allclose(traj.energy, P.energy, rtol=ENERGY_RTOL, atol=0)
    assert worst > 0.0  # the check is live: energies are not copied constants


def test_energy_continuous_across_switches(trajectories):
    """At a switch the state is continuous and the energy is the same in both charts.

    This is the statement that a new leg is placed at exactly r0 and an old leg leaves at
    exactly r0 (no spring energy appears or disappears).
    """
    n = 0
    for gait, alphas, traj in trajectories:
        for i in np.nonzero(np.diff(traj.chart))[0]:
            before, after = int(traj.chart[i]), int(traj.chart[i + 1])
            where = (gait, alphas, float(traj.t[i]), before, after)
            n += 1
            if traj.t[i + 1] == traj.t[i]:  # the switch sample is repeated in both charts
                np.testing.assert_allclose(_state(traj, i), _state(traj, i + 1), rtol=0, atol=1e-14)
                e_old, e_new = _energy(traj, i, P), _energy(traj, i + 1, P)
            else:  # one exact sample; the other chart is flight (no loaded leg)
                assert FLIGHT in (before, after), where
                j = _switch_index(traj, i, before, after)
                e_old, e_new = _energy(traj, j, P), _energy(traj, j, P, FLIGHT)
            assert abs(e_new - e_old) < ENERGY_RTOL * P.energy, where
    assert n > 50


def _state(traj, i):
    return np.array([traj.x[i], traj.y[i], traj.vx[i], traj.vy[i]])


def _is_exact_switch(traj, i, before, after):
    """True if sample i (else i + 1) is the switch instant (for non-repeated switches)."""
    if before == SINGLE and after == FLIGHT:
        return abs(_leg(traj, i, traj.foot[i]) - P.r0) < abs(_leg(traj, i + 1, traj.foot[i]) - P.r0)
    if before == FLIGHT and after == SINGLE:
        return abs(_leg(traj, i, traj.foot[i + 1]) - P.r0) < abs(
            _leg(traj, i + 1, traj.foot[i + 1]) - P.r0
        )
    return True


def _switch_index(traj, i, before, after):
    return i if _is_exact_switch(traj, i, before, after) else i + 1


def _step_of_sample(traj, j):
    """Index of the step a sample belongs to (section indices split the steps)."""
    return int(np.searchsorted(traj.section_index, j, side="right")) - 1


def test_guards_zero_at_switches_with_direction(trajectories):
    """Every chart switch sits on its guard's zero set and crosses in the stated direction."""
    counts = dict.fromkeys(("liftoff", "touchdown_R", "touchdown_D", "back_liftoff"), 0)
    for gait, alphas, traj in trajectories:
        for i in np.nonzero(np.diff(traj.chart))[0]:
            before, after = int(traj.chart[i]), int(traj.chart[i + 1])
            j = _switch_index(traj, i, before, after)
            alpha = math.radians(alphas[min(_step_of_sample(traj, j), len(alphas) - 1)])
            where = (gait, alphas, float(traj.t[j]), before, after)
            if (before, after) == (SINGLE, FLIGHT):
                counts["liftoff"] += 1
                foot = traj.foot[i]
                assert abs(_leg(traj, j, foot) - P.r0) < GUARD_TOL, where
                assert _leg_rate(traj, j, foot) > 0.0, where
            elif (before, after) in ((FLIGHT, SINGLE), (SINGLE, DOUBLE)):
                counts["touchdown_R" if before == FLIGHT else "touchdown_D"] += 1
                new_foot = traj.foot[i + 1]
                assert abs(traj.y[j] - P.r0 * math.sin(alpha)) < GUARD_TOL, where
                assert traj.vy[j] < 0.0, where
                assert abs(new_foot - traj.x[j] - P.r0 * math.cos(alpha)) < GUARD_TOL, where
                assert abs(_leg(traj, j, new_foot) - P.r0) < GUARD_TOL, where
                if after == DOUBLE:
                    assert traj.back_foot[i + 1] == traj.foot[i], where
                    assert traj.x[j] > traj.foot[i], where  # theta > pi/2 on the old leg
            elif (before, after) == (DOUBLE, SINGLE):
                counts["back_liftoff"] += 1
                back = traj.back_foot[i]
                assert abs(_leg(traj, j, back) - P.r0) < GUARD_TOL, where
                assert _leg_rate(traj, j, back) > 0.0, where
                assert traj.foot[i + 1] == traj.foot[i], where
            else:
                pytest.fail(f"unexpected switch {before} -> {after} at {where}")
    assert all(v >= 10 for v in counts.values()), counts


def test_sections_on_guard_zero(trajectories):
    """Each crossing of S: single stance, mass over the stance foot, moving forward."""
    n = 0
    for gait, alphas, traj in trajectories:
        for j in traj.section_index[1:]:
            n += 1
            assert traj.chart[j] == SINGLE
            assert abs(traj.x[j] - traj.foot[j]) < GUARD_TOL, (gait, alphas, j)
            assert traj.vx[j] > 0.0
        for k, j in enumerate(traj.section_index[1:]):
            assert traj.steps[k].ok
            assert traj.t[j] - traj.t[traj.section_index[k]] == pytest.approx(
                traj.steps[k].step_time, abs=1e-12
            )
            assert abs(traj.y[j] - traj.steps[k].r) < GUARD_TOL
            assert abs(traj.vy[j] - traj.steps[k].vy) < GUARD_TOL
    assert n >= 30


def test_failure_events_on_guard_zero(trajectories):
    """A failed step ends on the zero set of the guard of its failure."""
    seen = set()
    for gait, alphas, traj in trajectories:
        last = traj.steps[-1]
        if last.ok:
            continue
        j = len(traj.t) - 1
        where = (gait, alphas, last.outcome_name, float(traj.t[j]))
        name = last.outcome_name
        seen.add(name)
        if name == "moved_backwards":
            assert abs(traj.vx[j]) < GUARD_TOL, where
        elif name in ("liftoff_before_touchdown", "liftoff_before_section"):
            assert abs(_leg(traj, j, traj.foot[j]) - P.r0) < GUARD_TOL, where
            assert _leg_rate(traj, j, traj.foot[j]) > 0.0, where
        elif name == "front_liftoff_in_double_stance":
            assert traj.chart[j] == DOUBLE, where
            assert abs(_leg(traj, j, traj.foot[j]) - P.r0) < GUARD_TOL, where
            assert _leg_rate(traj, j, traj.foot[j]) > 0.0, where
        elif name == "section_in_double_stance":
            assert traj.chart[j] == DOUBLE, where
            assert abs(traj.x[j] - traj.foot[j]) < GUARD_TOL, where
            assert traj.vx[j] > 0.0, where
    assert {"moved_backwards", "liftoff_before_touchdown", "liftoff_before_section"} <= seen


def _check_first_crossing(gait, alphas, traj, p):
    """Assert that inside each chart no sample is already past one of the chart's events."""
    n = len(traj.t)
    for j in range(n):
        c = int(traj.chart[j])
        where = (gait, alphas, p.energy, j, float(traj.t[j]), c)
        assert traj.vx[j] > -GUARD_TOL, ("vx < 0", where)
        assert traj.y[j] > 0.0, ("y <= 0", where)
        if c in (SINGLE, DOUBLE):
            assert _leg(traj, j, traj.foot[j]) < p.r0 + GUARD_TOL, ("leg > r0", where)
        if c == DOUBLE:
            assert _leg(traj, j, traj.back_foot[j]) < p.r0 + GUARD_TOL, ("back leg > r0", where)
            assert traj.x[j] < traj.foot[j] + GUARD_TOL, ("passed S in double stance", where)
    if gait == "R":
        return
    # D: the touchdown height is crossed downwards only at the touchdown
    for k, s0 in enumerate(traj.section_index):
        if k >= len(alphas):
            break
        h = p.r0 * math.sin(math.radians(alphas[k]))
        stop = next((j for j in range(s0, n) if traj.chart[j] != SINGLE), n)
        g = traj.y[s0:stop] - h
        down = np.nonzero((g[:-1] > 0) & (g[1:] <= 0))[0]
        ok = len(down) == 0 or (stop < n and down[0] == len(g) - 2)
        assert ok, ("below the touchdown height without touchdown", gait, alphas, p.energy, k)


def test_no_guard_crossed_before_its_event(trajectories):
    """First-crossing rule: inside each chart no sample is already past an event.

    In stance every loaded leg is at most r0 long and the body moves forward; before the
    swing-leg touchdown of D the body does not go from above to below the touchdown height;
    the stance foot is not passed in double stance.
    """
    for gait, alphas, traj in trajectories:
        _check_first_crossing(gait, alphas, traj, P)


@pytest.mark.parametrize(("energy", "gait", "r", "vy", "alpha", "excursion"), HARD_CASES)
def test_short_guard_excursions_are_events(energy, gait, r, vy, alpha, excursion):
    """A guard that crosses zero and comes back within a few ms is still an event.

    A kernel that steps over the excursion reports a later event (or none) with the body
    already past the earlier one: a leg longer than r0, vx < 0, or below the touchdown height.
    """
    p = slipgait.Params(energy=energy)
    traj = slipgait.trajectory(r, vy, [alpha], gait, params=p)
    _check_first_crossing(gait, [alpha], traj, p)


def test_sweep_energy_errors():
    """StepResult energy error < 1e-9 relative for every success of a sweep, at 3 energies."""
    for energy in (790.0, 820.0, 1000.0):
        p = slipgait.Params(energy=energy)
        rho = np.linspace(0.0, 0.95, 8) * p.L
        phi = np.linspace(0.0, 2 * math.pi, 9)[:-1]
        rr, pp = np.meshgrid(rho, phi)
        r, vy = p.from_hat((rr * np.cos(pp)).ravel(), (rr * np.sin(pp)).ravel())
        out = slipgait.sweep(r, vy, np.linspace(55.0, 90.0, 15), params=p)
        for fam in ("R", "D"):
            ok = out[f"{fam}_outcome"] == 0
            assert ok.any(), (energy, fam)
            assert np.all(out[f"{fam}_energy_error"][ok] < ENERGY_RTOL * energy), (energy, fam)
            assert np.all(np.isnan(out[f"{fam}_energy_error"][~ok]))


def _d_step(r, vy, alpha):
    """The D map whatever its label: the successful one of W and GR (or the W failure)."""
    w = slipgait.step("W", r, vy, alpha, params=P)
    return slipgait.step("GR", r, vy, alpha, params=P) if w.outcome == CODE["wrong_gait"] else w


def _liftoff_height(gait, r, alpha):
    """Height [m] of the body when the old leg leaves the ground, from the trajectory."""
    traj = slipgait.trajectory(r, 0.0, [alpha], gait if gait == "R" else _d_step(r, 0, alpha).gait)
    for i in np.nonzero(np.diff(traj.chart))[0]:
        before, after = int(traj.chart[i]), int(traj.chart[i + 1])
        if (before, after) in ((SINGLE, FLIGHT), (DOUBLE, SINGLE)):
            return float(traj.y[_switch_index(traj, i, before, after)])
    raise AssertionError("no take-off in the trajectory")


@pytest.mark.parametrize(
    ("gait", "r", "lo", "hi"),
    [("R", 0.8825, 81.0, 82.0), ("D", 0.9575, 71.5, 72.5), ("D", 0.97, 63.3, 63.6)],
)
def test_time_reversal_symmetry(gait, r, lo, hi):
    """(r, 0) -> (r', 0) under alpha implies (r', 0) -> (r, 0) under the mirrored angle.

    Reversing time and mirroring x maps an S -> S trajectory to an S -> S trajectory; a state
    on S with vy = 0 is its own mirror. The old leg's take-off becomes the new leg's
    touchdown at beta = asin(y_takeoff / r0).
    """

    def step(r_, alpha):
        res = (
            slipgait.step("R", r_, 0.0, alpha, params=P) if gait == "R" else _d_step(r_, 0.0, alpha)
        )
        assert res.ok, (gait, r_, alpha, res.outcome_name)
        return res

    alpha = brentq(lambda a: step(r, a).vy, lo, hi, xtol=1e-12)
    fwd = step(r, alpha)
    assert abs(fwd.vy) < 1e-9
    beta = math.degrees(math.asin(_liftoff_height(gait, r, alpha) / P.r0))
    back = step(fwd.r, beta)
    assert back.r == pytest.approx(r, abs=1e-8)
    assert back.vy == pytest.approx(0.0, abs=1e-8)
    assert back.step_time == pytest.approx(fwd.step_time, abs=1e-8)
    assert back.step_length == pytest.approx(fwd.step_length, abs=1e-8)


def test_every_outcome_code_is_reached():
    """Each of the 13 outcome codes is produced by the public API for some input."""
    reached = set()
    # a disk x alpha grid at Table I, both families, W/GR views (wrong_gait)
    rho = np.linspace(0.0, 0.999, 10) * P.L
    phi = np.linspace(0.0, 2 * math.pi, 17)[:-1]
    rr, pp = np.meshgrid(rho, phi)
    r, vy = P.from_hat((rr * np.cos(pp)).ravel(), (rr * np.sin(pp)).ravel())
    alphas = np.linspace(55.0, 90.0, 36)
    out = slipgait.sweep(r, vy, alphas, params=P)
    for gait in ("R", "W", "GR"):
        reached |= set(np.unique(slipgait.gait_view(out, gait)["outcome"]).tolist())
    # fell: with Table I legs the springs cannot let the body reach the ground at 820 J
    # (none of the grid reaches it); soft legs (k = 2 kN/m, static compression 0.39 m) do.
    soft = slipgait.Params(k=2000.0)
    r_s, vy_s = soft.from_hat(
        (rr * np.cos(pp)).ravel() * soft.L / P.L, (rr * np.sin(pp)).ravel() * soft.L / P.L
    )
    out_soft = slipgait.sweep(r_s, vy_s, alphas[::5], params=soft)
    assert np.any(out_soft["R_outcome"] == CODE["fell"])
    reached |= set(np.unique(out_soft["R_outcome"]).tolist())
    # time_limit: a chart time limit shorter than the first stance
    short = slipgait.sweep(r[:20], vy[:20], alphas[:3], tol=slipgait.Tolerances(t_max=0.02))
    reached |= set(np.unique(short["D_outcome"]).tolist())
    # integrator_failure: too few integrator steps allowed per chart
    few = slipgait.sweep(r[:20], vy[:20], alphas[:3], tol=slipgait.Tolerances(max_steps=10))
    reached |= set(np.unique(few["R_outcome"]).tolist())
    # invalid_state: off the disk and non-finite (step() rejects those with ValueError)
    bad = slipgait.step_arrays("R", np.array([1.2, math.nan]), np.array([0.0, 0.0]), 70.0)
    reached |= set(np.unique(bad["outcome"]).tolist())
    with pytest.raises(ValueError):
        slipgait.step("R", 1.2, 0.0, 70.0)
    missing = set(range(len(slipgait.OUTCOME_NAMES))) - reached
    assert not missing, [slipgait.OUTCOME_NAMES[c] for c in sorted(missing)]
    assert reached <= set(range(len(slipgait.OUTCOME_NAMES)))
