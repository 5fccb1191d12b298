"""The paper's 26-step gait-transition example: search, replay and a constructed counterpart.

The paper (Results, eq. "angleseq", Figs. "Transition" and "TransitionTimeSeries") prints a
sequence of 26 angles of attack with three gait transitions, but neither the initial condition
nor the gait of each step; it iterated its one-step maps by linear interpolation in the triangles
of a mesh of the section S. This package

* finds initial conditions and gait assignments for which a given angle sequence completes with
  a given number of transitions **by the paper's method** (maps tabulated on a mesh at exactly the
  angles of the sequence, iterated by linear interpolation) -- :func:`refine_search` with
  :func:`interpolated_step_fn`;
* does the same **by direct simulation** from a grid of start points, and scans a replacement
  angle for one step -- :func:`direct_branches`, :func:`scan_step_angle`;
* replays an interpolated path by direct simulation and measures how the two drift apart --
  :func:`replay`;
* builds a 26-step example with three transitions that direct simulation completes, every angle
  well inside its viable window -- :func:`construct_example`;
* returns all of it as JSON records of numbers and labels -- :func:`analyse`.

The figures and the animation are drawn by :mod:`slipgait.plots.transition_example`; the book
chapter writes the sentences from the records.

Modules, one concern each
-------------------------
:mod:`~.sequence`
    The paper's angle sequence, tokens, transitions, single-digit variants, gait chains.
:mod:`~.steps`
    Maps tabulated on a mesh at the angles of a sequence; the interpolated and direct steps.
:mod:`~.branches`
    Branching over gait assignments (:class:`Branches`, :func:`advance`).
:mod:`~.refine`
    The search for initial conditions and the solution reported.
:mod:`~.printed`
    Direct analyses of the printed sequence (obstruction, angle scan).
:mod:`~.replay`
    Replay by direct simulation, drift and one-step error.
:mod:`~.margins`
    Viable windows and margins of the steps of a path.
:mod:`~.field`, :mod:`~.construction`
    The lookahead field and the beam search of the constructed example.
:mod:`~.robustness`
    Open-loop robustness under angle noise.
:mod:`~.record`, :mod:`~.analysis`
    The JSON records and the whole analysis.

Definitions (the exact choices; the book repeats them)
------------------------------------------------------
Gait of a step
    "R", "W" or "GR" (:data:`slipgait.vocabulary.GAITS`); a W or GR step is the
    double-support map with that label. A **transition** is a step whose gait differs from the
    previous step's; the first step is not a transition. Step numbers are 1-based: step k
    applies ``alphas[k - 1]``.
Interpolated step, search, chosen solution, drift, viable window, constructed example
    See :mod:`~.steps`, :mod:`~.branches` and :mod:`~.refine`, :mod:`~.replay`,
    :mod:`~.margins`, :mod:`~.construction`.
"""

from slipgait.analyses.transition_example.analysis import analyse
from slipgait.analyses.transition_example.branches import (
    Branches,
    advance,
    deepest_branch,
    direct_branches,
)
from slipgait.analyses.transition_example.construction import (
    ConstructedExample,
    construct_example,
)
from slipgait.analyses.transition_example.margins import viable_windows
from slipgait.analyses.transition_example.printed import (
    find_obstruction,
    scan_step_angle,
    window_check,
)
from slipgait.analyses.transition_example.refine import (
    SearchResult,
    choose_solution,
    refine_search,
)
from slipgait.analyses.transition_example.replay import replay, replay_many
from slipgait.analyses.transition_example.robustness import open_loop_robustness
from slipgait.analyses.transition_example.sequence import (
    ALPHA_RANGE,
    PAPER_ALPHAS,
    PAPER_TOKENS,
    allowed_chains,
    count_transitions,
    expand_tokens,
    single_digit_variants,
    transitions,
)
from slipgait.analyses.transition_example.steps import (
    SectionMaps,
    StepFn,
    direct_step_fn,
    interpolated_step_fn,
    section_maps,
)

__all__ = [
    "ALPHA_RANGE",
    "PAPER_ALPHAS",
    "PAPER_TOKENS",
    "Branches",
    "ConstructedExample",
    "SearchResult",
    "SectionMaps",
    "StepFn",
    "advance",
    "allowed_chains",
    "analyse",
    "choose_solution",
    "construct_example",
    "count_transitions",
    "deepest_branch",
    "direct_branches",
    "direct_step_fn",
    "expand_tokens",
    "find_obstruction",
    "interpolated_step_fn",
    "open_loop_robustness",
    "refine_search",
    "replay",
    "replay_many",
    "scan_step_angle",
    "section_maps",
    "single_digit_variants",
    "transitions",
    "viable_windows",
    "window_check",
]
