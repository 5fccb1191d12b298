"""The package's one vocabulary: gaits, map families, gait pairs and outcomes.

Every other module names a gait, a family, a transition pair or an outcome
through the enumerations here; none re-declares the strings or compares an
outcome code with a bare integer. The integer values are the kernels' codes
(:mod:`slipgait.core.outcomes`), so an ``Outcome`` or ``Gait`` can be compared
with, and used to index, the integer arrays the kernels return.

Examples
--------
>>> Gait.parse("W").code
2
>>> Outcome(0).is_success
True
>>> [p.label for p in TRANSITION_PAIRS]
['R->GR', 'GR->W', 'W->GR', 'W->R']
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np
from numpy.typing import ArrayLike, NDArray

from slipgait.core import outcomes as _codes

__all__ = [
    "GAITS",
    "TRANSITION_PAIRS",
    "Family",
    "Gait",
    "GaitPair",
    "Outcome",
    "is_success",
]


class Outcome(IntEnum):
    """Outcome of one step of a one-step map; ``SUCCESS`` is the only success.

    The value is the kernels' integer code; :attr:`description` is one sentence
    for dataset attributes, error messages and the book.
    """

    SUCCESS = _codes.SUCCESS
    FELL = _codes.FELL
    MOVED_BACKWARDS = _codes.MOVED_BACKWARDS
    LIFTOFF_BEFORE_TOUCHDOWN = _codes.LIFTOFF_BEFORE_TOUCHDOWN
    LIFTOFF_BEFORE_SECTION = _codes.LIFTOFF_BEFORE_SECTION
    FRONT_LIFTOFF_IN_DOUBLE_STANCE = _codes.FRONT_LIFTOFF_IN_DOUBLE_STANCE
    SECTION_IN_DOUBLE_STANCE = _codes.SECTION_IN_DOUBLE_STANCE
    NO_TOUCHDOWN = _codes.NO_TOUCHDOWN
    TIME_LIMIT = _codes.TIME_LIMIT
    WRONG_GAIT = _codes.WRONG_GAIT
    OUTSIDE_STANCE_DOMAIN = _codes.OUTSIDE_STANCE_DOMAIN
    INVALID_STATE = _codes.INVALID_STATE
    INTEGRATOR_FAILURE = _codes.INTEGRATOR_FAILURE

    @property
    def label(self) -> str:
        """Lower-case name used in datasets and JSON (``"liftoff_before_section"``)."""
        return _codes.OUTCOME_NAMES[self.value]

    @property
    def description(self) -> str:
        """One sentence saying what happened."""
        return _codes.OUTCOME_DESCRIPTIONS[self.value]

    @property
    def is_success(self) -> bool:
        """True for :attr:`SUCCESS` only."""
        return self is Outcome.SUCCESS

    @classmethod
    def parse(cls, name: str | int) -> Outcome:
        """The outcome of a code or a label (``"fell"`` or ``1``)."""
        if isinstance(name, str):
            try:
                return cls(_codes.OUTCOME_NAMES.index(name))
            except ValueError:
                raise ValueError(
                    f"unknown outcome {name!r}: expected one of {', '.join(_codes.OUTCOME_NAMES)}"
                ) from None
        return cls(int(name))


def is_success(outcome: ArrayLike) -> NDArray[np.bool_]:
    """Boolean mask of the successful steps in an array of outcome codes."""
    return np.asarray(outcome) == Outcome.SUCCESS


class Family(IntEnum):
    """A one-step map family: one simulation that may give several gaits.

    ``R`` is the running map R_alpha; ``D`` the double-support map D_alpha whose
    step is W or GR by the sign of rdot at touchdown. The value is the prefix
    index in a maps dataset's variables (``R_r``, ``D_r``).
    """

    R = 0
    D = 1

    @property
    def prefix(self) -> str:
        """Prefix of the family's variables in a maps dataset (``"R"``, ``"D"``)."""
        return self.name

    @classmethod
    def parse(cls, name: str) -> Family:
        """The family of its name; a one-line error names a wrong one."""
        try:
            return cls[name]
        except KeyError:
            raise ValueError(f"unknown map family {name!r}: expected 'R' or 'D'") from None


class Gait(IntEnum):
    """A gait of the bipedal SLIP; the value is the kernels' gait label."""

    R = _codes.GAIT_R
    W = _codes.GAIT_W
    GR = _codes.GAIT_GR

    @property
    def code(self) -> int:
        """The kernels' integer gait label (1 R, 2 W, 3 GR)."""
        return int(self.value)

    @property
    def family(self) -> Family:
        """The map family that simulates this gait."""
        return Family.R if self is Gait.R else Family.D

    @property
    def title(self) -> str:
        """The gait's name in words (``"grounded running"``)."""
        return _TITLES[self]

    @classmethod
    def parse(cls, name: str | Gait) -> Gait:
        """The gait of its name; a one-line error names a wrong one."""
        if isinstance(name, Gait):
            return name
        if isinstance(name, str) and name.upper() in cls.__members__:
            return cls[name.upper()]
        raise ValueError(f"unknown gait {name!r}: expected one of {', '.join(GAITS)}")

    @classmethod
    def from_code(cls, code: int) -> Gait | None:
        """The gait of a kernel label, or ``None`` for the 'no gait' label 0."""
        return None if int(code) == _codes.GAIT_NONE else cls(int(code))


_TITLES = {Gait.R: "running", Gait.W: "walking", Gait.GR: "grounded running"}

#: Gait names in the order of every dataset's ``gait`` dimension.
GAITS: tuple[str, ...] = tuple(g.name for g in Gait)


@dataclass(frozen=True)
class GaitPair:
    """A gait transition, start gait -> target gait."""

    start: Gait
    target: Gait

    @property
    def label(self) -> str:
        """The pair as written in datasets and records (``"R->GR"``)."""
        return f"{self.start.name}->{self.target.name}"

    def __str__(self) -> str:
        return self.label

    @classmethod
    def parse(cls, text: str | tuple[str, str] | GaitPair) -> GaitPair:
        """A pair from ``"R->GR"`` or ``("R", "GR")``."""
        if isinstance(text, GaitPair):
            return text
        parts = text.split("->") if isinstance(text, str) else list(text)
        if len(parts) != 2:
            raise ValueError(f"a gait pair is written 'START->TARGET', got {text!r}")
        start, target = (Gait.parse(p.strip()) for p in parts)
        if start is target:
            raise ValueError(f"a transition joins two different gaits, got {text!r}")
        return cls(start, target)


#: The transitions of the paper's Fig. TransRegion, in the ``pair`` dimension's order.
TRANSITION_PAIRS: tuple[GaitPair, ...] = tuple(
    GaitPair.parse(p) for p in ("R->GR", "GR->W", "W->GR", "W->R")
)
