"""Check of the paper's quantitative statements against the computed regions.

:func:`evaluate_claims` returns one record per statement of the paper's Results (and one of
its Discussion that the Results figures support); the form of a record is in
:mod:`.common`. Every record has a three-state verdict (:class:`~slipgait.analyses.terms.Verdict`):
*reproduced*, *not reproduced* or *not testable here*, and the reason in numbers. A compound
claim is split into its parts (``part``: the running basin's observation and explanation).

The criteria are fixed here, before looking at any data, and are stated in every record; they
are never adjusted to a result. The terms are those of :mod:`slipgait.analyses.terms`: a
fraction "of the disk" (or of the stance domain r < r0) is area-weighted on the mesh
(:func:`~slipgait.analyses.terms.disk_fraction`), not a share of vertices; a vertex *at the
cap* (``steps >= max_steps``) is on the plateau, the stand-in for E_inf (the paper's 25-step
cap); the stable set is |vy| < 1e-3 m/s. Measured numbers are floats, NaN where undefined
(the data layer's JSON writer turns NaN into ``null``).

Modules: :mod:`.finite` (step counts, plateaus, the running basin), :mod:`.regions`
(E_inf, viability, one-step regions, transitions).
"""

from __future__ import annotations

from typing import Any

import xarray as xr

from slipgait.analyses.claims.common import check_inputs, gather_inputs
from slipgait.analyses.claims.finite import (
    plateau_w_gr,
    running_basin_explained,
    running_basin_invisible,
    running_hardest,
    running_mean_steps,
)
from slipgait.analyses.claims.regions import (
    einf_disjoint,
    one_step_almost_any_point,
    one_step_extended_region,
    stability_implies_viability,
    transitions_exist,
    viability_encloses_einf,
    viability_range,
)
from slipgait.analyses.terms import VERDICTS, Verdict
from slipgait.params import Params

__all__ = ["CLAIM_IDS", "VERDICTS", "Verdict", "evaluate_claims"]

_CLAIMS = (
    running_mean_steps,
    plateau_w_gr,
    running_hardest,
    einf_disjoint,
    running_basin_invisible,
    running_basin_explained,
    viability_range,
    stability_implies_viability,
    one_step_extended_region,
    one_step_almost_any_point,
    transitions_exist,
    viability_encloses_einf,
)

#: Identifiers of the claims, in report order.
CLAIM_IDS = (
    "running_mean_steps",
    "plateau_W_GR",
    "running_hardest",
    "einf_disjoint",
    "running_basin_invisible",
    "running_basin_explained",
    "viability_range",
    "stability_implies_viability",
    "one_step_extended_region",
    "one_step_almost_any_point",
    "transitions_exist",
    "viability_encloses_einf",
)


def evaluate_claims(
    maps: xr.Dataset,
    regions: xr.Dataset,
    params: Params,
    mesh: xr.Dataset,
    fixed_points: xr.Dataset | None = None,
    orbits: dict[str, Any] | None = None,
    mean_reading: str = "reached",
    steps_per_alpha: dict[str, Any] | None = None,
) -> list[dict]:
    """Evaluate the paper's quantitative statements on one energy's results.

    Parameters
    ----------
    maps : xarray.Dataset
        One-step maps (for the angle grid).
    regions : xarray.Dataset
        Output of :func:`slipgait.analyses.regions.compute_regions` for the same mesh.
    params : slipgait.Params
        Model parameters of that energy.
    mesh : xarray.Dataset
        The mesh of the regions (``triangles``, ``r_hat``, ``vy_hat``): the area weights of
        the fractions of the disk and the triangles of the plateau.
    fixed_points : xarray.Dataset, optional
        The continuation of the symmetric fixed points (``fixed_points.nc``).
    orbits : dict, optional
        The orbit search (:meth:`slipgait.analyses.fixed_points.orbits.OrbitSearch.as_dict`,
        ``orbits.json``). Without both, the running basin's explanation is not testable.
    mean_reading : str, optional
        How the mean step counts are taken (:data:`~.common.MEAN_READINGS`); the default is
        the claims' reading, the others are variants (:mod:`.variants`).
    steps_per_alpha : dict of str to numpy.ndarray, optional
        Constant-angle counts per gait, shape (n_alpha, n_point); needed by the "pairs" reading.

    Returns
    -------
    list of dict
        One record per claim, in the order of :data:`CLAIM_IDS`; keys ``id``, ``section``,
        ``part``, ``statement``, ``criterion``, ``measured`` (numbers; NaN where undefined),
        ``verdict`` (a :class:`Verdict` value), ``reason``, ``reproduced`` (bool: the verdict
        is "reproduced"), ``sentence``.

    Raises
    ------
    ValueError
        If the regions dataset lacks a gait, a pair or a variable the claims need, the mesh
        is not the regions' mesh, or the fixed points or the orbit record lack their keys.
    """
    check_inputs(regions, mesh)
    d = gather_inputs(
        maps, regions, params, mesh, fixed_points, orbits, mean_reading, steps_per_alpha
    )
    return [claim(d) for claim in _CLAIMS]
