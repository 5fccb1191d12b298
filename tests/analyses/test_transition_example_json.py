"""The workflow's ``transition_example.json`` checked against direct simulation.

The JSON is read from ``$SLIPGAIT_RESULTS/E820/`` when that variable is set (e.g. the
default-config results), else from the tiny end-to-end workflow run of ``tests/conftest.py``.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest

from slipgait import GAITS, Params, Tolerances, iterate, step
from slipgait.analyses import transition_example as te
from slipgait.data.io import read_json
from slipgait.vocabulary import TRANSITION_PAIRS, GaitPair

P = Params()
TOL = Tolerances()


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
        assert all(g in (None, *GAITS) for g in rec["gaits"])
        assert math.isfinite(rec["r0"]) and math.isfinite(rec["vy0"])
        assert P.on_disk(rec["r0"], rec["vy0"])
        assert 0 <= rec["completed_steps"] <= 26
        assert rec["n_transitions"] == te.count_transitions(_known(rec))
    assert example_json[0]["alphas"] == list(te.PAPER_ALPHAS)


def test_json_holds_no_sentences(example_json):
    # records hold numbers and labels; the book writes the sentences
    for rec in example_json:
        assert "description" not in rec
        assert "note" not in rec.get("deepest_attempt", {})
        assert "choice_rule" not in rec.get("scan", {})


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
    assert all(GaitPair.parse((t["from"], t["to"])) in TRANSITION_PAIRS for t in rec["transitions"])
    prev = np.array([[rec["r0"], rec["vy0"]]] + rec["states"][:-1])
    lo, hi = te.viable_windows(
        rec["gaits"], prev[:, 0], prev[:, 1], np.array(rec["alphas"]), P, TOL
    )
    margin = np.minimum(np.array(rec["alphas"]) - lo, hi - np.array(rec["alphas"]))
    np.testing.assert_allclose(margin, rec["margins"], atol=2e-4)
    assert margin.min() >= 0.9
