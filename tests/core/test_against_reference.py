"""The numba kernels (public ``slipgait.step_arrays``, ``sweep``, ``trajectory``) against the
independent Cartesian solve_ivp reference in ``tests/reference.py``.

Case selection: random points of the energy disk with random alphas in [55, 90] deg at
E = 820 J (paper Table I) and at 790, 900 and 1000 J, soft legs (k = 2 kN/m, the only way the
body reaches the ground, see test_invariants), a short chart time limit, and points off the
disk. The kernel (cheap) screens a large random pool and the cases are drawn stratified by the
kernel's outcome, so that every outcome is compared; *every* drawn case is compared, whatever
the reference says.

Boundary rule (documented in ``reference.reference_step``): a case is *near an outcome
boundary* when, in the reference, a guard value that decided the outcome is within 1e-6 of
zero at a decisive instant -- a competing guard at the instant an event fired (a tie), an
interior extremum of a guard (a graze, a nearly made or a missed double crossing), a guard at
the start of its chart, the old leg's rdot at a D touchdown (W vs GR label), the start
point's distance to r = r0 or to the disk boundary. With positions and speeds of order 1, a
guard 1e-6 from zero is ~1e-6 s from firing, a thousand times the kernels' 1e-9 accuracy.
Those cases are skipped in the outcome comparison, and at most 5 % of the cases may be
skipped.
"""

import math
from dataclasses import dataclass

import numpy as np
import pytest
from reference import (
    CODE,
    HARD_CASES,
    OUTCOME_NAMES,
    as_ref_params,
    reference_gait_step,
    reference_step,
)

import slipgait

GAIT_LABELS = {0: None, 1: "R", 2: "W", 3: "GR"}
IMAGE_TOL = 1e-8  # [m], [m/s], [s]: the accuracy the model chapter requires
PER_CLASS = 24  # cases drawn per (set, family, kernel outcome)


@dataclass
class Case:
    """One (params, tolerances, family, r, vy, alpha) with the kernel and reference outcomes."""

    label: str
    params: object
    tol: object
    family: str
    r: float
    vy: float
    alpha: float
    kernel: dict  # gait -> dict of scalars from step_arrays
    ref: object = None

    def kernel_code(self, gait: str) -> int:
        return int(self.kernel[gait]["outcome"])

    def describe(self, gait: str) -> str:
        k = self.kernel[gait]
        return (
            f"{self.label} {gait} r={self.r!r} vy={self.vy!r} alpha={self.alpha!r}: "
            f"kernel {OUTCOME_NAMES[self.kernel_code(gait)]} (r={k['r']!r}, vy={k['vy']!r}), "
            f"reference {OUTCOME_NAMES[self.ref.outcome_for(gait)]} "
            f"(r={self.ref.r!r}, vy={self.ref.vy!r}; margin {self.ref.margin:.2e}: "
            f"{self.ref.margin_reason})"
        )


def _kernel(params, tol, gait, r, vy, alpha) -> list[dict]:
    out = slipgait.step_arrays(gait, r, vy, alpha, params=params, tol=tol)
    n = len(np.atleast_1d(r))
    return [{key: np.asarray(val).reshape(n)[i] for key, val in out.items()} for i in range(n)]


def _pool(params, n, rng, inside=0.999):
    rho = inside * params.L * np.sqrt(rng.random(n))
    phi = 2.0 * math.pi * rng.random(n)
    r, vy = params.from_hat(rho * np.cos(phi), rho * np.sin(phi))
    return np.asarray(r, float), np.asarray(vy, float), 55.0 + 35.0 * rng.random(n)


def _draw(label, params, tol, rng, n_pool, per_class, ref_tmax):
    """Kernel-screen a random pool and draw up to ``per_class`` cases per kernel outcome."""
    r, vy, alpha = _pool(params, n_pool, rng)
    kr = _kernel(params, tol, "R", r, vy, alpha)
    kw = _kernel(params, tol, "W", r, vy, alpha)
    kg = _kernel(params, tol, "GR", r, vy, alpha)
    cases = []
    for family, key in (("R", lambda i: kr[i]["outcome"]), ("D", lambda i: kw[i]["outcome"])):
        by_class: dict[int, list[int]] = {}
        for i in range(n_pool):
            by_class.setdefault(int(key(i)), []).append(i)
        for idx in by_class.values():
            for i in idx[:per_class]:
                kernel = {"R": kr[i]} if family == "R" else {"W": kw[i], "GR": kg[i]}
                case = Case(label, params, tol, family, r[i], vy[i], alpha[i], kernel)
                case.ref = reference_step(
                    family,
                    float(r[i]),
                    float(vy[i]),
                    float(alpha[i]),
                    as_ref_params(params),
                    t_max=ref_tmax,
                )
                cases.append(case)
    return cases


@pytest.fixture(scope="module")
def cases() -> list[Case]:
    rng = np.random.default_rng(20240611)
    default = slipgait.Tolerances()
    out = []
    out += _draw("E=820", slipgait.Params(), default, rng, 4000, PER_CLASS, default.t_max)
    for energy in (790.0, 900.0, 1000.0):
        p = slipgait.Params(energy=energy)
        out += _draw(f"E={energy:g}", p, default, rng, 1500, PER_CLASS // 3, default.t_max)
    soft = slipgait.Params(k=2000.0)
    out += _draw("k=2000", soft, default, rng, 1000, PER_CLASS // 2, default.t_max)
    short = slipgait.Tolerances(t_max=0.08)
    out += _draw("t_max=0.08", slipgait.Params(), short, rng, 500, PER_CLASS // 3, 0.08)
    # points off the disk and non-finite points
    p = slipgait.Params()
    r_off, vy_off = p.from_hat(
        np.array([1.001, 0.0, -0.8]) * p.L, np.array([0.0, -1.01, 0.8]) * p.L
    )
    r_bad = np.concatenate([r_off, [math.nan, 0.95]])
    vy_bad = np.concatenate([vy_off, [0.0, math.inf]])
    alpha_bad = np.full(len(r_bad), 70.0)
    for family, gaits in (("R", ("R",)), ("D", ("W", "GR"))):
        ks = {g: _kernel(p, default, g, r_bad, vy_bad, alpha_bad) for g in gaits}
        for i in range(len(r_bad)):
            case = Case(
                "invalid",
                p,
                default,
                family,
                r_bad[i],
                vy_bad[i],
                70.0,
                {g: ks[g][i] for g in gaits},
            )
            case.ref = reference_step(family, float(r_bad[i]), float(vy_bad[i]), 70.0, p)
            out.append(case)
    return out


def _pairs(cases):
    """(case, gait) for every compared gait map of every case."""
    for case in cases:
        for gait in case.kernel:
            yield case, gait


def test_outcomes_agree_away_from_boundaries(cases):
    compared, skipped, mismatches = 0, 0, []
    reached = set()
    for case, gait in _pairs(cases):
        if case.ref.near_boundary():
            skipped += 1
            continue
        compared += 1
        ref_code = case.ref.outcome_for(gait)
        reached.add(ref_code)
        if case.kernel_code(gait) != ref_code:
            mismatches.append(case.describe(gait))
    assert not mismatches, f"{len(mismatches)} outcome mismatches:\n" + "\n".join(mismatches)
    assert compared > 400
    assert skipped <= 0.05 * (compared + skipped), f"{skipped} of {compared + skipped} skipped"
    # every outcome a one-step simulation can produce is among the compared cases
    # (integrator_failure cannot be produced by the reference: it raises instead)
    expected = set(range(len(OUTCOME_NAMES))) - {CODE["integrator_failure"]}
    assert reached == expected, f"not compared: {[OUTCOME_NAMES[c] for c in expected - reached]}"


def test_gait_labels_agree(cases):
    """D: the label is the old leg's rdot sign at touchdown, whatever happens after it.

    R: "R" for a success.
    """
    n_d = n_r = 0
    for case, gait in _pairs(cases):
        if case.ref.near_boundary():
            continue
        label = GAIT_LABELS[int(case.kernel[gait]["gait"])]
        if case.family == "D":
            n_d += 1
            assert label == case.ref.touchdown_gait, case.describe(gait)
        elif case.ref.ok:
            n_r += 1
            assert label == "R", case.describe(gait)
    assert n_d > 200 and n_r > 20


def test_success_images_agree(cases):
    """On S after a successful step: r, vy, vx, step time and step length within 1e-8."""
    worst = dict.fromkeys(("r", "vy", "vx", "step_time", "step_length"), 0.0)
    n = 0
    for case, gait in _pairs(cases):
        if case.ref.near_boundary() or case.ref.outcome_for(gait) != CODE["success"]:
            continue
        k = case.kernel[gait]
        assert int(k["outcome"]) == CODE["success"], case.describe(gait)
        n += 1
        for key in worst:
            diff = abs(float(k[key]) - getattr(case.ref, key))
            assert diff < IMAGE_TOL, f"{key} differs by {diff:.3e}: {case.describe(gait)}"
            worst[key] = max(worst[key], diff)
    assert n >= 60, n
    # the families are all represented among the successes
    gaits = {case.ref.gait for case, gait in _pairs(cases) if case.ref.outcome_for(gait) == 0}
    assert gaits == {"R", "W", "GR"}


def test_failures_have_nan_images(cases):
    for case, gait in _pairs(cases):
        k = case.kernel[gait]
        if int(k["outcome"]) != CODE["success"]:
            assert all(math.isnan(float(k[key])) for key in ("r", "vy", "step_time")), (
                case.describe(gait)
            )


def test_kernel_energy_error_of_successes(cases):
    """StepResult-style energy error |E_after - E| below 1e-9 relative for every success."""
    n = 0
    for case, gait in _pairs(cases):
        k = case.kernel[gait]
        if int(k["outcome"]) == CODE["success"]:
            n += 1
            assert float(k["energy_error"]) < 1e-9 * case.params.energy, case.describe(gait)
    assert n >= 60


def _switch_samples(traj):
    """Candidate sample indices (i, i + 1) of every chart switch of a trajectory.

    The exact switch instant is sampled; depending on the switch it is the last sample of
    the old chart, the first of the new one, or both (a repeated time).
    """
    return [(int(i), int(i) + 1) for i in np.nonzero(np.diff(traj.chart))[0]]


def _state(traj, i):
    return np.array([traj.x[i], traj.y[i], traj.vx[i], traj.vy[i]])


def test_event_times_and_states_against_reference(cases):
    """Switch times and states of ``slipgait.trajectory`` equal the reference events to 1e-8."""
    by_gait: dict[str, list] = {"R": [], "W": [], "GR": []}
    for case, gait in _pairs(cases):
        ref = case.ref
        if ref.ok and not ref.near_boundary() and ref.gait == gait and len(by_gait[gait]) < 8:
            by_gait[gait].append(case)
    n = 0
    for gait, chosen in by_gait.items():
        assert chosen, f"no successful {gait} case"
        for case in chosen:
            traj = slipgait.trajectory(
                case.r, case.vy, [case.alpha], gait, params=case.params, tol=case.tol
            )
            switches = _switch_samples(traj)
            ref_events = case.ref.events[:-1]  # the last one is the section
            assert len(switches) == len(ref_events), (gait, case.describe(gait))
            for pair, ev in zip(switches, ref_events, strict=True):
                n += 1
                i = min(pair, key=lambda j: abs(traj.t[j] - ev.t))
                assert traj.t[i] == pytest.approx(ev.t, abs=IMAGE_TOL), (
                    ev.name,
                    case.describe(gait),
                )
                np.testing.assert_allclose(_state(traj, i), ev.state, rtol=0, atol=IMAGE_TOL)
            end = traj.section_index[-1]
            assert traj.t[end] == pytest.approx(case.ref.step_time, abs=IMAGE_TOL)
            assert traj.x[end] == pytest.approx(case.ref.step_length, abs=IMAGE_TOL)
            np.testing.assert_allclose(
                _state(traj, end), case.ref.events[-1].state, rtol=0, atol=IMAGE_TOL
            )
    assert n >= 40


def test_sweep_layout_against_reference():
    """``sweep`` (n_alpha, n_point) arrays match the reference cell by cell for R and D."""
    p = slipgait.Params()
    r = np.array([0.8825, 0.9575, 0.97, 0.9825, 0.93, 0.99])
    vy = np.array([0.0, 0.0, 0.05, -0.02, 0.3, -0.1])
    alphas = np.array([60.0, 68.0, 72.0, 80.0, 81.5])
    out = slipgait.sweep(r, vy, alphas, params=p)
    assert out["R_outcome"].shape == (len(alphas), len(r))
    checked = 0
    for ia, alpha in enumerate(alphas):
        for ip in range(len(r)):
            for fam in ("R", "D"):
                ref = reference_step(fam, float(r[ip]), float(vy[ip]), float(alpha))
                if ref.near_boundary():
                    continue
                checked += 1
                where = f"{fam} r={r[ip]} vy={vy[ip]} alpha={alpha}"
                assert int(out[f"{fam}_outcome"][ia, ip]) == ref.outcome, where
                if fam == "D":
                    assert GAIT_LABELS[int(out["D_gait"][ia, ip])] == ref.touchdown_gait, where
                if ref.ok:
                    assert abs(out[f"{fam}_r"][ia, ip] - ref.r) < IMAGE_TOL, where
                    assert abs(out[f"{fam}_vy"][ia, ip] - ref.vy) < IMAGE_TOL, where
                    assert abs(out[f"{fam}_step_time"][ia, ip] - ref.step_time) < IMAGE_TOL
                else:
                    assert math.isnan(out[f"{fam}_r"][ia, ip]), where
    assert checked >= 50
    assert np.any(out["R_outcome"] == 0) and np.any(out["D_outcome"] == 0)


@pytest.mark.parametrize(("energy", "gait", "r", "vy", "alpha", "excursion"), HARD_CASES)
def test_hard_cases_against_reference(energy, gait, r, vy, alpha, excursion):
    """Steps with a short guard excursion past zero: same outcome, label and image."""
    p = slipgait.Params(energy=energy)
    code, ref = reference_gait_step(gait, r, vy, alpha, as_ref_params(p))
    assert not ref.near_boundary(), ref.margin_reason
    res = slipgait.step(gait, r, vy, alpha, params=p)
    assert OUTCOME_NAMES[res.outcome] == OUTCOME_NAMES[code], excursion
    assert res.gait == (ref.touchdown_gait if ref.family == "D" else ref.gait)
    if ref.ok and code == CODE["success"]:
        assert abs(res.r - ref.r) < IMAGE_TOL and abs(res.vy - ref.vy) < IMAGE_TOL
