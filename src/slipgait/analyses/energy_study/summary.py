"""One energy's summary, the study over the energies, and what it says about W and R."""

from __future__ import annotations

from collections.abc import Sequence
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
from slipgait.vocabulary import GAITS, TRANSITION_PAIRS, Gait, GaitPair

__all__ = ["coexistence_summary", "collect_energy_study", "summarize_energy"]

_PAIRS = tuple(p.label for p in TRANSITION_PAIRS)
_RANGE_SUFFIXES = ("_alpha_min", "_alpha_max", "_alpha_width")
# global attributes that are the analysis' own settings: equal across the energies of a study
_ANALYSIS_SETTINGS = ("max_steps", "viability_threshold")


def _check_energy(params: Params, **inputs: xr.Dataset) -> None:
    """Raise ValueError if an input records another energy than ``params``."""
    for name, ds in inputs.items():
        e = ds.attrs.get("param_energy", ds.attrs.get("energy"))
        if e is not None and not np.isclose(float(e), params.energy, rtol=1e-12, atol=0.0):
            raise ValueError(f"{name} is at E = {float(e)!r} J but params at {params.energy!r} J")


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
    """Region sizes and angle ranges of one energy.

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


def _check_compatible(datasets: Sequence[xr.Dataset], energies: Sequence[float]) -> None:
    first = datasets[0]
    for ds, energy in zip(datasets[1:], energies[1:], strict=True):
        diff = [
            k for k in _ANALYSIS_SETTINGS if not np.array_equal(ds.attrs.get(k), first.attrs.get(k))
        ]
        if diff:
            raise ValueError(
                f"summary of E = {energy:g} J was computed with other settings: {', '.join(diff)}"
            )
        for dim in ("gait", "pair", "alpha"):
            if not np.array_equal(ds[dim].values, first[dim].values):
                raise ValueError(f"summary of E = {energy:g} J has another {dim!r} coordinate")


def collect_energy_study(summaries: Sequence[xr.Dataset]) -> xr.Dataset:
    """Join the per-energy summaries into one dataset along ``energy``.

    The summaries' model parameters and tolerances are not compared here: that is the
    provenance the data layer reads (:func:`slipgait.data.energy_study.join_energy_summaries`
    checks them, joins the files with this function and records the shared settings).

    Parameters
    ----------
    summaries : sequence of xarray.Dataset
        Outputs of :func:`summarize_energy` (one per energy), in any order.

    Returns
    -------
    xarray.Dataset
        Dims ``energy`` (increasing), ``gait``, ``pair``, ``alpha``; every variable of the
        summaries with ``energy`` prepended; global attributes ``title`` and the summaries'
        ``max_steps``, ``viability_threshold``, ``n_point``. Bare (no CF attributes).

    Raises
    ------
    ValueError
        If there are no summaries, an energy repeats, or they differ in ``max_steps``, the
        viability threshold, the gaits, pairs or angle grid.
    """
    if len(summaries) == 0:
        raise ValueError("no energy summaries to collect")
    energies = [float(ds["energy"].values) for ds in summaries]
    if len(set(energies)) != len(energies):
        raise ValueError(f"an energy appears more than once among the summaries: {energies}")
    _check_compatible(summaries, energies)
    order = np.argsort(energies)
    joined = xr.concat(
        [summaries[i].expand_dims("energy") for i in order],
        dim="energy",
        data_vars="all",
        coords="different",
        compat="equals",
        join="exact",
        combine_attrs="drop",
    )
    first = summaries[0]
    attrs: dict[str, Any] = {
        "title": "energy study: region sizes and angle ranges against the total energy"
    }
    for key in (*_ANALYSIS_SETTINGS, "n_point"):
        if key in first.attrs:
            attrs[key] = first.attrs[key]
    joined.attrs = attrs
    return joined


def coexistence_summary(study: xr.Dataset) -> dict[str, Any]:
    """Energies at which walking and running coexist, and where transitions between them exist.

    Parameters
    ----------
    study : xarray.Dataset
        Output of :func:`collect_energy_study`.

    Returns
    -------
    dict
        ``energies`` (list of float [J], increasing) and, each a list of the energies where the
        statement holds:

        - ``plateau``: ``{gait: [...]}``, ``frac_finite_stable > 0`` (a 25-step plateau);
        - ``self_stable``: ``{gait: [...]}``, a stable fixed point exists (empty lists where no
          fixed points were computed; ``fixed_points_energies`` lists where they were);
        - ``viable``: ``{gait: [...]}``, ``frac_viable_2deg > 0`` (one step with a 2° window);
        - ``coexist_viable``: W and R both have a V(2°) region;
        - ``coexist_plateau``: W and R both have a plateau;
        - ``coexist_self_stable``: W and R both have a stable fixed point;
        - ``transition``: ``{pair: [...]}``, the pair has at least one transition point;
        - ``walk_to_run``: a W -> R transition exists (pair W->R);
        - ``run_to_walk``: an R -> W transition through GR exists (pairs R->GR and GR->W).

    Raises
    ------
    ValueError
        If the study lacks a variable.
    """
    need = (
        "frac_finite_stable",
        "frac_viable_2deg",
        "self_stable_alpha_min",
        "has_fixed_points",
        "n_transition_points",
    )
    missing = [name for name in need if name not in study]
    if missing:
        raise ValueError(f"energy study lacks variables {missing}")
    energies = [float(e) for e in study["energy"].values]

    def where(mask: np.ndarray) -> list[float]:
        return [e for e, m in zip(energies, np.asarray(mask, dtype=bool), strict=True) if m]

    def both(by_gait: dict[str, list[float]]) -> list[float]:
        return [e for e in by_gait[Gait.W.name] if e in by_gait[Gait.R.name]]

    # a gait has a plateau at an energy iff its plateau set has area (a vertex at the cap)
    plateau = {g: where(study["frac_finite_stable"].sel(gait=g).values > 0.0) for g in GAITS}
    viable = {g: where(study["frac_viable_2deg"].sel(gait=g).values > 0.0) for g in GAITS}
    has_fp = study["has_fixed_points"].values == 1
    self_stable = {
        g: where(has_fp & np.isfinite(study["self_stable_alpha_min"].sel(gait=g).values))
        for g in GAITS
    }
    transition = {p: where(study["n_transition_points"].sel(pair=p).values > 0) for p in _PAIRS}
    run_gr, gr_walk = GaitPair(Gait.R, Gait.GR).label, GaitPair(Gait.GR, Gait.W).label
    return {
        "energies": energies,
        "plateau": plateau,
        "self_stable": self_stable,
        "fixed_points_energies": where(has_fp),
        "viable": viable,
        "coexist_viable": both(viable),
        "coexist_plateau": both(plateau),
        "coexist_self_stable": both(self_stable),
        "transition": transition,
        "walk_to_run": list(transition[GaitPair(Gait.W, Gait.R).label]),
        "run_to_walk": [e for e in transition[run_gr] if e in transition[gr_walk]],
    }
