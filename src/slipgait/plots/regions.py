"""Figures of the region analyses: the paper's Figs. NMSRegion, DARegion, OneStepRegion and
TransRegion, drawn from a regions dataset on its mesh.

Every panel is in the physical coordinates of the section S, leg length r [m] against vertical
velocity vy [m/s], with the energy-disk boundary (an ellipse in these coordinates), the line
r = r0 beyond which a stance is impossible, and the quantity on the mesh triangles (flat
colour per triangle: the mean of its three vertex values; triangles whose mean is "empty" are
left white, as the paper leaves E_0 white).

Each ``*_figure`` function draws one figure and returns it (into given axes, or a new
figure); each ``plot_*`` function draws it and writes it to a PNG with
:func:`slipgait.data.io.save_figure`. Colours, colour maps and labels come from
:mod:`slipgait.plots.style`; no matplotlib backend is selected here.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.colors import BoundaryNorm
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.tri import Triangulation

from slipgait.analyses.terms import VIABILITY_THRESHOLD
from slipgait.data.io import save_figure
from slipgait.data.paths import REGION_FIGURES
from slipgait.params import Params
from slipgait.plots.style import (
    ANGLE_CMAP,
    LINE_COLORS,
    SEQUENTIAL_CMAP,
    STABLE_SET_TEX,
    VIABILITY_CMAP,
    gait_title,
    label,
    pair_title,
)
from slipgait.vocabulary import Gait, GaitPair

__all__ = [
    "PANEL_GAITS",
    "finite_stability_figure",
    "one_step_to_stable_figure",
    "plot_finite_stability",
    "plot_one_step_to_stable",
    "plot_regions",
    "plot_transitions",
    "plot_viability",
    "transitions_figure",
    "viability_figure",
]

#: Panel order of the gait figures (the paper's order: R, GR, W).
PANEL_GAITS: tuple[str, ...] = tuple(g.name for g in (Gait.R, Gait.GR, Gait.W))

_VIABILITY_MAX = 10.0  # colour range of Fig. DARegion [degree]
_V_LEVEL = VIABILITY_THRESHOLD  # V(2 degree) contours [degree]
_V_TEX = f"{VIABILITY_THRESHOLD:g}°"  # "2°" in labels
_DPI = 130  # resolution of the PNGs [dots per inch]


def _triangulation(mesh: xr.Dataset) -> Triangulation:
    return Triangulation(
        np.asarray(mesh["r"].values, dtype=np.float64),
        np.asarray(mesh["vy"].values, dtype=np.float64),
        np.asarray(mesh["triangles"].values, dtype=np.int64),
    )


def _triangle_mean(tri: Triangulation, values: np.ndarray) -> np.ndarray:
    return np.asarray(values, dtype=np.float64)[tri.triangles].mean(axis=1)


def _masked_faces(ax: Axes, tri: Triangulation, face: np.ndarray, mask: np.ndarray, **kw):
    """Colour the triangles by ``face``, leaving out the masked ones; returns the artist.

    The mask is cleared afterwards: the triangulation is shared by the contours.
    """
    tri.set_mask(mask)
    im = ax.tripcolor(tri, facecolors=face, **kw)
    tri.set_mask(None)
    return im


def _frame(ax: Axes, params: Params, show_vy0: bool = False) -> None:
    """Disk boundary, r = r0 line, axis labels and limits."""
    t = np.linspace(0.0, 2.0 * np.pi, 721)
    r_hat, vy_hat = params.L * np.cos(t), params.L * np.sin(t)
    r, vy = params.from_hat(r_hat, vy_hat)
    ax.plot(r, vy, color=LINE_COLORS["disk"], lw=1.0)
    ax.axvline(params.r0, color=LINE_COLORS["r0"], lw=0.8, ls=":")
    if show_vy0:
        ax.axhline(0.0, color=LINE_COLORS["vy0"], lw=1.0, ls="--")
    pad_r = 0.04 * (np.max(r) - np.min(r))
    pad_v = 0.04 * (np.max(vy) - np.min(vy))
    ax.set_xlim(np.min(r) - pad_r, np.max(r) + pad_r)
    ax.set_ylim(np.min(vy) - pad_v, np.max(vy) + pad_v)
    ax.set_xlabel(label("r"))
    ax.set_ylabel(label("vy"))


def _field(regions: xr.Dataset, name: str, gait: str) -> np.ndarray:
    return np.asarray(regions[name].sel(gait=gait).values, dtype=np.float64)


def _v2_contour(ax: Axes, tri: Triangulation, viability: np.ndarray, **kw) -> None:
    field = np.nan_to_num(viability, nan=-1.0)
    if np.nanmax(field) >= _V_LEVEL and np.nanmin(field) < _V_LEVEL:
        ax.tricontour(tri, field, levels=[_V_LEVEL], **kw)


def _cap_contour(ax: Axes, tri: Triangulation, steps: np.ndarray, cap: int, **kw) -> None:
    if np.max(steps) >= cap and np.min(steps) < cap:
        ax.tricontour(tri, steps.astype(np.float64), levels=[cap - 0.5], **kw)


def _gait_axes(axes: Sequence[Axes] | None, n: int = 3) -> tuple[Figure, np.ndarray]:
    """The figure and the ``n`` panels to draw into: the given axes, or a new row of them."""
    if axes is not None:
        flat = np.asarray(axes, dtype=object).ravel()
        if flat.size != n:
            raise ValueError(f"need {n} axes, got {flat.size}")
        return flat[0].figure, flat
    fig, new = plt.subplots(1, n, figsize=(5.2 * n, 4.9), sharey=True, constrained_layout=True)
    return fig, np.atleast_1d(new)


def _alpha_range(regions: xr.Dataset) -> tuple[float, float]:
    """The colour range of angle panels: the regions' angle grid [degree]."""
    return float(regions.attrs.get("alpha_min", 55.0)), float(regions.attrs.get("alpha_max", 90.0))


def _ticks(cap: int) -> list[int]:
    step = max(1, int(np.ceil(cap / 10)))
    ticks = list(range(1, cap + 1, step))
    if ticks[-1] != cap:
        ticks.append(cap)
    return ticks


def _boundary_line(lw: float = 1.0) -> Line2D:
    return Line2D([], [], color=LINE_COLORS["boundary"], lw=lw, label=f"$V({_V_TEX})$ boundary")


def finite_stability_figure(
    regions: xr.Dataset, mesh: xr.Dataset, params: Params, axes: Sequence[Axes] | None = None
) -> Figure:
    """Fig. NMSRegion: best number of constant-angle steps per point, one panel per gait.

    Parameters
    ----------
    regions : xarray.Dataset
        Output of :func:`slipgait.analyses.regions.compute_regions`.
    mesh : xarray.Dataset
        Its mesh.
    params : slipgait.Params
        Model parameters (disk boundary).
    axes : sequence of matplotlib.axes.Axes, optional
        Three panels to draw into (order :data:`PANEL_GAITS`); a new figure by default.

    Returns
    -------
    matplotlib.figure.Figure
        The figure of the panels.
    """
    tri = _triangulation(mesh)
    cap = int(regions.attrs.get("max_steps", int(regions["steps"].max())))
    cmap = plt.get_cmap(SEQUENTIAL_CMAP, cap)
    norm = BoundaryNorm(np.arange(0.5, cap + 1.0), cmap.N)
    fig, axes = _gait_axes(axes)
    im = None
    for ax, gait in zip(axes, PANEL_GAITS, strict=True):
        steps = _field(regions, "steps", gait)
        face = _triangle_mean(tri, steps)
        im = _masked_faces(ax, tri, face, face < 0.5, cmap=cmap, norm=norm, shading="flat")
        _cap_contour(ax, tri, steps, cap, colors=LINE_COLORS["cap"], linewidths=1.0)
        _frame(ax, params)
        reached = steps >= 1
        mean = float(steps[reached].mean()) if reached.any() else float("nan")
        n_cap = int(np.sum(steps >= cap))
        ax.set_title(f"{gait_title(gait)}: mean {mean:.1f} steps, {n_cap} at cap")
    cb = fig.colorbar(im, ax=list(axes), shrink=0.9, ticks=_ticks(cap))
    cb.set_label(label("steps", note=f"cap {cap}"))
    cap_line = Line2D(
        [],
        [],
        color=LINE_COLORS["cap"],
        lw=1.0,
        label=f"{cap} steps (cap, stand-in for $E_\\infty$)",
    )
    axes[-1].legend(
        handles=[
            cap_line,
            Patch(facecolor="white", edgecolor="0.5", label="$E_0$: no angle succeeds"),
        ],
        loc="lower left",
        fontsize=8,
    )
    fig.suptitle(
        f"Finite stability $E_n$, best over {int(regions.attrs.get('n_alpha', 0))} angles "
        f"(E = {params.energy:g} J)"
    )
    return fig


def viability_figure(
    regions: xr.Dataset, mesh: xr.Dataset, params: Params, axes: Sequence[Axes] | None = None
) -> Figure:
    """Fig. DARegion: width of the longest viable angle window, one panel per gait.

    Parameters
    ----------
    regions : xarray.Dataset
        Output of :func:`slipgait.analyses.regions.compute_regions`.
    mesh : xarray.Dataset
        Its mesh.
    params : slipgait.Params
        Model parameters.
    axes : sequence of matplotlib.axes.Axes, optional
        Three panels to draw into (order :data:`PANEL_GAITS`); a new figure by default.

    Returns
    -------
    matplotlib.figure.Figure
        The figure of the panels.
    """
    tri = _triangulation(mesh)
    fig, axes = _gait_axes(axes)
    im = None
    for ax, gait in zip(axes, PANEL_GAITS, strict=True):
        width = _field(regions, "viability", gait)
        face = _triangle_mean(tri, width)
        im = _masked_faces(
            ax,
            tri,
            np.nan_to_num(face),
            ~np.isfinite(face),
            cmap=VIABILITY_CMAP,
            vmin=0.0,
            vmax=_VIABILITY_MAX,
        )
        _v2_contour(ax, tri, width, colors=LINE_COLORS["boundary"], linewidths=1.0)
        _frame(ax, params)
        ax.set_title(f"{gait_title(gait)}: widest window {np.nanmax(width, initial=0):.1f}°")
    cb = fig.colorbar(im, ax=list(axes), shrink=0.9, extend="max")
    cb.set_label(label("viability"))
    axes[-1].legend(handles=[_boundary_line()], loc="lower left", fontsize=8)
    fig.suptitle(f"Viability $V(\\Delta\\alpha)$ (E = {params.energy:g} J)")
    return fig


def one_step_to_stable_figure(
    regions: xr.Dataset, mesh: xr.Dataset, params: Params, axes: Sequence[Axes] | None = None
) -> Figure:
    """Fig. OneStepRegion: angle mapping a point into |vy| < 1e-3 m/s in one step.

    Parameters
    ----------
    regions : xarray.Dataset
        Output of :func:`slipgait.analyses.regions.compute_regions`.
    mesh : xarray.Dataset
        Its mesh.
    params : slipgait.Params
        Model parameters.
    axes : sequence of matplotlib.axes.Axes, optional
        Three panels to draw into (order :data:`PANEL_GAITS`); a new figure by default.

    Returns
    -------
    matplotlib.figure.Figure
        The figure of the panels.
    """
    tri = _triangulation(mesh)
    lo, hi = _alpha_range(regions)
    fig, axes = _gait_axes(axes)
    im = None
    for ax, gait in zip(axes, PANEL_GAITS, strict=True):
        alpha = _field(regions, "alpha_to_stable", gait)
        face = _triangle_mean(tri, alpha)
        im = _masked_faces(
            ax, tri, np.nan_to_num(face), ~np.isfinite(face), cmap=ANGLE_CMAP, vmin=lo, vmax=hi
        )
        viability = _field(regions, "viability", gait)
        _v2_contour(ax, tri, viability, colors=LINE_COLORS["boundary"], linewidths=1.0)
        _frame(ax, params, show_vy0=True)
        frac = float(np.mean(np.isfinite(alpha)))  # share of mesh vertices, as the title says
        ax.set_title(f"{gait_title(gait)}: {100 * frac:.0f}% of vertices")
    cb = fig.colorbar(im, ax=list(axes), shrink=0.9)
    cb.set_label(label("alpha_to_stable"))
    vy0 = Line2D([], [], color=LINE_COLORS["vy0"], lw=1.0, ls="--", label="$v_y = 0$")
    axes[-1].legend(handles=[_boundary_line(), vy0], loc="lower left", fontsize=8)
    fig.suptitle(f"One step to the stable set ${STABLE_SET_TEX}$ m/s (E = {params.energy:g} J)")
    return fig


def _transition_panel(
    ax: Axes, tri: Triangulation, regions: xr.Dataset, pair: GaitPair, lo: float, hi: float
):
    """One panel of Fig. TransRegion; returns the coloured triangles (for the colour bar)."""
    start, target = pair.start.name, pair.target.name
    v_start = np.nan_to_num(_field(regions, "viability", start), nan=-1.0)
    if v_start.max() >= _V_LEVEL:
        ax.tricontourf(tri, v_start, levels=[_V_LEVEL, np.inf], colors=[LINE_COLORS["start_gait"]])
    v_target = _field(regions, "viability", target)
    _v2_contour(ax, tri, v_target, colors=LINE_COLORS["boundary"], linewidths=1.2)
    steps_start = _field(regions, "steps", start)
    if steps_start.max() >= 1 and steps_start.min() < 1:
        ax.tricontour(
            tri,
            steps_start,
            levels=[0.5],
            colors=LINE_COLORS["start_region"],
            linewidths=0.9,
            linestyles="--",
        )
    alpha = np.asarray(regions["transition_alpha"].sel(pair=pair.label).values, dtype=np.float64)
    corner = alpha[tri.triangles]
    n_finite = np.isfinite(corner).sum(axis=1)
    face = np.where(n_finite > 0, np.nansum(corner, axis=1) / np.maximum(n_finite, 1), lo)
    sc = _masked_faces(ax, tri, face, n_finite < 2, cmap=ANGLE_CMAP, vmin=lo, vmax=hi)
    ax.set_title(f"{pair_title(pair)}: {int(np.isfinite(alpha).sum())} start points")
    ax.legend(
        handles=[
            Patch(
                facecolor=LINE_COLORS["start_gait"], label=f"$V^{{{start}}}({_V_TEX})$ (start gait)"
            ),
            Line2D(
                [],
                [],
                color=LINE_COLORS["start_region"],
                lw=0.9,
                ls="--",
                label=f"$E_n^{{{start}}}$, n ≥ 1 (start region)",
            ),
            Line2D(
                [],
                [],
                color=LINE_COLORS["boundary"],
                lw=1.2,
                label=f"$V^{{{target}}}({_V_TEX})$ (target gait)",
            ),
        ],
        loc="lower left",
        fontsize=8,
    )
    return sc


def transitions_figure(
    regions: xr.Dataset, mesh: xr.Dataset, params: Params, axes: Sequence[Axes] | None = None
) -> Figure:
    """Fig. TransRegion: start points of a transition step into V(2°) of the target gait.

    One panel per pair i -> j: V^i(2°) of the start gait shaded grey, the V^j(2°) boundary of the
    target gait in black, the start region E_n^i (n >= 1) dashed, and the triangles with at least
    two transition start points coloured by the mean transition angle of their vertices.

    Parameters
    ----------
    regions : xarray.Dataset
        Output of :func:`slipgait.analyses.regions.compute_regions`.
    mesh : xarray.Dataset
        Its mesh.
    params : slipgait.Params
        Model parameters.
    axes : 2 x 2 array of matplotlib.axes.Axes, optional
        Panels to draw into, one per pair of the ``pair`` dimension; a new figure by default.

    Returns
    -------
    matplotlib.figure.Figure
        The figure of the panels.
    """
    tri = _triangulation(mesh)
    lo, hi = _alpha_range(regions)
    pairs = [GaitPair.parse(str(p)) for p in regions["pair"].values]
    if axes is None:
        fig, axes = plt.subplots(
            2, 2, figsize=(11.5, 9.5), sharex=True, sharey=True, constrained_layout=True
        )
    axes = np.asarray(axes, dtype=object).reshape(2, 2)
    fig = axes[0, 0].figure
    sc = None
    for ax, pair in zip(axes.ravel(), pairs, strict=True):
        sc = _transition_panel(ax, tri, regions, pair, lo, hi)
        _frame(ax, params)
    for ax in axes[0]:
        ax.set_xlabel("")
    for ax in axes[:, 1]:
        ax.set_ylabel("")
    if sc is not None:
        cb = fig.colorbar(sc, ax=list(axes.ravel()), shrink=0.9)
        cb.set_label(label("transition_alpha"))
    fig.suptitle(
        "Transitions: one step of the target gait from $E_n$ of the start gait into its "
        f"$V({_V_TEX})$ (E = {params.energy:g} J)"
    )
    return fig


def _save(fig: Figure, path: str | Path) -> Path:
    """Write a figure atomically and release it (the workflow draws many in one process)."""
    try:
        return save_figure(fig, path, dpi=_DPI)
    finally:
        plt.close(fig)


def plot_finite_stability(
    regions: xr.Dataset, mesh: xr.Dataset, params: Params, path: str | Path
) -> Path:
    """Write Fig. NMSRegion (:func:`finite_stability_figure`) to the PNG ``path``; return it."""
    return _save(finite_stability_figure(regions, mesh, params), path)


def plot_viability(regions: xr.Dataset, mesh: xr.Dataset, params: Params, path: str | Path) -> Path:
    """Write Fig. DARegion (:func:`viability_figure`) to the PNG ``path``; return it."""
    return _save(viability_figure(regions, mesh, params), path)


def plot_one_step_to_stable(
    regions: xr.Dataset, mesh: xr.Dataset, params: Params, path: str | Path
) -> Path:
    """Write Fig. OneStepRegion (:func:`one_step_to_stable_figure`) to the PNG ``path``."""
    return _save(one_step_to_stable_figure(regions, mesh, params), path)


def plot_transitions(
    regions: xr.Dataset, mesh: xr.Dataset, params: Params, path: str | Path
) -> Path:
    """Write Fig. TransRegion (:func:`transitions_figure`) to the PNG ``path``; return it."""
    return _save(transitions_figure(regions, mesh, params), path)


#: The writer of each file of :data:`slipgait.data.paths.REGION_FIGURES`.
_WRITERS = {
    "finite_stability.png": plot_finite_stability,
    "viability.png": plot_viability,
    "one_step_to_stable.png": plot_one_step_to_stable,
    "transitions.png": plot_transitions,
}


def plot_regions(
    regions: xr.Dataset, mesh: xr.Dataset, params: Params, outdir: str | Path
) -> list[Path]:
    """Write the four region figures.

    Parameters
    ----------
    regions : xarray.Dataset
        Output of :func:`slipgait.analyses.regions.compute_regions`.
    mesh : xarray.Dataset
        Its mesh (same points).
    params : slipgait.Params
        Model parameters of the regions' energy.
    outdir : str or Path
        Folder for the PNGs (created if missing).

    Returns
    -------
    list of Path
        ``finite_stability.png``, ``viability.png``, ``one_step_to_stable.png``,
        ``transitions.png`` in ``outdir`` (the names of :data:`slipgait.data.paths.REGION_FIGURES`).

    Raises
    ------
    ValueError
        If regions and mesh have different numbers of points.
    """
    if regions.sizes.get("point") != mesh.sizes.get("point"):
        raise ValueError(
            f"regions has {regions.sizes.get('point')} points, mesh has {mesh.sizes.get('point')}"
        )
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    return [_WRITERS[name](regions, mesh, params, outdir / name) for name in REGION_FIGURES]
