"""Figures of the region analyses: the paper's Figs. NMSRegion, DARegion, OneStepRegion and
TransRegion, drawn from a regions dataset on its mesh.

Every panel is in the physical coordinates of the section S, leg length r [m] against vertical
velocity vy [m/s], with the energy-disk boundary (an ellipse in these coordinates), the line
r = r0 beyond which a stance is impossible, and the quantity on the mesh triangles (flat
colour per triangle: the mean of its three vertex values; triangles whose mean is "empty" are
left white, as the paper leaves E_0 white).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402
from matplotlib.colors import BoundaryNorm  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from matplotlib.tri import Triangulation  # noqa: E402

from slipgait.data.io import save_figure  # noqa: E402
from slipgait.data.paths import REGION_FIGURES  # noqa: E402

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from slipgait import Params

__all__ = [
    "PANEL_GAITS",
    "plot_finite_stability",
    "plot_one_step_to_stable",
    "plot_regions",
    "plot_transitions",
    "plot_viability",
]

#: Panel order of the gait figures (the paper's order: R, GR, W).
PANEL_GAITS = ("R", "GR", "W")

_GAIT_TITLES = {"R": "running R", "W": "walking W", "GR": "grounded running GR"}
_VIABILITY_MAX = 10.0  # colour range of Fig. DARegion [degree]
_V_LEVEL = 2.0  # V(2 degree) contours [degree]


def _triangulation(mesh: xr.Dataset) -> Triangulation:
    return Triangulation(
        np.asarray(mesh["r"].values, dtype=np.float64),
        np.asarray(mesh["vy"].values, dtype=np.float64),
        np.asarray(mesh["triangles"].values, dtype=np.int64),
    )


def _triangle_mean(tri: Triangulation, values: np.ndarray) -> np.ndarray:
    return np.asarray(values, dtype=np.float64)[tri.triangles].mean(axis=1)


def _frame(ax: Axes, params: Params, show_vy0: bool = False) -> None:
    """Disk boundary, r = r0 line, axis labels and limits."""
    t = np.linspace(0.0, 2.0 * np.pi, 721)
    r_hat, vy_hat = params.L * np.cos(t), params.L * np.sin(t)
    r, vy = params.from_hat(r_hat, vy_hat)
    ax.plot(r, vy, color="0.2", lw=1.0)
    ax.axvline(params.r0, color="0.4", lw=0.8, ls=":")
    if show_vy0:
        ax.axhline(0.0, color="k", lw=1.0, ls="--")
    pad_r = 0.04 * (np.max(r) - np.min(r))
    pad_v = 0.04 * (np.max(vy) - np.min(vy))
    ax.set_xlim(np.min(r) - pad_r, np.max(r) + pad_r)
    ax.set_ylim(np.min(vy) - pad_v, np.max(vy) + pad_v)
    ax.set_xlabel("leg length r [m]")
    ax.set_ylabel("vertical velocity $v_y$ [m/s]")


def _field(regions: xr.Dataset, name: str, gait: str) -> np.ndarray:
    return np.asarray(regions[name].sel(gait=gait).values, dtype=np.float64)


def _v2_contour(ax: Axes, tri: Triangulation, viability: np.ndarray, **kw) -> None:
    field = np.nan_to_num(viability, nan=-1.0)
    if np.nanmax(field) >= _V_LEVEL and np.nanmin(field) < _V_LEVEL:
        ax.tricontour(tri, field, levels=[_V_LEVEL], **kw)


def _cap_contour(ax: Axes, tri: Triangulation, steps: np.ndarray, cap: int, **kw) -> None:
    if np.max(steps) >= cap and np.min(steps) < cap:
        ax.tricontour(tri, steps.astype(np.float64), levels=[cap - 0.5], **kw)


def _gait_axes(n: int = 3) -> tuple[plt.Figure, np.ndarray]:
    fig, axes = plt.subplots(1, n, figsize=(5.2 * n, 4.9), sharey=True, constrained_layout=True)
    return fig, np.atleast_1d(axes)


def plot_finite_stability(
    regions: xr.Dataset, mesh: xr.Dataset, params: Params, path: Path
) -> Path:
    """Fig. NMSRegion: best number of constant-angle steps per point, one panel per gait.

    Parameters
    ----------
    regions : xarray.Dataset
        Output of :func:`slipgait.analyses.regions.compute_regions`.
    mesh : xarray.Dataset
        Its mesh.
    params : slipgait.Params
        Model parameters (disk boundary).
    path : Path
        PNG file to write.

    Returns
    -------
    Path
        ``path``.
    """
    tri = _triangulation(mesh)
    cap = int(regions.attrs.get("max_steps", int(regions["steps"].max())))
    cmap = plt.get_cmap("viridis", cap)
    norm = BoundaryNorm(np.arange(0.5, cap + 1.0), cmap.N)
    fig, axes = _gait_axes()
    im = None
    for ax, gait in zip(axes, PANEL_GAITS, strict=True):
        steps = _field(regions, "steps", gait)
        face = _triangle_mean(tri, steps)
        tri.set_mask(face < 0.5)
        im = ax.tripcolor(tri, facecolors=face, cmap=cmap, norm=norm, shading="flat")
        tri.set_mask(None)
        _cap_contour(ax, tri, steps, cap, colors="red", linewidths=1.0)
        _frame(ax, params)
        reached = steps >= 1
        mean = float(steps[reached].mean()) if reached.any() else float("nan")
        ax.set_title(f"{_GAIT_TITLES[gait]}: mean {mean:.1f} steps, {np.sum(steps >= cap)} at cap")
    cb = fig.colorbar(im, ax=list(axes), shrink=0.9, ticks=_ticks(cap))
    cb.set_label(f"steps under a constant angle before failing [1] (cap {cap})")
    axes[-1].legend(
        handles=[
            Line2D(
                [], [], color="red", lw=1.0, label=f"{cap} steps (cap, stand-in for $E_\\infty$)"
            ),
            Patch(facecolor="white", edgecolor="0.5", label="$E_0$: no angle succeeds"),
        ],
        loc="lower left",
        fontsize=8,
    )
    fig.suptitle(
        f"Finite stability $E_n$, best over {int(regions.attrs.get('n_alpha', 0))} angles "
        f"(E = {params.energy:g} J)"
    )
    return _save(fig, path)


def _ticks(cap: int) -> list[int]:
    step = max(1, int(np.ceil(cap / 10)))
    ticks = list(range(1, cap + 1, step))
    if ticks[-1] != cap:
        ticks.append(cap)
    return ticks


def plot_viability(regions: xr.Dataset, mesh: xr.Dataset, params: Params, path: Path) -> Path:
    """Fig. DARegion: width of the longest viable angle window, one panel per gait.

    Parameters
    ----------
    regions : xarray.Dataset
        Output of :func:`slipgait.analyses.regions.compute_regions`.
    mesh : xarray.Dataset
        Its mesh.
    params : slipgait.Params
        Model parameters.
    path : Path
        PNG file to write.

    Returns
    -------
    Path
        ``path``.
    """
    tri = _triangulation(mesh)
    fig, axes = _gait_axes()
    im = None
    for ax, gait in zip(axes, PANEL_GAITS, strict=True):
        width = _field(regions, "viability", gait)
        face = _triangle_mean(tri, width)
        tri.set_mask(~np.isfinite(face))
        im = ax.tripcolor(
            tri, facecolors=np.nan_to_num(face), cmap="plasma", vmin=0.0, vmax=_VIABILITY_MAX
        )
        tri.set_mask(None)
        _v2_contour(ax, tri, width, colors="k", linewidths=1.0)
        _frame(ax, params)
        ax.set_title(f"{_GAIT_TITLES[gait]}: widest window {np.nanmax(width, initial=0):.1f}°")
    cb = fig.colorbar(im, ax=list(axes), shrink=0.9, extend="max")
    cb.set_label("viable angle window $\\Delta\\alpha$ [degree]")
    axes[-1].legend(
        handles=[Line2D([], [], color="k", lw=1.0, label="$V(2°)$ boundary")],
        loc="lower left",
        fontsize=8,
    )
    fig.suptitle(f"Viability $V(\\Delta\\alpha)$ (E = {params.energy:g} J)")
    return _save(fig, path)


def plot_one_step_to_stable(
    regions: xr.Dataset, mesh: xr.Dataset, params: Params, path: Path
) -> Path:
    """Fig. OneStepRegion: angle mapping a point into |vy| < 1e-3 m/s in one step.

    Parameters
    ----------
    regions : xarray.Dataset
        Output of :func:`slipgait.analyses.regions.compute_regions`.
    mesh : xarray.Dataset
        Its mesh.
    params : slipgait.Params
        Model parameters.
    path : Path
        PNG file to write.

    Returns
    -------
    Path
        ``path``.
    """
    tri = _triangulation(mesh)
    lo = float(regions.attrs.get("alpha_min", 55.0))
    hi = float(regions.attrs.get("alpha_max", 90.0))
    fig, axes = _gait_axes()
    im = None
    for ax, gait in zip(axes, PANEL_GAITS, strict=True):
        alpha = _field(regions, "alpha_to_stable", gait)
        face = _triangle_mean(tri, alpha)
        tri.set_mask(~np.isfinite(face))
        im = ax.tripcolor(tri, facecolors=np.nan_to_num(face), cmap="turbo", vmin=lo, vmax=hi)
        tri.set_mask(None)
        _v2_contour(ax, tri, _field(regions, "viability", gait), colors="k", linewidths=1.0)
        _frame(ax, params, show_vy0=True)
        frac = float(np.mean(np.isfinite(alpha)))
        ax.set_title(f"{_GAIT_TITLES[gait]}: {100 * frac:.0f}% of vertices")
    cb = fig.colorbar(im, ax=list(axes), shrink=0.9)
    cb.set_label("angle of attack of the step into $|v_y| < 10^{-3}$ m/s [degree]")
    axes[-1].legend(
        handles=[
            Line2D([], [], color="k", lw=1.0, label="$V(2°)$ boundary"),
            Line2D([], [], color="k", lw=1.0, ls="--", label="$v_y = 0$"),
        ],
        loc="lower left",
        fontsize=8,
    )
    fig.suptitle(f"One step to the stable set $|v_y| < 10^{{-3}}$ m/s (E = {params.energy:g} J)")
    return _save(fig, path)


def plot_transitions(regions: xr.Dataset, mesh: xr.Dataset, params: Params, path: Path) -> Path:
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
    path : Path
        PNG file to write.

    Returns
    -------
    Path
        ``path``.
    """
    tri = _triangulation(mesh)
    lo = float(regions.attrs.get("alpha_min", 55.0))
    hi = float(regions.attrs.get("alpha_max", 90.0))
    pairs = [str(p) for p in regions["pair"].values]
    fig, axes = plt.subplots(
        2, 2, figsize=(11.5, 9.5), sharex=True, sharey=True, constrained_layout=True
    )
    sc = None
    for ax, pair in zip(axes.ravel(), pairs, strict=True):
        start, target = pair.split("->")
        v_start = np.nan_to_num(_field(regions, "viability", start), nan=-1.0)
        if v_start.max() >= _V_LEVEL:
            ax.tricontourf(tri, v_start, levels=[_V_LEVEL, np.inf], colors=["0.85"])
        _v2_contour(ax, tri, _field(regions, "viability", target), colors="k", linewidths=1.2)
        steps_start = _field(regions, "steps", start)
        if steps_start.max() >= 1 and steps_start.min() < 1:
            ax.tricontour(
                tri, steps_start, levels=[0.5], colors="0.45", linewidths=0.9, linestyles="--"
            )
        alpha = np.asarray(regions["transition_alpha"].sel(pair=pair).values, dtype=np.float64)
        ok = np.isfinite(alpha)
        corner = alpha[tri.triangles]
        n_finite = np.isfinite(corner).sum(axis=1)
        face = np.where(n_finite > 0, np.nansum(corner, axis=1) / np.maximum(n_finite, 1), lo)
        tri.set_mask(n_finite < 2)
        sc = ax.tripcolor(tri, facecolors=face, cmap="turbo", vmin=lo, vmax=hi)
        tri.set_mask(None)
        _frame(ax, params)
        ax.set_title(f"{start} → {target}: {int(ok.sum())} start points")
        ax.legend(
            handles=[
                Patch(facecolor="0.85", label=f"$V^{{{start}}}(2°)$ (start gait)"),
                Line2D(
                    [],
                    [],
                    color="0.45",
                    lw=0.9,
                    ls="--",
                    label=f"$E_n^{{{start}}}$, n ≥ 1 (start region)",
                ),
                Line2D([], [], color="k", lw=1.2, label=f"$V^{{{target}}}(2°)$ (target gait)"),
            ],
            loc="lower left",
            fontsize=8,
        )
    for ax in axes[0]:
        ax.set_xlabel("")
    for ax in axes[:, 1]:
        ax.set_ylabel("")
    if sc is not None:
        cb = fig.colorbar(sc, ax=list(axes.ravel()), shrink=0.9)
        cb.set_label("angle of attack of the transition step [degree]")
    fig.suptitle(
        "Transitions: one step of the target gait from $E_n$ of the start gait into its "
        f"$V(2°)$ (E = {params.energy:g} J)"
    )
    return _save(fig, path)


def _save(fig: plt.Figure, path: Path) -> Path:
    try:
        return save_figure(fig, path, dpi=130)
    finally:
        plt.close(fig)


def plot_regions(regions: xr.Dataset, mesh: xr.Dataset, params: Params, outdir: Path) -> list[Path]:
    """Write the four region figures.

    Parameters
    ----------
    regions : xarray.Dataset
        Output of :func:`slipgait.analyses.regions.compute_regions`.
    mesh : xarray.Dataset
        Its mesh (same points).
    params : slipgait.Params
        Model parameters of the regions' energy.
    outdir : Path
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
    writers = {
        "finite_stability.png": plot_finite_stability,
        "viability.png": plot_viability,
        "one_step_to_stable.png": plot_one_step_to_stable,
        "transitions.png": plot_transitions,
    }
    return [writers[name](regions, mesh, params, outdir / name) for name in REGION_FIGURES]
