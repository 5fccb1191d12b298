"""Figures of the transition example: the paper's Figs. Transition and TransitionTimeSeries,
and an animation of the legs, drawn from the records of
:func:`slipgait.analyses.transition_example.analyse`.

No backend is selected here (the workflow script selects Agg).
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
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.tri import Triangulation

from slipgait.analyses.terms import VIABILITY_THRESHOLD
from slipgait.analyses.transition_example import transitions
from slipgait.data.io import atomic_path, save_figure
from slipgait.maps import Trajectory, trajectory
from slipgait.params import Params, Tolerances
from slipgait.plots.style import GAIT_COLORS, gait_color, label
from slipgait.vocabulary import GAITS, Gait

__all__ = ["animate_transition", "plot_transition_sequence", "plot_transition_timeseries"]

_BACKGROUND_GAITS = (Gait.R.name, Gait.GR.name, Gait.W.name)  # the paper's panel order
_CHART_STYLE = {
    0: ("0.55", "flight"),
    1: ("k", "single stance"),
    2: ("tab:purple", "double stance"),
}
_LEG_COLOR = "tab:orange"


def _disk_frame(ax, params: Params) -> None:
    t = np.linspace(0.0, 2.0 * np.pi, 721)
    r, vy = params.from_hat(params.L * np.cos(t), params.L * np.sin(t))
    ax.plot(r, vy, color="0.2", lw=1.0)
    ax.axvline(params.r0, color="0.4", lw=0.8, ls=":")
    ax.set_xlabel(label("r"))
    ax.set_ylabel(label("vy"))


def _regions_background(ax, regions: xr.Dataset, mesh: xr.Dataset, legend: bool) -> None:
    """V(2 degree) shaded and the self-stable set (step cap) dotted, per gait."""
    tri = Triangulation(
        np.asarray(mesh["r"].values, dtype=np.float64),
        np.asarray(mesh["vy"].values, dtype=np.float64),
        np.asarray(mesh["triangles"].values, dtype=np.int64),
    )
    cap = int(regions.attrs.get("max_steps", int(np.max(regions["steps"].values))))
    handles = []
    for gait in _BACKGROUND_GAITS:
        v = np.nan_to_num(np.asarray(regions["viability"].sel(gait=gait).values, float), nan=-1.0)
        if v.max() >= VIABILITY_THRESHOLD:
            ax.tricontourf(
                tri, v, levels=[VIABILITY_THRESHOLD, 1e9], colors=[gait_color(gait)], alpha=0.18
            )
        steps = np.asarray(regions["steps"].sel(gait=gait).values, dtype=np.float64)
        if steps.max() >= cap > steps.min():
            ax.tricontour(
                tri,
                steps,
                levels=[cap - 0.5],
                colors=[gait_color(gait)],
                linestyles=":",
                linewidths=1.2,
            )
        handles.append(
            Patch(
                color=gait_color(gait),
                alpha=0.3,
                label=f"$V^{{{gait}}}({VIABILITY_THRESHOLD:g}°)$",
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
        f"direct simulation fails at step {fail['step']} ({fail['outcome']})"
        if fail
        else f"direct simulation completes {rec['completed_steps']} steps"
    )
    return f"{rec['name']} ({rec['method']}, {rec['method_steps']} steps)\n{tail}"


def plot_transition_sequence(
    records: Sequence[dict[str, Any]],
    regions: xr.Dataset,
    mesh: xr.Dataset,
    params: Params,
    path: str | Path,
) -> Path:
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
    path : str or Path
        Output PNG.

    Returns
    -------
    Path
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
    try:
        return save_figure(fig, path, dpi=130)
    finally:
        plt.close(fig)


def _trajectory_of(rec: dict[str, Any], params: Params, tol: Tolerances, dt: float) -> Trajectory:
    """Direct simulation of a record, up to and including its failing step."""
    n_ok = max(1, int(rec["completed_steps"]) + (1 if rec.get("failure") else 0))
    n_ok = min(n_ok, sum(1 for g in rec["gaits"] if g is not None))
    return trajectory(
        rec["r0"], rec["vy0"], rec["alphas"][:n_ok], rec["gaits"][:n_ok], params, tol, dt=dt
    )


def _timeseries_panel(ax, rec: dict[str, Any], params: Params, tol: Tolerances) -> None:
    tr = _trajectory_of(rec, params, tol, dt=0.005)
    for c, (col, lab) in _CHART_STYLE.items():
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
    tail = f", fails at step {fail['step']} ({fail['outcome']})" if fail else ""
    n_sim = len(tr.steps) - (1 if fail else 0)
    ax.set_title(f"{rec['name']}: {n_sim} steps simulated{tail}", fontsize=9)
    ax.set_ylabel(label("y"))
    ax.set_ylim(np.nanmin(tr.y) - 0.02, np.nanmax(tr.y) + 0.04)


def plot_transition_timeseries(
    records: Sequence[dict[str, Any]], params: Params, tol: Tolerances, path: str | Path
) -> Path:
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
    path : str or Path
        Output PNG.

    Returns
    -------
    Path
    """
    n = len(records)
    fig, axes = plt.subplots(n, 1, figsize=(13.0, 2.6 * n), squeeze=False, constrained_layout=True)
    for ax, rec in zip(axes[:, 0], records, strict=True):
        _timeseries_panel(ax, rec, params, tol)
    axes[-1, 0].set_xlabel(label("x"))
    handles = [Line2D([], [], color=c, lw=1.5, label=lab) for c, lab in _CHART_STYLE.values()]
    handles += [
        Line2D([], [], color=gait_color(g), marker="o", ls="", label=f"S, next step {g}")
        for g in GAITS
    ]
    axes[0, 0].legend(handles=handles, fontsize=7, ncol=6, loc="lower left")
    try:
        return save_figure(fig, path, dpi=120)
    finally:
        plt.close(fig)


class _LegsFrame:
    """The artists of the animation and how to draw frame i of a trajectory."""

    def __init__(self, ax, rec: dict[str, Any], tr: Trajectory, params: Params, fps: int):
        self.ax, self.rec, self.tr, self.params, self.fps = ax, rec, tr, params, fps
        step_of = np.searchsorted(tr.section_index, np.arange(tr.t.size), side="right") - 1
        self.step_of = np.clip(step_of, 0, len(rec["alphas"]) - 1)
        self.alphas = np.radians(np.asarray(rec["alphas"], dtype=np.float64))
        (self.body,) = ax.plot([], [], "o", color="k", ms=9)
        (self.leg1,) = ax.plot([], [], "-", color=_LEG_COLOR, lw=2)
        (self.leg2,) = ax.plot([], [], "-", color=_LEG_COLOR, lw=2)
        (self.swing,) = ax.plot([], [], "--", color=_LEG_COLOR, lw=1.2)
        (self.trail,) = ax.plot([], [], "-", color="0.6", lw=0.8)
        self.text = ax.text(0.01, 0.97, "", transform=ax.transAxes, va="top", fontsize=8)

    def __call__(self, i: int):
        tr, rec = self.tr, self.rec
        x, y = tr.x[i], tr.y[i]
        self.ax.set_xlim(x - 1.6, x + 1.6)
        self.body.set_data([x], [y])
        c = int(tr.chart[i])
        k = int(self.step_of[i])
        gait = rec["gaits"][k]
        for line in (self.leg1, self.leg2, self.swing):
            line.set_color(GAIT_COLORS.get(gait, _LEG_COLOR))
        # chart 0 flight, 1 single stance, 2 double stance
        self.leg1.set_data(*(([tr.foot[i], x], [0.0, y]) if c in (1, 2) else ([], [])))
        back = c == 2 and np.isfinite(tr.back_foot[i])
        self.leg2.set_data(*(([tr.back_foot[i], x], [0.0, y]) if back else ([], [])))
        if c in (0, 1):
            a, r0 = self.alphas[k], self.params.r0
            self.swing.set_data([x, x + r0 * np.cos(a)], [y, y - r0 * np.sin(a)])
        else:
            self.swing.set_data([], [])
        lo = max(0, i - 10 * self.fps)
        self.trail.set_data(tr.x[lo : i + 1], tr.y[lo : i + 1])
        self.text.set_text(
            f"{rec['name']}   step {k + 1}: {gait}, alpha = {rec['alphas'][k]:.2f}°"
            f"   t = {tr.t[i]:.2f} s"
        )
        return self.body, self.leg1, self.leg2, self.swing, self.trail, self.text


def animate_transition(
    rec: dict[str, Any],
    params: Params,
    tol: Tolerances,
    path: str | Path,
    fps: int = 12,
    dpi: int = 80,
) -> Path:
    """Animated GIF of the body and legs through a directly simulated example.

    Real time at ``fps`` frames per second. Stance legs are solid lines from the feet to the
    body, the leg held at the attack angle for the next touchdown is dashed.

    Parameters
    ----------
    rec : dict
        A record of :func:`slipgait.analyses.transition_example.analyse`.
    params, tol : Params, Tolerances
        Model and integrator.
    path : str or Path
        Output GIF.
    fps : int
        Frames per second of simulated time [1/s].
    dpi : int
        Resolution [dots per inch].

    Returns
    -------
    Path
    """
    tr = _trajectory_of(rec, params, tol, dt=1.0 / fps)
    # one frame per 1/fps s of simulated time
    frames = np.unique(np.searchsorted(tr.t, np.arange(0.0, tr.t[-1], 1.0 / fps)))
    frames = frames[frames < tr.t.size]
    fig, ax = plt.subplots(figsize=(6.4, 2.7), dpi=dpi)
    fig.subplots_adjust(left=0.02, right=0.98, top=0.98, bottom=0.1)
    ax.set_aspect("equal")
    ax.set_ylim(-0.05, 1.25)
    ax.axhline(0.0, color="0.3", lw=1.0)
    ax.set_yticks([])
    anim = animation.FuncAnimation(
        fig, _LegsFrame(ax, rec, tr, params, fps), frames=frames, blit=False
    )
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
        plt.close(fig)
    return target
