"""Symmetric fixed points of the one-step maps and their linear stability.

The maps R_alpha, W_alpha and GR_alpha act on the section S at fixed energy, a disk in
(r, vy). A trajectory through a point (r, 0) of S is symmetric under time reversal combined
with the mirror x -> -x, so a point (r, 0) whose image also has vy = 0 is either a fixed point
(image r' = r) or one point of a symmetric period-two orbit (r' != r). The *symmetric* fixed
points are therefore the roots r of vy'(r; alpha) = 0 on the diameter vy = 0 of the disk with
r' = r.

Method (the exact choices; the book repeats them), one module each:

Roots (:mod:`.roots`)
    vy' on ``n_grid`` points of the diameter, uniform in the stereographic coordinate u;
    points with r >= r0 left out; sign changes refined by Brent's method (xtol 1e-15 m); a
    root with |r' - r| > :data:`FIXED_POINT_R_TOL` is a period-two point and is not returned.
    Two fixed points closer than the grid spacing (next to a fold) can be missed.
Jacobian (:mod:`.jacobian`, chart in :mod:`.chart`)
    Central finite differences in the *stereographic* chart of the energy hemisphere,
    (u, w) = L (r_hat, vy_hat) / (L + vx_hat), smooth up to the rim where the hat
    coordinates are not; step h = :data:`JACOBIAN_STEP` * L, steps at :data:`JACOBIAN_TOL`;
    one-sided where a perturbed step fails, NaN if neither side succeeds; the (r, vy)
    Jacobian by the chain rule.
Stability
    ``stable``: every eigenvalue has modulus below 1 (the spectral radius rho < 1).
Continuation (:mod:`.continuation`)
    The root search on a grid of angles, fixed points of neighbouring angles joined into
    branches; changes of stability bisected in alpha to :data:`ALPHA_BISECTION_TOL`, ends of
    existence likewise; sub-grid stable windows searched next to local minima of rho below
    1 + :data:`SUBGRID_RHO_MARGIN`.
Orbit search (:mod:`.orbits`)
    Every fixed point (symmetric or not) and every period-2 orbit, by a damped Newton method
    on P^p(x) - x = 0 in the chart from a grid of starts and the local minima of |P^p(x) - x|
    on a dense scan: no sign change of vy' needed. Deduplicated, classified (symmetric,
    asymmetric, period-2), with the eigenvalues of the return map.
Dataset (:mod:`.dataset`)
    :func:`fixed_points_dataset`, bare (CF attributes and provenance come from the data layer).
    The figure is :func:`slipgait.plots.fixed_points.plot_fixed_points`.
"""

from slipgait.analyses.fixed_points.chart import section_from_stereo, stereo_from_section
from slipgait.analyses.fixed_points.continuation import (
    ALPHA_BISECTION_TOL,
    SUBGRID_RHO_MARGIN,
    FixedPointCurves,
    StableRange,
    fixed_point_curves,
)
from slipgait.analyses.fixed_points.dataset import fixed_points_dataset
from slipgait.analyses.fixed_points.jacobian import (
    JACOBIAN_STEP,
    JACOBIAN_TOL,
    eigenvalue_pairs,
    eigenvalues_by_modulus,
    map_jacobian,
    spectral_radius,
    stereo_jacobians,
)
from slipgait.analyses.fixed_points.orbits import Orbit, OrbitSearch, orbit_search, search_orbits
from slipgait.analyses.fixed_points.roots import (
    DEFAULT_GRID,
    FIXED_POINT_R_TOL,
    FixedPoint,
    find_fixed_points,
    fixed_point_at_radius,
)

__all__ = [
    "ALPHA_BISECTION_TOL",
    "DEFAULT_GRID",
    "FIXED_POINT_R_TOL",
    "JACOBIAN_STEP",
    "JACOBIAN_TOL",
    "SUBGRID_RHO_MARGIN",
    "FixedPoint",
    "FixedPointCurves",
    "Orbit",
    "OrbitSearch",
    "StableRange",
    "eigenvalue_pairs",
    "eigenvalues_by_modulus",
    "find_fixed_points",
    "fixed_point_at_radius",
    "fixed_point_curves",
    "fixed_points_dataset",
    "map_jacobian",
    "orbit_search",
    "search_orbits",
    "spectral_radius",
    "section_from_stereo",
    "stereo_from_section",
    "stereo_jacobians",
]
