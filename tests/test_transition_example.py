"""The 26-step transition example: building blocks on small inputs, and the workflow's
``transition_example.json`` checked against direct simulation.

The JSON is read from ``$SLIPGAIT_RESULTS/E820/`` when that variable is set (e.g. the
default-config results), else from the tiny end-to-end workflow run of ``tests/conftest.py``;
the JSON test is skipped when neither holds the file (the rule is not part of that run).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest

from slipgait import GAITS, Params, Tolerances, iterate, step, step_arrays
from slipgait.analyses import transition_example as te
from slipgait.data.io import read_json

P = Params()
TOL = Tolerances()


# --- the paper's sequence and gait labels ------------------------------------------------


def test_paper_sequence_as_printed():
    a = te.PAPER_ALPHAS
    assert len(a) == 26
    assert len(set(a)) == 13
    assert a[:5] == (81.886,) * 5 and a[5:8] == (88.5, 62.4, 72.35)
    assert a[8:11] == (71.1,) * 3 and a[-4:] == (81.728,) * 4
    assert a[14:18] == (74.0,) * 4 and a[18:20] == (78.0, 78.0)


def test_expand_tokens_rejects_bad_repetition():
    with pytest.raises(ValueError, match="repetition"):
        te.expand_tokens([(70.0, 0)])
    with pytest.raises(ValueError, match="alpha"):
        te.expand_tokens([(95.0, 1)])


def test_transitions_and_count():
    g = ["R", "R", "GR", "W", "W", "R"]
    assert te.transitions(g) == [
        {"step": 3, "from": "R", "to": "GR"},
        {"step": 4, "from": "GR", "to": "W"},
        {"step": 6, "from": "W", "to": "R"},
    ]
    assert te.count_transitions(g) == 3
    assert te.count_transitions(["W"] * 5) == 0
    with pytest.raises(ValueError, match="gait"):
        te.count_transitions(["R", "X"])


def test_single_digit_variants():
    v = te.single_digit_variants(72.35)
    assert len(v) == 45  # five digits of "72.350", nine other digits each
    assert 70.35 in v and 72.36 in v and 2.35 in v and 72.351 in v
    assert 72.35 not in v and 71.36 not in v


def test_allowed_chains_use_the_paper_pairs():
    chains = te.allowed_chains(3)
    assert ("W", "GR", "W", "R") in chains and ("R", "GR", "W", "R") in chains
    assert all(len(c) == 4 for c in chains)
    for c in chains:
        assert all((a, b) in te.TRANSITION_PAIRS for a, b in zip(c[:-1], c[1:], strict=True))
    assert not any(("R", "W") == (a, b) for c in chains for a, b in zip(c[:-1], c[1:], strict=True))


# --- interpolated maps -------------------------------------------------------------------


@pytest.fixture(scope="module")
def small_maps() -> te.SectionMaps:
    return te.section_maps([72.0, 81.886], P, TOL, 2000)


def test_section_maps_layout(small_maps):
    m = small_maps
    assert m.alphas.tolist() == [72.0, 81.886]
    assert m.success.shape == (3, 2, 2000) and m.r_hat.shape == (3, 2, 2000)
    # W and GR are the two labels of one D step: never both at one vertex and angle
    assert not np.any(m.success[1] & m.success[2])
    assert np.all(np.isnan(m.r_hat[~m.success]))
    assert m.alpha_index(81.886) == 1
    with pytest.raises(ValueError, match="not tabulated"):
        m.alpha_index(75.0)
    with pytest.raises(ValueError, match="at least one"):
        te.section_maps([], P, TOL, 100)


def test_interpolated_step_exact_at_vertices_and_conservative(small_maps):
    m = small_maps
    fn = te.interpolated_step_fn(m)
    tri = m.locator.triangles
    code = 2  # W at 72 degree
    ok_v = m.success[code - 1, 0]
    # a vertex all of whose triangles succeed: the interpolated step is the tabulated one
    bad_tri = ~ok_v[tri].all(axis=1)
    touching_bad = np.zeros(m.n_vertices, dtype=bool)
    touching_bad[tri[bad_tri].ravel()] = True
    inner = np.flatnonzero(ok_v & ~touching_bad)[:50]
    assert inner.size > 10
    r, vy = P.from_hat(m.locator.x[inner], m.locator.y[inner])
    ok, r2, v2 = fn(code, np.asarray(r), np.asarray(vy), 1, np.full(inner.size, 72.0))
    assert ok.all()
    rt, vt = P.from_hat(m.r_hat[code - 1, 0, inner], m.vy_hat[code - 1, 0, inner])
    np.testing.assert_allclose(r2, rt, atol=1e-12)
    np.testing.assert_allclose(v2, vt, atol=1e-12)
    # the centroid of a triangle with a failed vertex fails (conservative rule)
    t = np.flatnonzero(bad_tri & ok_v[tri].any(axis=1))[:20]
    cx = m.locator.x[tri[t]].mean(axis=1)
    cy = m.locator.y[tri[t]].mean(axis=1)
    r, vy = P.from_hat(cx, cy)
    ok, r2, _ = fn(code, np.asarray(r), np.asarray(vy), 1, np.full(t.size, 72.0))
    assert not ok.any() and np.isnan(r2).all()
    with pytest.raises(ValueError, match="one tabulated angle"):
        fn(code, np.asarray(r), np.asarray(vy), 1, np.linspace(72.0, 81.886, t.size))


def test_interpolated_step_close_to_simulation_inside_triangles(small_maps):
    m = small_maps
    fn = te.interpolated_step_fn(m)
    rng = np.random.default_rng(3)
    rh = 0.5 * P.L * (rng.random(400) - 0.5)
    vh = 0.5 * P.L * (rng.random(400) - 0.5)
    r, vy = P.from_hat(rh, vh)
    r, vy = np.asarray(r), np.asarray(vy)
    ok, r2, v2 = fn(2, r, vy, 1, np.full(r.size, 72.0))
    d = step_arrays("W", r[ok], vy[ok], 72.0, P, TOL)
    assert ok.sum() > 50
    # every interpolated success is a true success, and the images agree to a fraction of L
    assert np.all(d["outcome"] == 0)
    err = np.hypot(*(np.asarray(P.to_hat(d["r"], d["vy"])) - np.asarray(P.to_hat(r2[ok], v2[ok]))))
    assert np.median(err) < 0.01 * P.L


# --- branching, replay, windows ----------------------------------------------------------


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
        (te._NAMES[int(a)], te._NAMES[int(c)], r, v)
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


# --- the workflow's JSON against direct simulation --------------------------------------


@pytest.fixture(scope="module")
def example_json(request) -> list[dict]:
    env = os.environ.get("SLIPGAIT_RESULTS")
    if env:
        path = Path(env) / "E820" / "transition_example.json"
    else:
        path = request.getfixturevalue("tiny_results") / "E820" / "transition_example.json"
    assert path.is_file(), f"{path} does not exist (the transition_example rule did not run)"
    return read_json(path)


def _known(rec: dict) -> list[str]:
    return [g for g in rec["gaits"] if g is not None]


def test_json_layout(example_json):
    assert isinstance(example_json, list) and example_json
    names = [r["name"] for r in example_json]
    assert names[0] == "paper_printed"
    for rec in example_json:
        assert rec["method"] in ("interpolation", "simulation")
        assert len(rec["alphas"]) == 26 and len(rec["gaits"]) == 26 and len(rec["states"]) == 26
        assert all(isinstance(a, float) and 0 < a <= 90 for a in rec["alphas"])
        assert all(g in (None, "R", "W", "GR") for g in rec["gaits"])
        assert math.isfinite(rec["r0"]) and math.isfinite(rec["vy0"])
        assert P.on_disk(rec["r0"], rec["vy0"])
        assert 0 <= rec["completed_steps"] <= 26
        assert rec["n_transitions"] == te.count_transitions(_known(rec))
    assert example_json[0]["alphas"] == list(te.PAPER_ALPHAS)


def test_json_against_direct_simulation(example_json):
    for rec in example_json:
        gaits = _known(rec)
        alphas = rec["alphas"][: len(gaits)]
        res = iterate(gaits, rec["r0"], rec["vy0"], alphas, P, TOL)
        ok = [s for s in res if s.ok]
        assert len(ok) == rec["completed_steps"], rec["name"]
        for s, state in zip(ok, rec["simulated_states"], strict=False):
            assert s.r == pytest.approx(state[0], abs=1e-9)
            assert s.vy == pytest.approx(state[1], abs=1e-9)
        fail = rec["failure"]
        if len(ok) < len(gaits):
            assert fail["step"] == len(ok) + 1 and fail["outcome"] == res[-1].outcome_name
        elif fail is not None:
            # the simulation took every known step; no gait can take the next one
            assert fail["gait_requested"] is None and fail["step"] == len(ok) + 1
            last = [ok[-1].r, ok[-1].vy] if ok else [rec["r0"], rec["vy0"]]
            for g in GAITS:
                assert not step(g, last[0], last[1], rec["alphas"][len(ok)]).ok
        if rec["method"] == "simulation":
            assert rec["completed_steps"] == 26 and fail is None
            assert rec["n_transitions"] == 3
            np.testing.assert_allclose(
                np.array(rec["states"]), np.array(rec["simulated_states"]), atol=1e-12
            )


def test_json_constructed_example_well_inside_windows(example_json):
    recs = [r for r in example_json if r["name"] == "constructed"]
    assert recs, "the workflow built no constructed 26-step example"
    rec = recs[0]
    assert all((t["from"], t["to"]) in te.TRANSITION_PAIRS for t in rec["transitions"])
    prev = np.array([[rec["r0"], rec["vy0"]]] + rec["states"][:-1])
    lo, hi = te.viable_windows(
        rec["gaits"], prev[:, 0], prev[:, 1], np.array(rec["alphas"]), P, TOL
    )
    margin = np.minimum(np.array(rec["alphas"]) - lo, hi - np.array(rec["alphas"]))
    np.testing.assert_allclose(margin, rec["margins"], atol=2e-4)
    assert margin.min() >= 0.9
