"""Parameter study: region sizes and self-stable angle ranges against energy, k, m, r0 or g.

The paper works at one parameter set (820 J, Table I). This package measures, for each
parameter set of a study (the energy study varies the total energy; a study may vary one or
two of energy, k, m, r0, g), how large the paper's regions of the section S are and which
angles of attack keep each gait going, so that one can read off where walking (W) and
running (R) coexist and where a transition between them is possible. Region sizes are in
:mod:`.sizes`, angle ranges in :mod:`.angles`, the per-set summary in :mod:`.summary`, the
study over its axes and its reading in :mod:`.study`; the figures are in
:mod:`slipgait.plots.energy_study`, the file names in :mod:`slipgait.data.paths`.

Definitions (the exact choices; the book's energy-study chapter repeats them). The shared
terms -- fraction of the disk, plateau, stable set, V(2 degree) -- are those of
:mod:`slipgait.analyses.terms`.

Area fraction of the disk
    Every region of :mod:`slipgait.analyses.regions` is a set of mesh vertices; its size is
    :func:`slipgait.analyses.terms.disk_fraction`, area-weighted on the mesh (the integral of
    the piecewise-linear interpolant of its indicator over the disk, in hat coordinates, over
    the area of the meshed disk), in [0, 1]. The denominator is the whole disk, including its
    part r >= r0 where no stance is possible; ``frac_stance_domain`` (exact, from the
    circle-segment formula :func:`slipgait.analyses.terms.disk_fraction_below`) gives the
    size of the part r < r0.
``frac_at_least_one_step`` (gait)
    Points with ``steps >= 1``: some grid angle gives one successful step (E_n, n >= 1).
``frac_finite_stable`` (gait)
    Points at the cap, ``steps >= max_steps`` (:func:`slipgait.analyses.terms.at_cap`): the
    plateau, the stand-in for E_inf (the paper's 25-step plateau).
``frac_viable_2deg`` (gait)
    Points with ``viability >= 2`` degree (:func:`slipgait.analyses.terms.is_viable`):
    V(2 degree).
``frac_one_step_to_stable`` (gait)
    Points with a finite ``alpha_to_stable``: one step maps them into the stable set
    |vy| < :data:`slipgait.analyses.terms.STABLE_VY_TOL`.
``mean_steps`` (gait)
    Area-weighted mean of ``steps`` over the points with ``steps >= 1`` (the paper's "average
    of 10 steps" for running is this number at 820 J); NaN if there are none.
``frac_transition``, ``n_transition_points`` (pair)
    Points with a finite ``transition_alpha`` of the pair (a step of the objective gait from
    E_n, n >= 1, of the start gait into V(2 degree) of the objective gait), as an area fraction
    and as a vertex count. A transition is *possible* at a parameter set iff the count is >= 1.
``plateau`` (gait, alpha), ``plateau_alpha_min`` / ``_max`` / ``_width`` (gait)
    ``plateau`` is 1 at a grid angle alpha iff the gait *has a plateau at alpha*
    (:mod:`slipgait.analyses.terms`): at least one mesh vertex makes ``max_steps``
    consecutive steps of the gait under the constant angle alpha, counted by direct simulation
    (:func:`slipgait.constant_alpha_steps`, the same count as the regions' ``steps``, which is
    its maximum over alpha). Only vertices at the cap whose tabulated first step at alpha
    succeeds can qualify, so only those are simulated, most nearly fixed first (smallest
    one-step displacement), stopping at the first one that reaches the cap: the answer is exact
    for the grid, not a sample. ``_min`` and ``_max`` are the smallest and largest such angle
    [degree]; ``_width`` is the total length of the runs of consecutive plateau angles
    ((n - 1) * d_alpha for a run of n grid angles, as the regions' viability width), which is
    ``_max - _min`` when the plateau angles form one run. All NaN where there is none.
``self_stable_alpha_min`` / ``_max`` / ``_width`` (gait)
    From the fixed points of the one-step maps (``fixed_points.nc`` of the parameter set, when the
    workflow computes it; ``has_fixed_points`` says whether it did): the angle intervals with a
    linearly stable fixed point (:func:`self_stable_ranges`: the bisection-refined intervals
    of :mod:`slipgait.analyses.fixed_points` where recorded, else runs of grid angles with
    ``stable == 1``); their smallest and largest end and their total length [degree]. NaN where
    no stable fixed point was found or there is no fixed-points dataset.
Coexistence and walk-run transitions (:func:`coexistence_summary`)
    W and R *coexist* at a parameter set by a criterion if both gaits meet it there: a plateau
    (``frac_finite_stable > 0``: some vertex at the cap) or stable fixed points (finite
    ``self_stable_alpha_min``). A W -> R transition is possible where the pair W->R has a
    transition point; R -> W where R->GR and GR->W both have one (the regions dataset has no
    direct R->W pair: via GR it takes two steps, each of which lands in the next gait's
    V(2 degree)).
"""

from slipgait.analyses.energy_study.angles import (
    angle_range,
    flagged_intervals,
    plateau_angles,
    self_stable_angles,
    self_stable_ranges,
)
from slipgait.analyses.energy_study.sizes import FRACTION_NAMES, region_sizes
from slipgait.analyses.energy_study.study import (
    STUDY_PARAMS,
    coexistence_summary,
    collect_energy_study,
    collect_study,
    study_axes,
)
from slipgait.analyses.energy_study.summary import summarize_energy

__all__ = [
    "FRACTION_NAMES",
    "STUDY_PARAMS",
    "angle_range",
    "coexistence_summary",
    "collect_energy_study",
    "collect_study",
    "flagged_intervals",
    "plateau_angles",
    "region_sizes",
    "self_stable_angles",
    "self_stable_ranges",
    "study_axes",
    "summarize_energy",
]
