"""Figures of the transition example: the paper's Figs. Transition and TransitionTimeSeries,
and an animation of the legs, drawn from the records of
:func:`slipgait.analyses.transition_example.analyse`.

Each ``*_figure`` function returns the figure, each ``plot_*`` function writes it to a PNG;
:func:`animate_transition` writes the animation (:func:`slipgait.plots.trajectory.animate`)
as a GIF. Titles name the examples in words. No backend is selected here (the workflow
script selects Agg).
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import matplotlib.animation as animation
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.tri import Triangulation

from slipgait.analyses.terms import VIABILITY_THRESHOLD
from slipgait.analyses.transition_example import transitions
from slipgait.data.io import atomic_path, save_figure
from slipgait.maps import Trajectory, trajectory
from slipgait.params import Params, Tolerances
from slipgait.plots.style import GAIT_COLORS, LINE_COLORS, gait_color, label
from slipgait.plots.trajectory import CHART_STYLE, animate
from slipgait.vocabulary import GAITS, Gait

__all__ = [
    "animate_transition",
    "plot_transition_sequence",
    "plot_transition_timeseries",
    "record_title",
    "transition_animation",
    "transition_sequence_figure",
    "transition_timeseries_figure",
]

_BACKGROUND_GAITS = (Gait.R.name, Gait.GR.name, Gait.W.name)  # the paper's panel order
_V_TEX = f"{VIABILITY_THRESHOLD:g}°"

#: The examples of the analysis in words (the records' ``name``).
_RECORD_TITLES = {
    "paper_printed": "The paper's sequence as printed",
    "paper_corrected": "The paper's sequence, one angle corrected",
    "paper_corrected_direct": "The corrected sequence, found by direct simulation",
    "constructed": "A constructed example",
}
#: The records' ``method`` in words.
_METHOD_WORDS = {"interpolation": "mesh interpolation", "simulation": "direct simulation"}

#: Frames per second of the GIF: 25 is a whole number of the format's 1/100 s delays.
GIF_FPS = 25
_DT = 0.002  # sampling interval of the simulated path the animation is resampled from [s]


def record_title(rec: dict[str, Any]) -> str:
    """The example of a record in words: ``"A constructed example"``."""
    name = str(rec.get("name", ""))
    return _RECORD_TITLES.get(name, name.replace("_", " ").capitalize())


def _words(text: str) -> str:
    """An outcome name (``"liftoff_before_section"``) in words."""
    return str(text).replace("_", " ")


def _disk_frame(ax, params: Params) -> None:
    t = np.linspace(0.0, 2.0 * np.pi, 721)
    r, vy = params.from_hat(params.L * np.cos(t), params.L * np.sin(t))
    ax.plot(r, vy, color=LINE_COLORS["disk"], lw=1.0)
    ax.axvline(params.r0, color=LINE_COLORS["r0"], lw=0.8, ls=":")
    ax.set_xlabel(label("r"))
    ax.set_ylabel(label("vy"))


def _regions_background(ax, regions: xr.Dataset, mesh: xr.Dataset, legend: bool) -> None:
    """V(2 degree) shaded and outlined, and the self-stable set (step cap) dotted, per gait."""
    tri = Triangulation(
        np.asarray(mesh["r"].values, dtype=np.float64),
        np.asarray(mesh["vy"].values, dtype=np.float64),
        np.asarray(mesh["triangles"].values, dtype=np.int64),
    )
    cap = int(regions.attrs.get("max_steps", int(np.max(regions["steps"].values))))
    handles = []
    for gait in _BACKGROUND_GAITS:
        colour = gait_color(gait)
        v = np.nan_to_num(np.asarray(regions["viability"].sel(gait=gait).values, float), nan=-1.0)
        if v.max() >= VIABILITY_THRESHOLD:
            ax.tricontourf(tri, v, levels=[VIABILITY_THRESHOLD, 1e9], colors=[colour], alpha=0.18)
            if v.min() < VIABILITY_THRESHOLD:
                # the outline in full colour: faint shades alone are hard to tell apart
                ax.tricontour(tri, v, levels=[VIABILITY_THRESHOLD], colors=[colour], linewidths=0.8)
        steps = np.asarray(regions["steps"].sel(gait=gait).values, dtype=np.float64)
        if steps.max() >= cap > steps.min():
            ax.tricontour(
                tri, steps, levels=[cap - 0.5], colors=[colour], linestyles=":", linewidths=1.2
            )
        handles.append(
            Patch(
                facecolor=colour,
                edgecolor=colour,
                alpha=0.35,
                label=f"{Gait.parse(gait).title}: $V({_V_TEX})$",
            )
        )
    if legend:
        handles.append(Line2D([], [], color="0.3", ls=":", label=f"self-stable ({cap} steps)"))
        ax.legend(handles=handles, loc="lower left", fontsize=7, framealpha=0.8)


def _draw_path(ax, r0, vy0, states, gaits, style="-", numbers=True, alpha=1.0) -> None:
    """Arrows from state to state, coloured by the gait of the step that led there."""
    pts = [(r0, vy0)] + [tuple(s) for s in states if s is not None]
    if len(pts) < 2:
        return
    xy = np.asarray(pts, dtype=np.float64)
    for k in range(1, xy.shape[0]):
        ax.annotate(
            "",
            xy=xy[k],
            xytext=xy[k - 1],
            arrowprops=dict(
                arrowstyle="-|>",
                color=gait_color(gaits[k - 1] or Gait.R.name),
                lw=1.0,
                ls=style,
                alpha=alpha,
                shrinkA=2,
                shrinkB=2,
                mutation_scale=8,
            ),
        )
    cols = ["k"] + [gait_color(g or Gait.R.name) for g in gaits[: xy.shape[0] - 1]]
    ax.scatter(xy[:, 0], xy[:, 1], c=cols, s=14, zorder=5, alpha=alpha, edgecolors="none")
    if numbers:
        for k in range(xy.shape[0]):
            ax.annotate(
                str(k), xy[k], xytext=(3, 3), textcoords="offset points", fontsize=6, alpha=alpha
            )


def _sequence_title(rec: dict[str, Any]) -> str:
    fail = rec.get("failure")
    tail = (
        f"direct simulation fails at step {fail['step']} ({_words(fail['outcome'])})"
        if fail
        else f"direct simulation completes {rec['completed_steps']} steps"
    )
    method = _METHOD_WORDS.get(rec["method"], _words(rec["method"]))
    return f"{record_title(rec)}\n{rec['method_steps']} steps by {method}\n{tail}"


def transition_sequence_figure(
    records: Sequence[dict[str, Any]], regions: xr.Dataset, mesh: xr.Dataset, params: Params
) -> Figure:
    """The paper's Fig. Transition: section paths over the shaded V(2 degree) regions.

    One panel per record: the path of the record's method (solid, numbered, the start point is
    step 0; colour = gait of the step that led there) and, for interpolated records, the direct
    replay from the same initial condition (dashed, faint) up to its failure.

    Parameters
    ----------
    records : sequence of dict
        Records of :func:`slipgait.analyses.transition_example.analyse`.
    regions, mesh : xarray.Dataset
        Regions dataset (``viability``, ``steps`` per gait) and its mesh.
    params : Params
        Model parameters.

    Returns
    -------
    matplotlib.figure.Figure
    """
    n = len(records)
    ncol = 2 if n > 1 else 1
    nrow = int(math.ceil(n / ncol))
    fig, axes = plt.subplots(
        nrow, ncol, figsize=(6.2 * ncol, 5.0 * nrow), squeeze=False, constrained_layout=True
    )
    for ax, rec in zip(axes.ravel(), records, strict=False):
        _regions_background(ax, regions, mesh, legend=ax is axes.ravel()[0])
        _disk_frame(ax, params)
        _draw_path(ax, rec["r0"], rec["vy0"], rec["states"], rec["gaits"])
        if rec["method"] == "interpolation":
            _draw_path(
                ax,
                rec["r0"],
                rec["vy0"],
                rec["simulated_states"],
                rec["gaits"],
                style="--",
                numbers=False,
                alpha=0.45,
            )
        ax.set_title(_sequence_title(rec), fontsize=9)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    fig.suptitle(f"Transition sequences on the section S (E = {params.energy:g} J)")
    return fig


def _save(fig: Figure, path: str | Path, dpi: int) -> Path:
    """Write a figure atomically and release it (the workflow draws several in one process)."""
    try:
        return save_figure(fig, path, dpi=dpi)
    finally:
        plt.close(fig)


def plot_transition_sequence(
    records: Sequence[dict[str, Any]],
    regions: xr.Dataset,
    mesh: xr.Dataset,
    params: Params,
    path: str | Path,
) -> Path:
    """Write :func:`transition_sequence_figure` to the PNG ``path``; return it."""
    return _save(transition_sequence_figure(records, regions, mesh, params), path, dpi=130)


def _trajectory_of(rec: dict[str, Any], params: Params, tol: Tolerances, dt: float) -> Trajectory:
    """Direct simulation of a record, up to and including its failing step."""
    n_ok = max(1, int(rec["completed_steps"]) + (1 if rec.get("failure") else 0))
    n_ok = min(n_ok, sum(1 for g in rec["gaits"] if g is not None))
    return trajectory(
        rec["r0"], rec["vy0"], rec["alphas"][:n_ok], rec["gaits"][:n_ok], params, tol, dt=dt
    )


def _timeseries_panel(ax, rec: dict[str, Any], params: Params, tol: Tolerances) -> None:
    tr = _trajectory_of(rec, params, tol, dt=0.005)
    for c, (col, lab) in CHART_STYLE.items():
        ax.plot(tr.x, np.where(tr.chart == c, tr.y, np.nan), color=col, lw=1.2, label=lab)
    sec = tr.section_index
    gaits = rec["gaits"]
    for j, idx in enumerate(sec):
        g = gaits[j] if j < len(gaits) and gaits[j] is not None else None
        ax.plot(tr.x[idx], tr.y[idx], "o", ms=5, color=GAIT_COLORS.get(g, "k"), zorder=5)
    for t in transitions([g for g in gaits[: len(tr.steps)] if g is not None]):
        j = t["step"] - 1
        if j < sec.size:
            ax.axvline(tr.x[sec[j]], color="0.3", lw=0.9, ls="--")
            ax.text(
                tr.x[sec[j]],
                np.nanmax(tr.y) + 0.01,
                f"{t['from']}→{t['to']}",
                fontsize=7,
                ha="center",
                va="bottom",
            )
    fail = rec.get("failure")
    tail = f", fails at step {fail['step']} ({_words(fail['outcome'])})" if fail else ""
    n_sim = len(tr.steps) - (1 if fail else 0)
    ax.set_title(f"{record_title(rec)}: {n_sim} steps simulated{tail}", fontsize=9)
    ax.set_ylabel(label("y"))
    ax.set_ylim(np.nanmin(tr.y) - 0.02, np.nanmax(tr.y) + 0.04)


def transition_timeseries_figure(
    records: Sequence[dict[str, Any]], params: Params, tol: Tolerances
) -> Figure:
    """The paper's Fig. TransitionTimeSeries: centre-of-mass paths in the x-y plane.

    One panel per record, simulated directly (up to the failure, if any): the path coloured by
    chart, the crossings of S as filled circles coloured by the gait of the step that starts
    there, and a vertical line at the crossing where each transition step starts.

    Parameters
    ----------
    records : sequence of dict
        Records of :func:`slipgait.analyses.transition_example.analyse`.
    params, tol : Params, Tolerances
        Model and integrator.

    Returns
    -------
    matplotlib.figure.Figure
    """
    n = len(records)
    fig, axes = plt.subplots(n, 1, figsize=(13.0, 2.6 * n), squeeze=False, constrained_layout=True)
    for ax, rec in zip(axes[:, 0], records, strict=True):
        _timeseries_panel(ax, rec, params, tol)
    axes[-1, 0].set_xlabel(label("x"))
    handles = [Line2D([], [], color=c, lw=1.5, label=lab) for c, lab in CHART_STYLE.values()]
    handles += [
        Line2D(
            [],
            [],
            color=gait_color(g),
            marker="o",
            ls="",
            label=f"S, next step {Gait.parse(g).title}",
        )
        for g in GAITS
    ]
    axes[0, 0].legend(handles=handles, fontsize=7, ncol=6, loc="lower left")
    return fig


def plot_transition_timeseries(
    records: Sequence[dict[str, Any]], params: Params, tol: Tolerances, path: str | Path
) -> Path:
    """Write :func:`transition_timeseries_figure` to the PNG ``path``; return it."""
    return _save(transition_timeseries_figure(records, params, tol), path, dpi=120)


def transition_animation(
    rec: dict[str, Any], params: Params, tol: Tolerances, fps: float = GIF_FPS, dpi: int = 80
) -> animation.FuncAnimation:
    """The animation of a record's direct simulation, in real time at ``fps``.

    The path is simulated with dense samples every 2 ms and resampled to evenly spaced
    frames (:func:`slipgait.plots.trajectory.animate`); axes x [m] and y [m] at equal scale.

    Parameters
    ----------
    rec : dict
        A record of :func:`slipgait.analyses.transition_example.analyse`.
    params, tol : Params, Tolerances
        Model and integrator.
    fps : float
        Frames per second [1/s].
    dpi : int
        Resolution of the figure [dots per inch].

    Returns
    -------
    matplotlib.animation.FuncAnimation
        Its figure is ``anim._fig``.
    """
    tr = _trajectory_of(rec, params, tol, dt=_DT)
    fig, ax = plt.subplots(figsize=(6.4, 3.0), dpi=dpi, constrained_layout=True)
    anim = animate(tr, fps=fps, ax=ax, window=3.2)
    ax.set_title(record_title(rec), fontsize=9)
    return anim


def animate_transition(
    rec: dict[str, Any],
    params: Params,
    tol: Tolerances,
    path: str | Path,
    fps: float = GIF_FPS,
    dpi: int = 80,
) -> Path:
    """Animated GIF of the body and legs through a directly simulated example.

    Real time at ``fps`` frames per second (:func:`transition_animation`). Stance legs are
    solid lines from the feet to the body, the leg held at the attack angle for the next
    touchdown is dashed.

    Parameters
    ----------
    rec : dict
        A record of :func:`slipgait.analyses.transition_example.analyse`.
    params, tol : Params, Tolerances
        Model and integrator.
    path : str or Path
        Output GIF.
    fps : float
        Frames per second [1/s].
    dpi : int
        Resolution [dots per inch].

    Returns
    -------
    Path
    """
    anim = transition_animation(rec, params, tol, fps=fps, dpi=dpi)
    target = Path(path)
    try:
        with atomic_path(target) as tmp:
            # Pillow picks the format from the suffix: write a .gif, then move it onto tmp
            gif = tmp.with_name(tmp.name + ".gif")
            try:
                anim.save(str(gif), writer=animation.PillowWriter(fps=fps), dpi=dpi)
                os.replace(gif, tmp)
            finally:
                gif.unlink(missing_ok=True)
    finally:
        plt.close(anim._fig)
    return target
