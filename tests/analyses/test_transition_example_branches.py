"""Branch search, replay and viable windows of the transition example, by direct simulation."""

from __future__ import annotations

import numpy as np
import pytest

from slipgait import GAITS, Params, Tolerances, iterate, step
from slipgait.analyses import transition_example as te
from slipgait.vocabulary import Gait

P = Params()
TOL = Tolerances()


def test_direct_branches_match_single_steps():
    r0, vy0, alphas = 0.96, 0.0, [72.0, 72.0]
    b = te.direct_branches(
        alphas, np.array([r0]), np.array([vy0]), te.direct_step_fn(P, TOL), 3, record=True
    )
    expected = []
    for g1 in GAITS:
        s1 = step(g1, r0, vy0, 72.0)
        if not s1.ok:
            continue
        for g2 in GAITS:
            s2 = step(g2, s1.r, s1.vy, 72.0)
            if s2.ok:
                expected.append((g1, g2, s2.r, s2.vy))
    got = sorted(
        (Gait(int(a)).name, Gait(int(c)).name, r, v)
        for (a, c), r, v in zip(b.gaits.tolist(), b.r, b.vy, strict=True)
    )
    assert len(got) == len(expected) > 0
    for (ga, gb, r, v), (ea, eb, er, ev) in zip(got, sorted(expected), strict=True):
        assert (ga, gb) == (ea, eb)
        assert r == pytest.approx(er, abs=1e-12) and v == pytest.approx(ev, abs=1e-12)
    assert b.survivors[-1] == len(expected)
    assert np.array_equal(b.n_transitions, [int(x != y) for x, y in b.gaits.tolist()])
    # a transition limit of 0 keeps only the single-gait branches
    b0 = te.direct_branches(alphas, np.array([r0]), np.array([vy0]), te.direct_step_fn(P, TOL), 0)
    assert np.all(b0.gaits[:, 0] == b0.gaits[:, 1])


def test_replay_reports_failure_and_zero_drift_on_itself():
    alphas = [72.0] * 4 + [62.0] * 3
    gaits = ["W"] * 7
    res = iterate(gaits, 0.96, 0.0, alphas, P, TOL)
    rep = te.replay(
        0.96,
        0.0,
        alphas,
        gaits,
        P,
        TOL,
        reference_states=np.array([[s.r, s.vy] for s in res if s.ok]),
    )
    n_ok = sum(s.ok for s in res)
    assert rep["completed_steps"] == n_ok
    if n_ok < len(alphas):
        assert rep["failure"]["step"] == n_ok + 1
        assert rep["failure"]["outcome"] == res[-1].outcome_name
    assert all(d["distance_over_L"] == 0.0 for d in rep["drift"])
    assert all(e.get("distance_over_L", 0.0) < 1e-12 for e in rep["one_step_error"])
    with pytest.raises(ValueError, match="gaits for"):
        te.replay(0.96, 0.0, alphas, gaits[:-1], P, TOL)


def test_viable_windows_bracket_the_angle():
    s1 = step("W", 0.96, 0.0, 72.0)
    assert s1.ok
    states = np.array([[0.96, 0.0], [s1.r, s1.vy]])
    alphas = np.array([72.0, 72.0])
    lo, hi = te.viable_windows(["W", "W"], states[:, 0], states[:, 1], alphas, P, TOL)
    assert np.all(lo < alphas) and np.all(alphas < hi)
    for (r, vy), a, b in zip(states, lo, hi, strict=True):
        assert step("W", r, vy, a + 1e-3).ok and step("W", r, vy, b - 1e-3).ok
        if a > te.ALPHA_RANGE[0]:
            assert not step("W", r, vy, a - 1e-3).ok
        if b < te.ALPHA_RANGE[1]:
            assert not step("W", r, vy, b + 1e-3).ok


def test_scan_step_angle_checks_its_input():
    b = te.Branches.start_at(np.array([0.96]), np.array([0.0]), record=True)
    with pytest.raises(ValueError, match="step must be"):
        te.scan_step_angle([72.0, 72.0], 3, np.array([70.0]), b, P, TOL, 0)
    with pytest.raises(ValueError, match="prefix branches took"):
        te.scan_step_angle([72.0, 72.0], 2, np.array([70.0]), b, P, TOL, 0)
    out = te.scan_step_angle([72.0, 72.0], 1, np.array([70.0, 72.0]), b, P, TOL, 0)
    assert set(out["feasible_alphas"]) <= {70.0, 72.0}


def test_refine_search_finds_an_easy_sequence():
    # two W steps at 72 degree from anywhere: many completions without transitions
    res = te.refine_search(
        [72.0, 72.0],
        te.direct_step_fn(P, TOL),
        P,
        0,
        n_initial=2000,
        levels=2,
        keep=20,
        per_seed=10,
        enough=10,
    )
    s = res.summary()
    assert s["completing_branches"] >= 10 and s["max_depth"] == 2
    chosen = te.choose_solution(res, P)
    assert chosen is not None
    i, gaits, states, counts = chosen
    start = res.completions.start[i]
    assert te.count_transitions(gaits) == 0 and sum(counts.values()) == res.completions.size
    rep = te.replay(res.r0[start], res.vy0[start], [72.0, 72.0], gaits, P, TOL, states)
    assert rep["completed_steps"] == 2
    assert rep["drift"][-1]["distance_over_L"] < 1e-9
