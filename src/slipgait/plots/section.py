"""Plots of the section S for a user's own data: a field on the disk, the iterates of a map.

Every function draws into ``ax`` (a new figure when None) and returns the Axes; the figure is
``ax.figure``. Coordinates are the physical ones of S, leg length r [m] against vertical
velocity vy [m/s] (``hat=True``: the hat coordinates, where the disk is a circle of radius L).
Colours, colour maps and labels come from :mod:`slipgait.plots.style`; no backend is selected.

Examples
--------
>>> import numpy as np, slipgait
>>> from slipgait.mesh import disk_mesh
>>> from slipgait.plots.section import plot_iterates, plot_region
>>> p = slipgait.Params()
>>> mesh = disk_mesh(p, 400)
>>> ax = plot_region(np.hypot(mesh["r_hat"], mesh["vy_hat"]).values, mesh)
>>> steps = slipgait.iterate("W", 0.98, 0.2, [70.0] * 5, p)
>>> ax = plot_iterates(steps, start=(0.98, 0.2), params=p)
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D
from matplotlib.tri import Triangulation

from slipgait.maps import StepResult
from slipgait.params import Params
from slipgait.plots.style import (
    LABELS,
    LINE_COLORS,
    SEQUENTIAL_CMAP,
    gait_color,
    gait_title,
    label,
    unit_text,
)
from slipgait.vocabulary import Gait, GaitPair

__all__ = ["draw_disk", "plot_iterates", "plot_region"]


def _axes(ax: Axes | None, figsize: tuple[float, float] = (5.2, 4.2)) -> Axes:
    if ax is None:
        _, ax = plt.subplots(figsize=figsize, constrained_layout=True)
    return ax


def _coords(hat: bool) -> tuple[str, str]:
    return ("r_hat", "vy_hat") if hat else ("r", "vy")


def _label_axes(ax: Axes, hat: bool) -> None:
    xname, yname = _coords(hat)
    ax.set_xlabel(label(xname))
    ax.set_ylabel(label(yname))


def draw_disk(
    ax: Axes, params: Params | None = None, mesh: xr.Dataset | None = None, hat: bool = False
) -> Axes:
    """The boundary of the energy disk (and the line r = r0 when ``params`` is given).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    params : Params, optional
        Draws the exact boundary (an ellipse in (r, vy)) and the line r = r0 [m].
    mesh : xarray.Dataset, optional
        Without ``params``: draws the mesh's boundary edges instead.
    hat : bool
        Hat coordinates (r_hat [m], vy_hat [m]) instead of (r [m], vy [m/s]).

    Returns
    -------
    matplotlib.axes.Axes
    """
    if params is not None:
        phi = np.linspace(0.0, 2.0 * np.pi, 721)
        rh, vh = params.L * np.cos(phi), params.L * np.sin(phi)
        x, y = (rh, vh) if hat else params.from_hat(rh, vh)
        ax.plot(x, y, color=LINE_COLORS["disk"], lw=1.0)
        r0 = params.r0 - params.r_offset if hat else params.r0
        if r0 < np.max(x):  # the stance limit crosses the disk only at high energies
            ax.axvline(r0, color=LINE_COLORS["r0"], lw=0.8, ls=":")
    elif mesh is not None:
        xname, yname = _coords(hat)
        pts = np.column_stack([mesh[xname].values, mesh[yname].values])
        ax.add_collection(LineCollection(pts[_boundary_edges(mesh)], colors=LINE_COLORS["disk"]))
    return ax


def _boundary_edges(mesh: xr.Dataset) -> np.ndarray:
    """Vertex pairs of the edges that belong to one triangle only (the disk boundary)."""
    tri = np.asarray(mesh["triangles"].values, dtype=np.int64)
    edges = np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    unique, count = np.unique(edges, axis=0, return_counts=True)
    return unique[count == 1]


def _select(data, variable: str | None, gait: str | None, pair: str | None) -> xr.DataArray:
    """The per-vertex DataArray of ``data`` (Dataset variable, DataArray or array)."""
    if isinstance(data, xr.Dataset):
        if variable is None:
            raise ValueError("give the variable to draw from a dataset, e.g. variable='steps'")
        data = data[variable]
    da = data if isinstance(data, xr.DataArray) else xr.DataArray(np.asarray(data), dims="point")
    if "gait" in da.dims:
        if gait is None:
            raise ValueError(f"{da.name} is per gait: give gait= one of {list(da['gait'].values)}")
        da = da.sel(gait=Gait.parse(gait).name)
    if "pair" in da.dims:
        if pair is None:
            raise ValueError(f"{da.name} is per pair: give pair= one of {list(da['pair'].values)}")
        da = da.sel(pair=GaitPair.parse(pair).label)
    if da.ndim != 1:
        raise ValueError(f"expected one value per mesh vertex, got dims {da.dims}")
    return da


def _colorbar_label(da: xr.DataArray, variable: str | None) -> str:
    name = variable or da.name
    if name in LABELS:
        return LABELS[name]
    long_name = da.attrs.get("long_name", name or "")
    units = da.attrs.get("units")
    # the package's one spelling of units: "[m/s]", "[°]", "[-]"
    return f"{long_name} [{unit_text(units)}]" if units is not None else str(long_name)


def plot_region(
    data: xr.Dataset | xr.DataArray | np.ndarray,
    mesh: xr.Dataset | None = None,
    *,
    variable: str | None = None,
    gait: str | None = None,
    pair: str | None = None,
    ax: Axes | None = None,
    cmap: str = SEQUENTIAL_CMAP,
    vmin: float | None = None,
    vmax: float | None = None,
    hat: bool = False,
    colorbar: bool = True,
    params: Params | None = None,
) -> Axes:
    """A per-vertex field on the section disk, one flat colour per mesh triangle.

    Parameters
    ----------
    data : Dataset, DataArray or array_like (n_point,)
        The field: a regions dataset with ``variable`` (and ``gait`` or ``pair`` for the
        per-gait and per-pair variables), a DataArray, or one value per mesh vertex.
    mesh : xarray.Dataset, optional
        The mesh (:func:`slipgait.mesh.disk_mesh`, ``mesh.nc``): coordinates ``r``, ``vy``,
        ``r_hat``, ``vy_hat`` and ``triangles``; omit it when ``data`` is a dataset that
        carries them.
    variable, gait, pair : str, optional
        Which variable, gait ("R", "W", "GR") and transition pair ("W->R") to draw.
    ax : matplotlib.axes.Axes, optional
        Where to draw (default: a new figure).
    cmap : str
        Colour map (default: the style's perceptually uniform sequential map).
    vmin, vmax : float, optional
        Colour range.
    hat : bool
        Hat coordinates instead of (r [m], vy [m/s]).
    colorbar : bool
        Add a colour bar labelled with the quantity and its unit.
    params : Params, optional
        Draw the exact disk boundary and r = r0; otherwise the mesh boundary.

    Returns
    -------
    matplotlib.axes.Axes
        Triangles whose vertex mean is NaN are left empty.
    """
    mesh = data if mesh is None and isinstance(data, xr.Dataset) else mesh
    if mesh is None or "triangles" not in mesh:
        raise ValueError("plot_region needs the mesh (a dataset with 'triangles', r and vy)")
    da = _select(data, variable, gait, pair)
    values = np.asarray(da.values, dtype=np.float64)
    xname, yname = _coords(hat)
    if values.size != mesh[xname].size:
        raise ValueError(f"got {values.size} values for a mesh of {mesh[xname].size} vertices")
    tri = Triangulation(
        np.asarray(mesh[xname].values, dtype=np.float64),
        np.asarray(mesh[yname].values, dtype=np.float64),
        np.asarray(mesh["triangles"].values, dtype=np.int64),
    )
    face = values[tri.triangles].mean(axis=1)
    tri.set_mask(~np.isfinite(face))
    ax = _axes(ax)
    art = ax.tripcolor(tri, facecolors=face, cmap=cmap, vmin=vmin, vmax=vmax)
    draw_disk(ax, params=params, mesh=mesh, hat=hat)
    if colorbar:
        ax.figure.colorbar(art, ax=ax, label=_colorbar_label(da, variable))
    if gait is not None:
        ax.set_title(gait_title(gait))
    _label_axes(ax, hat)
    return ax


def _iterate_points(iterates, start) -> tuple[np.ndarray, np.ndarray, list[str | None], str]:
    """Points (r, vy), the gait of the step into each point, and the failure (or '')."""
    items = list(iterates) if not isinstance(iterates, np.ndarray) else iterates
    if len(items) and isinstance(items[0], StepResult):
        ok = [s for s in items if s.ok]
        bad = next((s for s in items if not s.ok), None)
        r = [s.r for s in ok]
        vy = [s.vy for s in ok]
        gaits: list[str | None] = [s.gait for s in ok]
        if start is not None:
            r, vy, gaits = [start[0], *r], [start[1], *vy], [None, *gaits]
        return np.asarray(r), np.asarray(vy), gaits, bad.outcome_name if bad else ""
    pts = np.asarray(items, dtype=np.float64)
    if pts.ndim != 2 or 2 not in pts.shape:
        raise ValueError(f"expected StepResults or (r, vy) arrays, got shape {pts.shape}")
    r, vy = (pts[0], pts[1]) if pts.shape[0] == 2 and pts.shape[1] != 2 else (pts[:, 0], pts[:, 1])
    return r, vy, [None] * r.size, ""


def plot_iterates(
    iterates: Sequence[StepResult] | np.ndarray | tuple[np.ndarray, np.ndarray],
    *,
    start: tuple[float, float] | None = None,
    gait: str | None = None,
    ax: Axes | None = None,
    params: Params | None = None,
    hat: bool = False,
) -> Axes:
    """The iterates of a one-step map on the section, joined by arrows.

    Parameters
    ----------
    iterates : sequence of StepResult, or (r, vy) arrays
        Steps of :func:`slipgait.iterate` (their end points; a failed step ends the path and
        is named in the legend), or points as ``(r, vy)`` arrays [m, m/s] / an (n, 2) array.
    start : (float, float), optional
        The point (r [m], vy [m/s]) the steps start from (drawn first).
    gait : str, optional
        Gait of every step, for colouring (StepResults carry their own).
    ax : matplotlib.axes.Axes, optional
        Where to draw (default: a new figure).
    params : Params, optional
        Draw the disk boundary and r = r0; needed for ``hat=True``.
    hat : bool
        Hat coordinates instead of (r [m], vy [m/s]).

    Returns
    -------
    matplotlib.axes.Axes
        Arrows and points coloured by the gait of the step into each point.
    """
    r, vy, gaits, failure = _iterate_points(iterates, start)
    gaits = [g or gait for g in gaits]
    if hat:
        if params is None:
            raise ValueError("hat=True needs params to convert the points")
        r, vy = params.to_hat(r, vy)
    ax = _axes(ax)
    if params is not None:
        draw_disk(ax, params=params, hat=hat)
    colors = [gait_color(g) if g else "0.3" for g in gaits]
    for j in range(1, r.size):
        # annotate arrows keep a constant head size in points, visible on short steps
        ax.annotate(
            "",
            xy=(r[j], vy[j]),
            xytext=(r[j - 1], vy[j - 1]),
            arrowprops={
                "arrowstyle": "-|>",
                "color": colors[j],
                "lw": 1.2,
                "shrinkA": 3,
                "shrinkB": 3,
                "mutation_scale": 10,
            },
        )
    ax.scatter(r, vy, c=colors, s=22, zorder=3, edgecolors="k", linewidths=0.4)
    if start is not None:
        ax.plot(r[0], vy[0], "s", color="k", ms=6, zorder=4)
    handles = [
        Line2D([], [], color=gait_color(g), marker="o", ls="", label=gait_title(g))
        for g in dict.fromkeys(g for g in gaits if g)
    ]
    if start is not None:
        handles.append(Line2D([], [], color="k", marker="s", ls="", label="start"))
    if failure:
        ax.plot(r[-1], vy[-1], "x", color="k", ms=9, mew=2, zorder=5)
        handles.append(
            Line2D(
                [],
                [],
                color="k",
                marker="x",
                ls="",
                label=f"next step fails: {failure.replace('_', ' ')}",
            )
        )
    if handles:
        ax.legend(handles=handles, fontsize=8, loc="upper left")  # a corner outside the disk
    _label_axes(ax, hat)
    return ax
