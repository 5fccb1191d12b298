"""Stability diagrams of the atlas, in the style of Geyer et al. (2006).

Geyer, Seyfarth and Blickhan (2006) drew the *domains of stable walking and running* as
filled regions in the plane of the angle of attack and one model parameter. The figure here
does the same for each plane of the atlas: the angle of attack on the horizontal axis, leg
stiffness k or energy E on the vertical one, and for every parameter value of the atlas the
bisection-refined self-stable angle ranges of each gait filled in its colour
(:data:`slipgait.plots.style.GAIT_COLORS`), so that ranges narrower than the angle grid show.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Patch
from numpy.typing import NDArray

from slipgait.analyses.atlas import ATLAS_AXES, slice_variables
from slipgait.params import Params
from slipgait.plots.style import gait_color, gait_title, label

__all__ = ["plot_atlas", "plot_atlas_plane", "plot_spectral_margins"]

#: Shown per axis: the factor from the dataset's unit to the plotted one, and the label.
_AXIS_UNITS = {"k": (1e-3, label("k_kN")), "energy": (1.0, label("energy"))}
#: The paper's leg stiffness [N/m] and energy [J] (Params defaults, Table I), marked.
_PAPER = {"k": Params().k, "energy": Params().energy}
#: Minimal drawn width of a self-stable range [degree], so that sub-grid windows show.
_MIN_WIDTH = 0.15


def _cell_edges(values: NDArray) -> tuple[NDArray, NDArray]:
    """Lower edges and heights of the cells centred on the grid values."""
    if values.size == 1:
        return values - 0.5, np.ones(1)
    mid = 0.5 * (values[1:] + values[:-1])
    edges = np.concatenate([[2 * values[0] - mid[0]], mid, [2 * values[-1] - mid[-1]]])
    return edges[:-1], np.diff(edges)


def plot_atlas_plane(ax: Axes, ds: xr.Dataset, axis: str) -> list[Patch]:
    """Draw one plane of the atlas into ``ax``; returns legend handles of the gaits drawn.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Target axes.
    ds : xarray.Dataset
        An atlas (:func:`slipgait.analyses.atlas.atlas_dataset`).
    axis : {"k", "energy"}
        The plane.

    Returns
    -------
    list of matplotlib.patches.Patch
    """
    names = slice_variables(axis)
    scale, ylabel = _AXIS_UNITS[axis]
    vals = np.asarray(ds[axis].values, dtype=float) * scale
    lows, heights = _cell_edges(vals)
    handles = []
    for g in (str(x) for x in ds["gait"].values):
        lo = ds[names["stable_alpha_min"]].sel(gait=g).values
        hi = ds[names["stable_alpha_max"]].sel(gait=g).values
        colour = gait_color(g)
        for j in range(vals.size):
            spans = [
                (a, max(b - a, _MIN_WIDTH))
                for a, b in zip(lo[j], hi[j], strict=True)
                if np.isfinite(a)
            ]
            if spans:
                ax.broken_barh(spans, (lows[j], heights[j]), facecolors=colour, alpha=0.7, lw=0)
        handles.append(Patch(color=colour, alpha=0.7, label=f"{gait_title(g)} stable"))
    alpha = ds["alpha"].values
    ax.set_xlim(float(alpha.min()), float(alpha.max()))
    ax.set_ylim(float(lows[0]), float(lows[-1] + heights[-1]))
    ax.set_xlabel(label("alpha"))
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    return handles


def _mark_paper(ax: Axes, axis: str) -> None:
    """A dotted line at the paper's value of the plane's parameter, if it is in view."""
    scale = _AXIS_UNITS[axis][0]
    value = _PAPER[axis] * scale
    lo, hi = ax.get_ylim()
    if lo <= value <= hi:
        ax.axhline(value, color="0.3", lw=0.8, ls=":")
        ax.annotate(
            "paper",
            (1.0, value),
            xycoords=("axes fraction", "data"),
            xytext=(-2, 2),
            textcoords="offset points",
            ha="right",
            va="bottom",
            fontsize=8,
            color="0.3",
        )


def _plane_panels(
    ds: xr.Dataset, variable: str, height: float
) -> tuple[Figure, NDArray, list[str]]:
    """A figure with one panel per plane of ``ds`` that holds ``variable``, side by side.

    ``variable`` is a key of :func:`slice_variables` (e.g. ``"stable_width"``); ``height``
    is the figure's height [inch]. Returns the figure, its axes and the planes present.
    """
    axes_present = [a for a in ATLAS_AXES if slice_variables(a)[variable] in ds]
    n = max(len(axes_present), 1)
    fig = Figure(figsize=(5.2 * n, height))
    axs = np.atleast_1d(fig.subplots(1, n, squeeze=False)[0])
    return fig, axs, axes_present


def plot_atlas(ds: xr.Dataset) -> Figure:
    """The stability diagrams of both planes of an atlas, side by side.

    Parameters
    ----------
    ds : xarray.Dataset
        An atlas (:func:`slipgait.analyses.atlas.atlas_dataset`), with either plane or both.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axs, axes_present = _plane_panels(ds, "stable_width", 4.8)
    handles: list[Patch] = []
    for ax, axis in zip(axs, axes_present, strict=False):
        handles = plot_atlas_plane(ax, ds, axis)
        if axis == "k":
            energy = float(ds.attrs.get("k_plane_energy", np.nan))
            ax.set_title(f"Leg stiffness varied at E = {energy:g} J")
        else:
            k = float(ds.attrs.get("energy_plane_k", np.nan))
            ax.set_title(f"Energy varied at k = {k / 1e3:g} kN/m")
        _mark_paper(ax, axis)
    if handles:
        fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=9)
    fig.suptitle("Self-stable symmetric gaits (filled: spectral radius < 1)")
    fig.set_layout_engine("tight", rect=(0, 0.07, 1, 1))
    return fig


def plot_spectral_margins(ds: xr.Dataset) -> Figure:
    """The smallest spectral radius over the angles of attack, per gait, along each plane.

    A gait is self-stable at a parameter value where the curve is below 1 (dotted line); the
    curve says how far from self-stable it is elsewhere. Grid angles only (the sub-grid
    windows of the stability diagrams can dip below 1 where the curve does not).

    Parameters
    ----------
    ds : xarray.Dataset
        An atlas (:func:`slipgait.analyses.atlas.atlas_dataset`).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axs, axes_present = _plane_panels(ds, "spectral_radius", 3.8)
    for ax, axis in zip(axs, axes_present, strict=False):
        scale, xlabel = _AXIS_UNITS[axis]
        rho = ds[slice_variables(axis)["spectral_radius"]]
        vals = np.asarray(ds[axis].values, dtype=float) * scale
        for g in (str(x) for x in ds["gait"].values):
            values = rho.sel(gait=g).values
            # NaN where the gait has no fixed point at any angle
            finite = np.isfinite(values).any(axis=-1)
            best = np.full(vals.size, np.nan)
            best[finite] = np.nanmin(values[finite], axis=-1)
            ax.plot(vals, best, color=gait_color(g), lw=1.5, label=gait_title(g))
        ax.axhline(1.0, color="0.3", lw=0.8, ls=":")
        ax.set_yscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(label("min_spectral_radius"))
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    fig.set_layout_engine("tight")
    return fig
