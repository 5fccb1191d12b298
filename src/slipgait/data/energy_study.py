"""The energy study's files: the per-energy summaries joined into one dataset.

The analysis (:func:`slipgait.analyses.energy_study.collect_energy_study`) joins bare
summaries; this module reads them, checks from their provenance that they were computed with
the same model and integrator (all but the energy), and records the settings they share.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import xarray as xr

from slipgait.analyses.energy_study import collect_energy_study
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

__all__ = ["join_energy_summaries"]

# the one setting that differs between the energies of a study
_ENERGY = f"{PARAM_PREFIX}energy"


def join_energy_summaries(summaries: Sequence[str | Path | xr.Dataset]) -> xr.Dataset:
    """Read the per-energy summaries and join them into the energy study.

    Parameters
    ----------
    summaries : sequence of path or xarray.Dataset
        Files written from :func:`slipgait.analyses.energy_study.summarize_energy` with their
        provenance (one per energy, e.g. ``results_dir/E{energy}/energy_summary.nc``), or the
        datasets themselves, in any order.

    Returns
    -------
    xarray.Dataset
        The study (:func:`slipgait.analyses.energy_study.collect_energy_study`) with CF
        attributes and, as global attributes, ``Conventions``, the parameters and tolerances
        shared by all energies (``param_m``, ``param_k``, ``param_r0``, ``param_g``,
        ``tolerance_*``; no ``param_energy``), ``max_steps``, ``viability_threshold``,
        ``n_point``, ``slipgait_version``, ``git_commit``, ``created`` and
        ``energy_git_commits`` (the commits of the summaries).

    Raises
    ------
    ValueError
        If there are no summaries, an energy repeats, or they differ in parameters other than
        the energy, tolerances, ``max_steps``, gaits, pairs or angle grid.
    """
    datasets = [s if isinstance(s, xr.Dataset) else open_dataset(s) for s in summaries]
    if len(datasets) == 0:
        raise ValueError("no energy summaries to collect")
    first = datasets[0]
    for ds in datasets[1:]:
        diff = settings_differences(ds, first, ignore=(_ENERGY,))
        if diff:
            energy = float(ds["energy"].values)
            raise ValueError(
                f"summary of E = {energy:g} J was computed with other settings: {', '.join(diff)}"
            )
    study = collect_energy_study(datasets)
    shared = {k: v for k, v in recorded_settings(first).items() if k != _ENERGY}
    attrs: dict[str, Any] = {"title": study.attrs["title"], "Conventions": CONVENTIONS}
    attrs.update(shared)
    attrs.update({k: v for k, v in study.attrs.items() if k != "title"})
    attrs.update(build_attrs())
    attrs["energy_git_commits"] = " ".join(source_commits(datasets))
    study.attrs = attrs
    return apply_cf_attrs(study)
