"""The study's files: the parameter sets' summaries joined into one dataset over its axes.

The analysis (:func:`slipgait.analyses.energy_study.collect_study`) joins bare summaries;
this module reads them, takes every summary's place on the study's axes from its provenance,
checks that they were computed with the same model and integrator (all but the axes'
parameters), and records the settings they share.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import xarray as xr

from slipgait.analyses.energy_study import collect_study
from slipgait.data.attrs import apply_cf_attrs
from slipgait.data.io import open_dataset
from slipgait.data.provenance import (
    CONVENTIONS,
    PARAM_PREFIX,
    build_attrs,
    recorded_settings,
    settings_differences,
    source_commits,
)

__all__ = ["join_energy_summaries", "join_study"]

#: Global attribute of a study listing the git commits of its summaries.
COMMITS_ATTR = "energy_git_commits"


def _point(ds: xr.Dataset, axes: Sequence[str]) -> tuple[float, ...]:
    """The summary's values of the axes: its ``energy`` coordinate, else its provenance."""
    values = []
    for axis in axes:
        if axis in ds.coords:
            values.append(float(ds[axis].values))
        elif f"{PARAM_PREFIX}{axis}" in ds.attrs:
            values.append(float(ds.attrs[f"{PARAM_PREFIX}{axis}"]))
        else:
            raise ValueError(f"summary records no {PARAM_PREFIX}{axis}: it has no provenance")
    return tuple(values)


def join_study(summaries: Sequence[str | Path | xr.Dataset], axes: Sequence[str]) -> xr.Dataset:
    """Read the summaries of a study's parameter sets and join them over its axes.

    Parameters
    ----------
    summaries : sequence of path or xarray.Dataset
        Files written from :func:`slipgait.analyses.energy_study.summarize_energy` with their
        provenance (one per parameter set, e.g. ``results_dir/E820_k12000/energy_summary.nc``),
        or the datasets themselves, in any order; together the full grid of the axes.
    axes : sequence of str
        The study's axes: one or two of ``energy``, ``m``, ``k``, ``r0``, ``g``, in that
        order (``("energy",)`` for the energy study).

    Returns
    -------
    xarray.Dataset
        The study (:func:`slipgait.analyses.energy_study.collect_study`), dims ``axes``,
        with CF attributes and, as global attributes, ``Conventions``, the parameters and
        tolerances shared by all sets (``param_*``, ``tolerance_*``; none of the axes'
        parameters), ``max_steps``, ``viability_threshold``, ``n_point``,
        ``slipgait_version``, ``git_commit``, ``created`` and ``energy_git_commits`` (the
        commits of the summaries).

    Raises
    ------
    ValueError
        If there are no summaries, a set repeats, they do not fill the grid, or they differ in
        parameters other than the axes', tolerances, ``max_steps``, gaits, pairs or angles.
    """
    axes = tuple(axes)
    datasets = [s if isinstance(s, xr.Dataset) else open_dataset(s) for s in summaries]
    if len(datasets) == 0:
        raise ValueError("no energy summaries to collect")
    ignore = tuple(f"{PARAM_PREFIX}{axis}" for axis in axes)
    points = [_point(ds, axes) for ds in datasets]
    first = datasets[0]
    for ds, point in zip(datasets[1:], points[1:], strict=True):
        diff = settings_differences(ds, first, ignore=ignore)
        if diff:
            where = (
                f"E = {point[0]:g} J"
                if axes == ("energy",)
                else ", ".join(f"{a} = {v:g}" for a, v in zip(axes, point, strict=True))
            )
            raise ValueError(
                f"summary of {where} was computed with other settings: {', '.join(diff)}"
            )
    study = collect_study(datasets, axes, points)
    shared = {k: v for k, v in recorded_settings(first).items() if k not in ignore}
    attrs: dict[str, Any] = {"title": study.attrs["title"], "Conventions": CONVENTIONS}
    attrs.update(shared)
    attrs.update({k: v for k, v in study.attrs.items() if k != "title"})
    attrs.update(build_attrs())
    attrs[COMMITS_ATTR] = " ".join(source_commits(datasets))
    study.attrs = attrs
    return apply_cf_attrs(study)


def join_energy_summaries(summaries: Sequence[str | Path | xr.Dataset]) -> xr.Dataset:
    """Read per-energy summaries and join them into the energy study (:func:`join_study`).

    Parameters
    ----------
    summaries : sequence of path or xarray.Dataset
        Summaries with provenance, one per energy (``results_dir/E{energy}/energy_summary.nc``).

    Returns
    -------
    xarray.Dataset
        The study over ``energy``; global attributes as :func:`join_study` (no
        ``param_energy``).

    Raises
    ------
    ValueError
        As :func:`join_study`.
    """
    return join_study(summaries, ("energy",))
