"""The one vocabulary: enumerations agree with the kernels' codes and parse user input."""

import numpy as np
import pytest

from slipgait.core import outcomes as codes
from slipgait.vocabulary import (
    GAITS,
    TRANSITION_PAIRS,
    Family,
    Gait,
    GaitPair,
    Outcome,
    is_success,
)


def test_outcomes_match_kernel_codes_names_and_descriptions():
    assert [o.value for o in Outcome] == list(range(len(codes.OUTCOME_NAMES)))
    assert [o.label for o in Outcome] == list(codes.OUTCOME_NAMES)
    assert [o.description for o in Outcome] == list(codes.OUTCOME_DESCRIPTIONS)
    assert Outcome.parse("fell") is Outcome.FELL
    assert Outcome.parse(9) is Outcome.WRONG_GAIT
    with pytest.raises(ValueError, match="unknown outcome 'flew'"):
        Outcome.parse("flew")


def test_success_mask_is_code_zero_only():
    mask = is_success(np.array([0, 1, 0, 12], dtype=np.int8))
    assert mask.tolist() == [True, False, True, False]
    assert Outcome.SUCCESS.is_success and not Outcome.FELL.is_success


def test_gaits_codes_families_and_parsing():
    assert GAITS == ("R", "W", "GR")
    assert [g.code for g in Gait] == [codes.GAIT_R, codes.GAIT_W, codes.GAIT_GR]
    assert Gait.parse("gr") is Gait.GR
    assert Gait.R.family is Family.R and Gait.W.family is Family.D is Gait.GR.family
    assert Gait.from_code(codes.GAIT_NONE) is None and Gait.from_code(2) is Gait.W
    with pytest.raises(ValueError, match="unknown gait 'X'"):
        Gait.parse("X")
    with pytest.raises(ValueError, match="unknown map family 'Q'"):
        Family.parse("Q")


def test_pairs():
    assert [p.label for p in TRANSITION_PAIRS] == ["R->GR", "GR->W", "W->GR", "W->R"]
    assert GaitPair.parse(("W", "R")) == GaitPair(Gait.W, Gait.R)
    with pytest.raises(ValueError, match="two different gaits"):
        GaitPair.parse("W->W")
    with pytest.raises(ValueError, match="START->TARGET"):
        GaitPair.parse("W")
