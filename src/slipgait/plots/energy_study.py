"""Figures of a parameter study: region sizes and sustaining angles against its axes.

A study over one axis (the energy study, a study over k ...) draws one curve per gait or
pair against that axis; a study over two axes draws, against the first, one curve per value
of the second (colours of :data:`slipgait.plots.style.SEQUENTIAL_CMAP`), one panel per gait.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import matplotlib as mpl
import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from slipgait.analyses.energy_study import study_axes
from slipgait.analyses.terms import VIABILITY_THRESHOLD
from slipgait.data.io import save_figure
from slipgait.data.paths import study_figures
from slipgait.plots.style import (
    LABELS,
    SEQUENTIAL_CMAP,
    STABLE_SET_TEX,
    gait_color,
    gait_title,
    label,
    pair_color,
    unit_text,
)
from slipgait.vocabulary import GAITS, TRANSITION_PAIRS, Gait

__all__ = ["axis_label", "plot_energy_angles", "plot_energy_study", "write_energy_figures"]

# markers tell the gaits and the pairs apart in print, where the colours may not
_GAIT_MARKERS = {Gait.R.name: "o", Gait.W.name: "s", Gait.GR.name: "^"}
_PAIR_MARKERS = ("o", "s", "^", "D")
_FRACTION_TITLES = {
    "frac_finite_stable": "finite stability: at least max_steps steps",
    "frac_viable_2deg": f"viability: window of at least {VIABILITY_THRESHOLD:g}°",
    "frac_one_step_to_stable": f"one step into ${STABLE_SET_TEX}$ m/s",
}
_TRANSITION_TITLE = f"transition step into V({VIABILITY_THRESHOLD:g}°) of the target gait"
_SYMBOLS = {"m": "$m$", "r0": "$r_0$", "g": "$g$"}


def axis_label(study: xr.Dataset, axis: str) -> str:
    """Axis label of a study axis: the style's label, else its CF long name and unit."""
    if axis in LABELS:
        return label(axis)
    attrs = study[axis].attrs
    words = str(attrs.get("long_name", axis))
    return f"{words} {_SYMBOLS.get(axis, axis)} [{unit_text(attrs.get('units'))}]"


def _value_text(study: xr.Dataset, axis: str, value: float) -> str:
    """``k = 12000 N/m``: one value of an axis, for legends and titles."""
    symbol = {"energy": "E"}.get(axis, _SYMBOLS.get(axis, axis).strip("$"))
    units = unit_text(study[axis].attrs.get("units", "J" if axis == "energy" else None))
    return f"${symbol}$ = {value:g} {units}".rstrip()


def _words(study: xr.Dataset, axis: str) -> str:
    return "the energy" if axis == "energy" else str(study[axis].attrs.get("long_name", axis))


def _gait_style(gait: str) -> dict[str, Any]:
    return {"color": gait_color(gait), "marker": _GAIT_MARKERS[gait], "label": gait_title(gait)}


def _new_figure(n_rows: int, n_cols: int, size: tuple[float, float]) -> tuple[Figure, Any]:
    fig = Figure(figsize=size, layout="constrained")
    axes = fig.subplots(n_rows, n_cols, squeeze=False)
    return fig, axes


def _frame(ax, study: xr.Dataset, axis: str, ylabel: str = "area fraction of the disk [-]"):
    ax.set_xlabel(axis_label(study, axis))
    ax.set_ylabel(ylabel)
    ax.set_ylim(bottom=0.0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)


def _sizes_one_axis(study: xr.Dataset, axis: str) -> Figure:
    x = np.asarray(study[axis].values, dtype=np.float64)
    cap = study.attrs.get("max_steps", "max_steps")
    fig, axes = _new_figure(2, 2, (10.0, 7.5))
    for ax, name in zip(axes.flat[:3], _FRACTION_TITLES, strict=True):
        for gait in GAITS:
            ax.plot(x, study[name].sel(gait=gait).values, **_gait_style(gait), lw=1.5, ms=5)
        ax.set_title(_FRACTION_TITLES[name].replace("max_steps", str(cap)), fontsize=10)
    ax = axes.flat[3]
    for pair, marker in zip(TRANSITION_PAIRS, _PAIR_MARKERS, strict=True):
        values = study["frac_transition"].sel(pair=pair.label).values
        ax.plot(x, values, label=pair.label, color=pair_color(pair), marker=marker, lw=1.5, ms=5)
    ax.set_title(_TRANSITION_TITLE, fontsize=10)
    for ax in axes.flat:
        _frame(ax, study, axis)
    fig.suptitle(f"Region sizes on the section S against {_words(study, axis)}")
    return fig


def _series_colors(n: int) -> list:
    """``n`` colours of the sequential map (its light end left out: lines on white)."""
    cmap = mpl.colormaps[SEQUENTIAL_CMAP]
    return [cmap(v) for v in np.linspace(0.0, 0.85, n)] if n > 1 else [cmap(0.0)]


def _curves(ax, study: xr.Dataset, name: str, select: dict[str, str], axes: Sequence[str]):
    """One curve of ``name`` against axes[0] per value of axes[1]."""
    x = np.asarray(study[axes[0]].values, dtype=np.float64)
    series = np.asarray(study[axes[1]].values, dtype=np.float64)
    for value, color in zip(series, _series_colors(series.size), strict=True):
        y = study[name].sel(select).sel({axes[1]: value}).values
        ax.plot(
            x, y, color=color, marker="o", lw=1.5, ms=4, label=_value_text(study, axes[1], value)
        )


def _sizes_two_axes(study: xr.Dataset, axes: Sequence[str]) -> Figure:
    cap = study.attrs.get("max_steps", "max_steps")
    fig = Figure(figsize=(13.0, 12.5), layout="constrained")
    top, bottom = fig.subfigures(2, 1, height_ratios=[3.0, 1.1])
    grid = top.subplots(len(_FRACTION_TITLES), len(GAITS), squeeze=False)
    for row, name in zip(grid, _FRACTION_TITLES, strict=True):
        for ax, gait in zip(row, GAITS, strict=True):
            _curves(ax, study, name, {"gait": gait}, axes)
            title = _FRACTION_TITLES[name].replace("max_steps", str(cap))
            ax.set_title(f"{gait_title(gait)}: {title}", fontsize=9)
            _frame(ax, study, axes[0])
    pairs = bottom.subplots(1, len(TRANSITION_PAIRS), squeeze=False)[0]
    for ax, pair in zip(pairs, TRANSITION_PAIRS, strict=True):
        _curves(ax, study, "frac_transition", {"pair": pair.label}, axes)
        ax.set_title(f"{pair.label}: transition step", fontsize=9)
        _frame(ax, study, axes[0])
    bottom.suptitle(_TRANSITION_TITLE, fontsize=10)
    fig.suptitle(
        f"Region sizes on the section S against {_words(study, axes[0])}, "
        f"one curve per {_words(study, axes[1])}"
    )
    return fig


def plot_energy_study(study: xr.Dataset) -> Figure:
    """Region sizes against the study's axes.

    Parameters
    ----------
    study : xarray.Dataset
        A study (:func:`slipgait.data.energy_study.join_study`): dims one or two axes of
        ``energy``, ``m``, ``k``, ``r0``, ``g``, then ``gait``, ``pair``, ``alpha``.

    Returns
    -------
    matplotlib.figure.Figure
        One axis: 2 x 2 panels, the area fractions of the disk with at least ``max_steps``
        steps, with a viable window of at least 2°, reaching the stable set in one step (one
        line per gait), and with a transition step (one line per pair), against the axis.
        Two axes: the same fractions, one panel per gait (and per pair), against the first
        axis with one curve per value of the second.
    """
    axes = study_axes(study)
    return _sizes_one_axis(study, axes[0]) if len(axes) == 1 else _sizes_two_axes(study, axes)


def _draw_angles(ax, study: xr.Dataset, axis: str, gait: str, span: float) -> None:
    """One gait's panel: plateau angles as marks, stable fixed-point angles as bars."""
    x = np.asarray(study[axis].values, dtype=np.float64)
    has_fp = np.asarray(study["has_fixed_points"].values) == 1
    alphas = np.asarray(study["alpha"].values, dtype=np.float64)
    cap = study.attrs.get("max_steps", "max_steps")
    flags = np.asarray(study["plateau"].sel(gait=gait).transpose(axis, "alpha").values) == 1
    ie, ia = np.nonzero(flags)
    ax.scatter(
        x[ie], alphas[ia], s=12, marker="s", color=gait_color(gait), label=f"plateau ({cap} steps)"
    )
    lo = np.asarray(study["self_stable_alpha_min"].sel(gait=gait).values)
    hi = np.asarray(study["self_stable_alpha_max"].sel(gait=gait).values)
    ok = has_fp & np.isfinite(lo)
    if ok.any():
        ax.vlines(
            x[ok] + 0.01 * span,
            lo[ok],
            hi[ok],
            color="k",
            lw=2.5,
            label="stable fixed points (smallest to largest angle)",
        )
    if ie.size or ok.any():
        ax.legend(fontsize=8, loc="lower right")
    else:
        ax.text(
            0.5,
            0.5,
            "no plateau angle" + ("\nno stable fixed point" if has_fp.any() else ""),
            transform=ax.transAxes,
            ha="center",
            va="center",
            color="0.4",
        )
    ax.set_xlabel(axis_label(study, axis))
    ax.set_ylabel(label("alpha"))
    ax.set_ylim(alphas.min() - 1.0, alphas.max() + 1.0)
    ax.set_xlim(x.min() - 0.05 * span, x.max() + 0.05 * span)
    ax.grid(True, alpha=0.3)


def plot_energy_angles(study: xr.Dataset) -> Figure:
    """Angles of attack that sustain each gait, against the study's (first) axis.

    Parameters
    ----------
    study : xarray.Dataset
        A study (:func:`slipgait.data.energy_study.join_study`).

    Returns
    -------
    matplotlib.figure.Figure
        One panel per gait (one row per value of the second axis, if any): a mark at
        (value, alpha) for every grid angle with a plateau (some vertex makes ``max_steps``
        constant-angle steps), and, where fixed points were computed, a black bar from the
        smallest to the largest angle with a stable fixed point.
    """
    axes = study_axes(study)
    x = np.asarray(study[axes[0]].values, dtype=np.float64)
    # the x range the bars are offset by and the limits pad: a fortieth of |x| for one value
    span = float(np.ptp(x)) if x.size > 1 else max(0.025 * abs(float(x[0])), 1e-9)
    rows = [(None, study)]
    if len(axes) == 2:
        rows = [(v, study.sel({axes[1]: v})) for v in study[axes[1]].values]
    fig, grid = _new_figure(len(rows), len(GAITS), (12.0, 0.4 + 3.8 * len(rows)))
    for panels, (value, part) in zip(grid, rows, strict=True):
        for ax, gait in zip(panels, GAITS, strict=True):
            _draw_angles(ax, part, axes[0], gait, span)
            where = "" if value is None else f", {_value_text(study, axes[1], float(value))}"
            ax.set_title(f"{gait_title(gait)}{where}", fontsize=10)
    fig.suptitle("Constant angles of attack that sustain each gait")
    return fig


def write_energy_figures(
    study: xr.Dataset, folder: str | Path, names: Sequence[str] | None = None
) -> list[Path]:
    """Draw the figures of the study and write them atomically.

    Parameters
    ----------
    study : xarray.Dataset
        The study.
    folder : str or Path
        Folder receiving the files (created if needed).
    names : sequence of str, optional
        File names of the region-size and the angle figure; default
        :func:`slipgait.data.paths.study_figures` of the study's axes
        (``energy_study.png``, ``energy_study_angles.png`` for the energy study).

    Returns
    -------
    list of Path
        The files written, region sizes first.
    """
    names = tuple(names) if names is not None else study_figures(study_axes(study))
    plots = dict(zip(names, (plot_energy_study, plot_energy_angles), strict=True))
    return [save_figure(plot(study), Path(folder) / name) for name, plot in plots.items()]
