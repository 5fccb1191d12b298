"""The transition example's sequence, gait labels, transitions and chains."""

from __future__ import annotations

import pytest

from slipgait.analyses import transition_example as te
from slipgait.vocabulary import TRANSITION_PAIRS, GaitPair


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
        assert all(
            GaitPair.parse((a, b)) in TRANSITION_PAIRS for a, b in zip(c[:-1], c[1:], strict=True)
        )
    assert not any(("R", "W") == (a, b) for c in chains for a, b in zip(c[:-1], c[1:], strict=True))
