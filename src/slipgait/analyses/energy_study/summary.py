"""One parameter set's summary: region sizes and angle ranges (the study joins them)."""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr

from slipgait.analyses.energy_study.angles import (
    angle_range,
    flagged_intervals,
    plateau_angles,
    self_stable_ranges,
)
from slipgait.analyses.energy_study.sizes import FRACTION_NAMES, cap_of, region_sizes
from slipgait.analyses.terms import VIABILITY_THRESHOLD, disk_fraction_below
from slipgait.params import Params, Tolerances
from slipgait.vocabulary import GAITS, TRANSITION_PAIRS

__all__ = ["ANALYSIS_SETTINGS", "summarize_energy"]

_PAIRS = tuple(p.label for p in TRANSITION_PAIRS)
_RANGE_SUFFIXES = ("_alpha_min", "_alpha_max", "_alpha_width")
#: Global attributes that are the analysis' own settings: equal across the sets of a study.
ANALYSIS_SETTINGS = ("max_steps", "viability_threshold")


def _check_energy(params: Params, **inputs: xr.Dataset) -> None:
    """Raise ValueError if an input records another parameter set than ``params``."""
    for name, ds in inputs.items():
        e = ds.attrs.get("param_energy", ds.attrs.get("energy"))
        if e is not None and not np.isclose(float(e), params.energy, rtol=1e-12, atol=0.0):
            raise ValueError(f"{name} is at E = {float(e)!r} J but params at {params.energy!r} J")
        for key in ("m", "k", "r0", "g"):
            value = ds.attrs.get(f"param_{key}")
            if value is not None and float(value) != float(getattr(params, key)):
                raise ValueError(
                    f"{name} is at {key} = {float(value)!r} but params at {getattr(params, key)!r}"
                )


def _ranges(alphas, plateau, fixed_points) -> dict[str, tuple[str, np.ndarray]]:
    """Variables plateau_alpha_* and self_stable_alpha_* (gait) [degree]."""
    data: dict[str, tuple[str, np.ndarray]] = {}
    ranges = np.array(
        [angle_range(flagged_intervals(alphas, plateau[g])) for g in range(len(GAITS))]
    )
    for k, suffix in enumerate(_RANGE_SUFFIXES):
        data[f"plateau{suffix}"] = ("gait", ranges[:, k])
    if fixed_points is not None:
        stable_ranges = self_stable_ranges(fixed_points)
        ss = np.array([angle_range(stable_ranges[g]) for g in GAITS])
    else:
        ss = np.full((len(GAITS), 3), np.nan)
    for k, suffix in enumerate(_RANGE_SUFFIXES):
        data[f"self_stable{suffix}"] = ("gait", ss[:, k])
    return data


def summarize_energy(
    regions: xr.Dataset,
    mesh: xr.Dataset,
    maps: xr.Dataset,
    params: Params,
    tol: Tolerances,
    fixed_points: xr.Dataset | None = None,
    max_steps: int | None = None,
    threads: int = 1,
) -> xr.Dataset:
    """Region sizes and angle ranges of one parameter set (its energy and k, m, r0, g).

    Parameters
    ----------
    regions : xarray.Dataset
        Regions of the energy (:func:`slipgait.analyses.regions.compute_regions`).
    mesh : xarray.Dataset
        Its mesh.
    maps : xarray.Dataset
        Its one-step maps (for the plateau angles).
    params : slipgait.Params
        Model parameters (with the energy) [SI units].
    tol : slipgait.Tolerances
        Integrator tolerances of the maps.
    fixed_points : xarray.Dataset, optional
        Fixed points of the one-step maps (see
        :func:`~slipgait.analyses.energy_study.angles.self_stable_angles`); without it the
        ``self_stable_*`` variables are NaN and ``has_fixed_points`` is 0.
    max_steps : int, optional
        Cap [-]; default: the ``max_steps`` attribute of ``regions``.
    threads : int, optional
        Numba threads for the plateau simulations [-].

    Returns
    -------
    xarray.Dataset
        Scalar coordinate ``energy`` [J]; dims ``gait``, ``pair``, ``alpha``; the variables of
        :mod:`slipgait.analyses.energy_study`; global attributes ``title``, ``max_steps``,
        ``viability_threshold`` and ``n_point``. Bare: the data layer adds the CF attributes
        and the provenance when it writes the summary.

    Raises
    ------
    ValueError
        If the inputs do not belong together (points, energy) or lack a variable.
    """
    cap = cap_of(regions, max_steps)
    _check_energy(params, regions=regions, mesh=mesh, maps=maps)
    sizes = region_sizes(regions, mesh, cap)
    plateau = plateau_angles(regions, maps, params, tol, cap, threads)
    alphas = np.asarray(maps["alpha"].values, dtype=np.float64)
    data: dict[str, Any] = {}
    for name in (*FRACTION_NAMES, "mean_steps"):
        data[name] = ("gait", np.array([sizes[name][g] for g in GAITS], dtype=np.float64))
    data["frac_transition"] = (
        "pair",
        np.array([sizes["frac_transition"][p] for p in _PAIRS], dtype=np.float64),
    )
    data["n_transition_points"] = (
        "pair",
        np.array([sizes["n_transition_points"][p] for p in _PAIRS], dtype=np.int32),
    )
    data["plateau"] = (("gait", "alpha"), plateau.astype(np.int8))
    data.update(_ranges(alphas, plateau, fixed_points))
    data["has_fixed_points"] = ((), np.int8(fixed_points is not None))
    data["L"] = ((), float(params.L))
    # the part r < r0 of the disk, where a stance is possible (exact)
    data["frac_stance_domain"] = ((), disk_fraction_below(params.L, params.r0 - params.r_offset))
    return xr.Dataset(
        data_vars=data,
        coords={
            "energy": ((), float(params.energy)),
            "gait": ("gait", list(GAITS)),
            "pair": ("pair", list(_PAIRS)),
            "alpha": ("alpha", alphas),
        },
        attrs={
            "title": "energy study: region sizes and angle ranges of one energy",
            "max_steps": np.int32(cap),
            "viability_threshold": VIABILITY_THRESHOLD,
            "n_point": np.int32(mesh.sizes["point"]),
        },
    )
