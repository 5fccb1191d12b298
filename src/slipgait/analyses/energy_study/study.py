"""The study: the parameter sets' summaries joined over its axes, and what it says of W and R."""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from typing import Any

import numpy as np
import xarray as xr

from slipgait.analyses.energy_study.summary import ANALYSIS_SETTINGS
from slipgait.vocabulary import GAITS, TRANSITION_PAIRS, Gait, GaitPair

__all__ = [
    "STUDY_PARAMS",
    "coexistence_summary",
    "collect_energy_study",
    "collect_study",
    "study_axes",
]

#: The parameters a study can vary (fields of slipgait.Params), in the order of its axes.
STUDY_PARAMS = ("energy", "m", "k", "r0", "g")

_PAIRS = tuple(p.label for p in TRANSITION_PAIRS)
_ENERGY_TITLE = "energy study: region sizes and angle ranges against the total energy"


def _label(axes: Sequence[str], point: Sequence[float]) -> str:
    """``E = 820 J`` (an energy study, as its messages always said), else ``k = 12000``."""
    if tuple(axes) == ("energy",):
        return f"E = {point[0]:g} J"
    return ", ".join(f"{a} = {v:g}" for a, v in zip(axes, point, strict=True))


def _check_axes(axes: Sequence[str]) -> tuple[str, ...]:
    axes = tuple(axes)
    if (
        not 1 <= len(axes) <= 2
        or any(a not in STUDY_PARAMS for a in axes)
        or len(set(axes)) < len(axes)
    ):
        raise ValueError(f"a study has one or two distinct axes of {STUDY_PARAMS}, got {axes!r}")
    return axes


def _check_grid(axes: tuple[str, ...], points: list[tuple[float, ...]]) -> list[np.ndarray]:
    """The sorted values of every axis; ValueError unless the points are their full grid."""
    if len(set(points)) != len(points):
        raise ValueError(f"a parameter set appears more than once among the summaries: {points}")
    values = [np.unique([p[i] for p in points]) for i in range(len(axes))]
    grid = set(itertools.product(*(v.tolist() for v in values)))
    missing = sorted(grid - set(points))
    if missing:
        labels = "; ".join(_label(axes, p) for p in missing)
        raise ValueError(f"the summaries do not fill the grid of {', '.join(axes)}: no {labels}")
    return values


def _check_compatible(datasets: Sequence[xr.Dataset], labels: Sequence[str]) -> None:
    first = datasets[0]
    for ds, label in zip(datasets[1:], labels[1:], strict=True):
        diff = [
            k for k in ANALYSIS_SETTINGS if not np.array_equal(ds.attrs.get(k), first.attrs.get(k))
        ]
        if diff:
            raise ValueError(
                f"summary of {label} was computed with other settings: {', '.join(diff)}"
            )
        for dim in ("gait", "pair", "alpha"):
            if not np.array_equal(ds[dim].values, first[dim].values):
                raise ValueError(f"summary of {label} has another {dim!r} coordinate")


def _placed(ds: xr.Dataset, axes: tuple[str, ...], point: tuple[float, ...]) -> xr.Dataset:
    """A summary with its axes' values as scalar coordinates (and no other parameter's)."""
    if "energy" in ds.coords and "energy" not in axes:
        ds = ds.drop_vars("energy")  # held: a shared setting of the study, not a coordinate
    for axis, value in zip(axes, point, strict=True):
        if axis in ds.coords:
            if float(ds[axis].values) != value:
                raise ValueError(f"summary at {axis} = {float(ds[axis].values)!r}, not {value!r}")
            continue
        ds = ds.assign_coords({axis: ((), np.float64(value))})
    return ds


def _concat(datasets: list[xr.Dataset], dim: str) -> xr.Dataset:
    return xr.concat(
        [ds.expand_dims(dim) for ds in datasets],
        dim=dim,
        data_vars="all",
        coords="different",
        compat="equals",
        join="exact",
        combine_attrs="drop",
    )


def collect_study(
    summaries: Sequence[xr.Dataset],
    axes: Sequence[str],
    points: Sequence[Sequence[float]],
) -> xr.Dataset:
    """Join the summaries of a study's parameter sets into one dataset over its axes.

    The summaries' model parameters and tolerances are not compared here: that is the
    provenance the data layer reads (:func:`slipgait.data.energy_study.join_study` checks
    them, takes the points from them and joins the files with this function).

    Parameters
    ----------
    summaries : sequence of xarray.Dataset
        Outputs of :func:`~slipgait.analyses.energy_study.summarize_energy`, one per
        parameter set, in any order.
    axes : sequence of str
        The study's axes, one or two of :data:`STUDY_PARAMS` (``("energy",)``, ``("k",)``,
        ``("energy", "k")`` ...).
    points : sequence of sequence of float
        The axes' values of every summary [their units], in the order of ``summaries``;
        together the full grid of the axes' values.

    Returns
    -------
    xarray.Dataset
        Dims ``axes`` (each increasing), ``gait``, ``pair``, ``alpha``; every variable of the
        summaries with the axes prepended; global attributes ``title`` and the summaries'
        ``max_steps``, ``viability_threshold``, ``n_point``. A summary's scalar ``energy``
        is dropped when the energy is not an axis. Bare (no CF attributes).

    Raises
    ------
    ValueError
        If there are no summaries, a point repeats, the points are not a full grid, or the
        summaries differ in ``max_steps``, the viability threshold, gaits, pairs or angles.
    """
    axes = _check_axes(axes)
    if len(summaries) == 0:
        raise ValueError("no energy summaries to collect")
    keys = [tuple(float(v) for v in p) for p in points]
    if len(keys) != len(summaries) or any(len(k) != len(axes) for k in keys):
        raise ValueError(f"need one point of {len(axes)} values per summary, got {points!r}")
    values = _check_grid(axes, keys)
    _check_compatible(summaries, [_label(axes, k) for k in keys])
    placed = {k: _placed(ds, axes, k) for ds, k in zip(summaries, keys, strict=True)}
    if len(axes) == 1:
        joined = _concat([placed[(v,)] for v in values[0].tolist()], axes[0])
    else:
        rows = [
            _concat([placed[(v0, v1)] for v1 in values[1].tolist()], axes[1])
            for v0 in values[0].tolist()
        ]
        joined = _concat(rows, axes[0])
    first = summaries[0]
    what = " and ".join(axes)
    attrs: dict[str, Any] = {
        "title": _ENERGY_TITLE
        if axes == ("energy",)
        else f"parameter study: region sizes and angle ranges against {what}"
    }
    for key in (*ANALYSIS_SETTINGS, "n_point"):
        if key in first.attrs:
            attrs[key] = first.attrs[key]
    joined.attrs = attrs
    return joined


def collect_energy_study(summaries: Sequence[xr.Dataset]) -> xr.Dataset:
    """Join per-energy summaries along ``energy`` (:func:`collect_study` of the energy axis).

    Parameters
    ----------
    summaries : sequence of xarray.Dataset
        Outputs of :func:`~slipgait.analyses.energy_study.summarize_energy` (one per
        energy, each with its scalar ``energy`` [J]), in any order.

    Returns
    -------
    xarray.Dataset
        Dims ``energy`` (increasing), ``gait``, ``pair``, ``alpha``.

    Raises
    ------
    ValueError
        As :func:`collect_study`; "more than once" if an energy repeats.
    """
    energies = [(float(ds["energy"].values),) for ds in summaries]
    return collect_study(summaries, ("energy",), energies)


def study_axes(study: xr.Dataset) -> tuple[str, ...]:
    """The axes of a study dataset: the dims of ``frac_finite_stable`` before ``gait``.

    Raises
    ------
    ValueError
        If the dataset has no ``frac_finite_stable`` or its axes are not a study's.
    """
    if "frac_finite_stable" not in study:
        raise ValueError("study lacks variable 'frac_finite_stable'")
    return _check_axes([d for d in study["frac_finite_stable"].dims if d != "gait"])


def _flat(study: xr.Dataset, name: str, axes: tuple[str, ...], label_dim: str | None = None):
    """Values of a variable, one row per parameter set in C order of the axes."""
    var = study[name]
    dims = (*axes, label_dim) if label_dim else axes
    values = np.asarray(var.transpose(*dims).values)
    n = int(np.prod([study.sizes[a] for a in axes]))
    return values.reshape(n, -1) if label_dim else values.reshape(n)


def coexistence_summary(study: xr.Dataset) -> dict[str, Any]:
    """Parameter sets at which walking and running coexist, and where one turns into the other.

    Parameters
    ----------
    study : xarray.Dataset
        Output of :func:`collect_study` (or :func:`collect_energy_study`).

    Returns
    -------
    dict
        ``axes`` (the study's axes) and ``points``: every parameter set, in C order of the
        axes (a float per set for one axis, e.g. the energies [J]; a tuple of the axes'
        values for two). Then, each a list of the points where the statement holds:

        - ``plateau``: ``{gait: [...]}``, ``frac_finite_stable > 0`` (a 25-step plateau);
        - ``self_stable``: ``{gait: [...]}``, a stable fixed point exists (empty lists where no
          fixed points were computed; ``fixed_points_at`` lists where they were);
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
        raise ValueError(f"study lacks variables {missing}")
    axes = study_axes(study)
    grid = itertools.product(*(study[a].values.tolist() for a in axes))
    points = [p[0] if len(axes) == 1 else tuple(p) for p in grid]

    def where(mask: np.ndarray) -> list:
        return [p for p, m in zip(points, np.asarray(mask, dtype=bool), strict=True) if m]

    def both(by_gait: dict[str, list]) -> list:
        return [p for p in by_gait[Gait.W.name] if p in by_gait[Gait.R.name]]

    def by_label(name: str, dim: str, labels: Sequence[str]) -> dict[str, np.ndarray]:
        flat = _flat(study, name, axes, dim)
        order = [str(v) for v in study[dim].values]
        return {label: flat[:, order.index(label)] for label in labels}

    # a gait has a plateau at a set iff its plateau set has area (a vertex at the cap)
    plateau = {g: where(v > 0.0) for g, v in by_label("frac_finite_stable", "gait", GAITS).items()}
    viable = {g: where(v > 0.0) for g, v in by_label("frac_viable_2deg", "gait", GAITS).items()}
    has_fp = _flat(study, "has_fixed_points", axes) == 1
    lo = by_label("self_stable_alpha_min", "gait", GAITS)
    self_stable = {g: where(has_fp & np.isfinite(lo[g])) for g in GAITS}
    counts = by_label("n_transition_points", "pair", _PAIRS)
    transition = {p: where(counts[p] > 0) for p in _PAIRS}
    run_gr, gr_walk = GaitPair(Gait.R, Gait.GR).label, GaitPair(Gait.GR, Gait.W).label
    return {
        "axes": axes,
        "points": points,
        "plateau": plateau,
        "self_stable": self_stable,
        "fixed_points_at": where(has_fp),
        "viable": viable,
        "coexist_viable": both(viable),
        "coexist_plateau": both(plateau),
        "coexist_self_stable": both(self_stable),
        "transition": transition,
        "walk_to_run": list(transition[GaitPair(Gait.W, Gait.R).label]),
        "run_to_walk": [p for p in transition[run_gr] if p in transition[gr_walk]],
    }
