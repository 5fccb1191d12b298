"""The paper's angle sequence, its tokens, gait labels and transitions.

The paper (Results, eq. "angleseq") prints the 26 angles of attack of its example as 13
tokens (angle, repetitions). A **transition** is a step whose gait differs from the previous
step's; the first step is not a transition. Step numbers are 1-based: step k applies
``alphas[k - 1]``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from slipgait.params import check_alpha_deg
from slipgait.vocabulary import GAITS, TRANSITION_PAIRS, Gait

__all__ = [
    "ALPHA_RANGE",
    "PAPER_ALPHAS",
    "PAPER_TOKENS",
    "allowed_chains",
    "count_transitions",
    "expand_tokens",
    "gait_labels",
    "single_digit_variants",
    "transitions",
]

#: The angles of attack of the paper's example as printed (eq. "angleseq"): (angle [degree],
#: number of consecutive steps using it).
PAPER_TOKENS: tuple[tuple[float, int], ...] = (
    (81.886, 5),
    (88.500, 1),
    (62.400, 1),
    (72.350, 1),
    (71.100, 3),
    (71.000, 1),
    (74.400, 1),
    (72.130, 1),
    (74.000, 4),
    (78.000, 2),
    (76.500, 1),
    (69.000, 1),
    (81.728, 4),
)

#: The paper's range of the angle of attack [degree].
ALPHA_RANGE: tuple[float, float] = (55.0, 90.0)


def expand_tokens(tokens: Sequence[tuple[float, int]]) -> tuple[float, ...]:
    """Angle sequence of (angle, repetitions) tokens, e.g. ``((81.886, 5), ...)`` -> 26 angles.

    Parameters
    ----------
    tokens : sequence of (float, int)
        Angle [degree] and number of consecutive steps [-] of each token.

    Returns
    -------
    tuple of float
        One angle per step [degree].
    """
    out: list[float] = []
    for angle, count in tokens:
        if int(count) != count or count < 1:
            raise ValueError(f"token repetition must be a positive integer, got {count!r}")
        out.extend([float(check_alpha_deg(angle))] * int(count))
    return tuple(out)


#: The paper's 26 angles of attack [degree].
PAPER_ALPHAS: tuple[float, ...] = expand_tokens(PAPER_TOKENS)


def gait_labels(gaits: Sequence[str | Gait]) -> list[str]:
    """Gait names (``"R"``, ``"W"``, ``"GR"``) of a sequence; ValueError on an unknown one."""
    return [Gait.parse(g).name for g in gaits]


def transitions(gaits: Sequence[str]) -> list[dict[str, Any]]:
    """The transitions of a gait sequence.

    Parameters
    ----------
    gaits : sequence of {"R", "W", "GR"}
        Gait of each step.

    Returns
    -------
    list of dict
        One ``{"step": k, "from": g, "to": h}`` per step k (1-based) whose gait h differs from
        the gait g of step k - 1.
    """
    labels = gait_labels(gaits)
    return [
        {"step": k + 1, "from": labels[k - 1], "to": labels[k]}
        for k in range(1, len(labels))
        if labels[k] != labels[k - 1]
    ]


def count_transitions(gaits: Sequence[str]) -> int:
    """Number of steps whose gait differs from the previous step's [-]."""
    return len(transitions(gaits))


def single_digit_variants(value: float, decimals: int = 3) -> list[float]:
    """Numbers that differ from ``value``, printed with ``decimals`` decimals, in one digit.

    Parameters
    ----------
    value : float
        A printed number, e.g. 72.35 (printed "72.350").
    decimals : int
        Decimals of the printed form [-].

    Returns
    -------
    list of float
        Every number obtained by replacing one digit of the printed form by another digit,
        sorted; leading zeros are allowed (72.350 -> 02.350 = 2.35).
    """
    text = f"{float(value):.{int(decimals)}f}"
    out = set()
    for i, ch in enumerate(text):
        if not ch.isdigit():
            continue
        for d in "0123456789":
            if d != ch:
                out.add(round(float(text[:i] + d + text[i + 1 :]), int(decimals)))
    return sorted(out)


def allowed_chains(n_transitions: int = 3) -> list[tuple[str, ...]]:
    """Gait chains with ``n_transitions`` transitions, each one of the paper's pairs.

    Parameters
    ----------
    n_transitions : int
        Transitions of a chain [-]; a chain has ``n_transitions + 1`` gaits.

    Returns
    -------
    list of tuple of str
        Chains in the order of :data:`slipgait.vocabulary.GAITS` and
        :data:`slipgait.vocabulary.TRANSITION_PAIRS`.
    """
    chains: list[tuple[str, ...]] = [(g,) for g in GAITS]
    for _ in range(n_transitions):
        chains = [
            c + (p.target.name,) for c in chains for p in TRANSITION_PAIRS if p.start.name == c[-1]
        ]
    return chains
