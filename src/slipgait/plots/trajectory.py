"""Plots of a :class:`slipgait.Trajectory`: the centre-of-mass path, the forces, the energies,
and an animation of the body and legs.

Every plot draws into ``ax`` (a new figure when None) and returns the Axes (the figure is
``ax.figure``); :func:`animate` returns the matplotlib ``FuncAnimation``. Labels come from
:mod:`slipgait.plots.style`; no backend is selected here.

Examples
--------
>>> import slipgait
>>> from slipgait.plots.trajectory import animate, plot_com_path, plot_forces
>>> tr = slipgait.trajectory(0.976289775, 0.0, [70.0] * 4, "W")
>>> ax = plot_com_path(tr)
>>> ax = plot_forces(tr)  # per leg, in body weights
>>> anim = animate(tr)  # anim.save("walk.gif", fps=30), or HTML(anim.to_jshtml())
"""

from __future__ import annotations

import matplotlib.animation as animation
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D

from slipgait.core.outcomes import CHART_DOUBLE_STANCE, CHART_FLIGHT, CHART_SINGLE_STANCE
from slipgait.motion import Trajectory
from slipgait.plots.style import (
    CHART_COLORS,
    ENERGY_COLORS,
    LEG_COLORS,
    gait_color,
    gait_title,
    label,
)
from slipgait.vocabulary import Gait

__all__ = ["CHART_STYLE", "animate", "frame_times", "plot_com_path", "plot_energy", "plot_forces"]

#: Colour (:data:`slipgait.plots.style.CHART_COLORS`) and legend text of each chart.
CHART_STYLE: dict[int, tuple[str, str]] = {
    CHART_FLIGHT: (CHART_COLORS[CHART_FLIGHT], "flight"),
    CHART_SINGLE_STANCE: (CHART_COLORS[CHART_SINGLE_STANCE], "single stance"),
    CHART_DOUBLE_STANCE: (CHART_COLORS[CHART_DOUBLE_STANCE], "double stance"),
}

_FORCE_LABELS = {"N": "force_N", "body weights": "force_bw", "bw": "force_bw"}
_COMPONENT = {"x": ("horizontal", "--"), "y": ("vertical", "-")}


def _axes(ax: Axes | None, figsize: tuple[float, float]) -> Axes:
    if ax is None:
        _, ax = plt.subplots(figsize=figsize, constrained_layout=True)
    return ax


def _step_gait(tr: Trajectory, k: int) -> str | None:
    if k < len(tr.gaits):
        return tr.gaits[k]
    return tr.steps[k].gait if k < len(tr.steps) else None


def _chart_legend(ax: Axes, charts, extra: list | None = None, loc: str = "best") -> None:
    handles = [
        Line2D([], [], color=CHART_STYLE[c][0], lw=2, label=CHART_STYLE[c][1])
        for c in sorted(set(int(c) for c in charts))
    ]
    ax.legend(handles=handles + (extra or []), fontsize=8, loc=loc)


def plot_com_path(tr: Trajectory, ax: Axes | None = None, feet: bool = True) -> Axes:
    """The path of the centre of mass in the x-y plane, coloured by chart.

    Parameters
    ----------
    tr : Trajectory
        From :func:`slipgait.trajectory`.
    ax : matplotlib.axes.Axes, optional
        Where to draw (default: a new figure).
    feet : bool
        Mark the footholds on the ground (triangles) and the crossings of S (circles in the
        colour of the gait of the step that starts there).

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = _axes(ax, (8.0, 3.0))
    pts = np.column_stack([tr.x, tr.y])
    segments = np.stack([pts[:-1], pts[1:]], axis=1)
    colors = [CHART_STYLE[int(c)][0] for c in tr.chart[1:]]
    ax.add_collection(LineCollection(segments, colors=colors, linewidths=1.6))
    extra = []
    if feet:
        holds = np.unique(
            np.concatenate([tr.foot[np.isfinite(tr.foot)], tr.back_foot[np.isfinite(tr.back_foot)]])
        )
        ax.axhline(0.0, color="0.3", lw=1.0)
        ax.plot(holds, np.zeros_like(holds), "^", color="0.3", ms=7, clip_on=False)
        extra.append(Line2D([], [], color="0.3", marker="^", ls="", label="foothold"))
        for k, idx in enumerate(tr.section_index[: len(tr.steps)]):
            g = _step_gait(tr, k)
            ax.plot(tr.x[idx], tr.y[idx], "o", ms=5, color=gait_color(g) if g else "k", zorder=4)
        extra += [
            Line2D(
                [],
                [],
                color=gait_color(g),
                marker="o",
                ls="",
                label=f"S, next step {gait_title(g)}",
            )
            for g in dict.fromkeys(g for g in tr.gaits if g)
        ]
    ax.autoscale_view()
    lo = 0.0 if feet else np.nanmin(tr.y)
    ax.set_ylim(lo - 0.03, np.nanmax(tr.y) + 0.08)
    ax.set_xlabel(label("x"))
    ax.set_ylabel(label("y"))
    _chart_legend(ax, tr.chart, extra, loc="center right")  # between the path and the ground
    return ax


def _shade_double_stance(ax: Axes, tr: Trajectory) -> None:
    """Light background spans where both feet are on the ground."""
    ds = np.concatenate([[False], tr.chart == CHART_DOUBLE_STANCE, [False]]).astype(int)
    starts, stops = np.flatnonzero(np.diff(ds) == 1), np.flatnonzero(np.diff(ds) == -1) - 1
    for a, b in zip(starts, stops, strict=True):
        ax.axvspan(tr.t[a], tr.t[b], color=CHART_STYLE[CHART_DOUBLE_STANCE][0], alpha=0.12, lw=0)


def plot_forces(
    tr: Trajectory,
    ax: Axes | None = None,
    unit: str = "body weights",
    components: tuple[str, ...] = ("x", "y"),
    total: bool = True,
    by: str = "leg",
) -> Axes:
    """Ground reaction forces against time, per leg.

    Parameters
    ----------
    tr : Trajectory
        From :func:`slipgait.trajectory`.
    ax : matplotlib.axes.Axes, optional
        Where to draw (default: a new figure).
    unit : {"body weights", "N"}
        Forces in multiples of m g or in newtons.
    components : tuple of {"x", "y"}
        Horizontal (dashed) and vertical (solid) components.
    total : bool
        Also draw the sum of both legs (black, thin).
    by : {"leg", "role"}
        One curve per physical leg (leg 1 stands on the first foothold), or per role:
        the front (stance) leg and the back leg of double stance.

    Returns
    -------
    matplotlib.axes.Axes
        Double stance is shaded.
    """
    forces = tr.ground_reaction_forces(unit, by=by)
    names = ("leg1", "leg2") if by == "leg" else ("front", "back")
    ax = _axes(ax, (8.0, 3.2))
    _shade_double_stance(ax, tr)
    for comp in components:
        words, ls = _COMPONENT[comp]
        for name, color in zip(names, (LEG_COLORS["leg1"], LEG_COLORS["leg2"]), strict=True):
            text = f"leg {name[-1]}" if by == "leg" else f"{name} leg"
            ax.plot(
                tr.t, forces[f"{name}_{comp}"], ls=ls, color=color, lw=1.4, label=f"{text}, {words}"
            )
        if total:
            ax.plot(
                tr.t,
                forces[comp],
                ls=ls,
                color=LEG_COLORS["total"],
                lw=0.7,
                label=f"both legs, {words}",
            )
    ax.axhline(0.0, color="0.5", lw=0.6)
    ax.set_xlabel(label("t"))
    ax.set_ylabel(label(_FORCE_LABELS[unit]))
    ax.legend(fontsize=8, ncol=2, loc="best")
    return ax


def plot_energy(tr: Trajectory, ax: Axes | None = None) -> Axes:
    """Energy components against time: kinetic, gravitational, elastic per leg, and total.

    The gravitational energy is drawn relative to its minimum along the path so that every
    component shares one scale [J].

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = _axes(ax, (8.0, 3.2))
    _shade_double_stance(ax, tr)
    base = float(np.min(tr.potential_energy))
    ax.plot(tr.t, tr.kinetic_energy, color=ENERGY_COLORS["kinetic"], label="kinetic")
    ax.plot(
        tr.t,
        tr.potential_energy - base,
        color=ENERGY_COLORS["gravitational"],
        label=f"gravitational − {base:.0f} J",
    )
    for n in (0, 1):
        # per physical leg (continuous), not per role (which swaps at every touchdown)
        elastic = np.where(tr.front_leg == n, tr.elastic_energy_front, 0.0)
        elastic += np.where(tr.back_leg == n, tr.elastic_energy_back, 0.0)
        color = ENERGY_COLORS[f"elastic_leg{n + 1}"]
        ax.plot(tr.t, elastic, color=color, label=f"elastic, leg {n + 1}")
    ax.plot(
        tr.t,
        tr.total_energy - base,
        color=ENERGY_COLORS["total"],
        lw=0.8,
        label=f"total − {base:.0f} J",
    )
    ax.set_xlabel(label("t"))
    ax.set_ylabel(label("energy"))
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # lines fill the panel
    return ax


def frame_times(
    tr: Trajectory, fps: float = 30.0, speed: float = 1.0, duration: float | None = None
) -> np.ndarray:
    """Evenly spaced frame times of an animation of ``tr`` [s of simulated time].

    Parameters
    ----------
    tr : Trajectory
        From :func:`slipgait.trajectory`.
    fps : float
        Frames per second of the animation [1/s].
    speed : float
        Simulated seconds per second of animation (1: real time; 0.25: slow motion).
    duration : float, optional
        Length of the animation [s]; overrides ``speed`` (the whole path in that time).

    Returns
    -------
    ndarray
        ``t[0] + j * speed / fps`` for every frame j up to the end of the path: one interval
        apart, whatever the sampling of the trajectory (the last frame lies within one interval
        of the end).
    """
    if tr.t.size < 2:
        raise ValueError("the trajectory has fewer than two samples: nothing to animate")
    span = float(tr.t[-1] - tr.t[0])
    if duration is not None:
        if not duration > 0:
            raise ValueError(f"duration must be positive, got {duration!r}")
        speed = span / duration
    if not (fps > 0 and speed > 0):
        raise ValueError(f"fps and speed must be positive, got {fps!r} and {speed!r}")
    interval = speed / fps
    # the 1e-9 keeps the end frame when the span is a whole number of intervals
    n = int(np.floor(span / interval + 1e-9)) + 1
    return tr.t[0] + interval * np.arange(n)


class _Frames:
    """Body, legs and trail of frame j, interpolated from the samples at time ``times[j]``."""

    def __init__(
        self, ax: Axes, tr: Trajectory, times: np.ndarray, window: float | None, trail: float
    ):
        self.ax, self.tr, self.times, self.window, self.trail = ax, tr, times, window, trail
        # positions between the dense samples of the path, linearly interpolated
        self.x = np.interp(times, tr.t, tr.x)
        self.y = np.interp(times, tr.t, tr.y)
        # the sample at or before each frame gives chart, feet and step (piecewise constant)
        self.i = np.clip(np.searchsorted(tr.t, times, side="right") - 1, 0, tr.t.size - 1)
        (self.front,) = ax.plot([], [], "-", lw=2.2, solid_capstyle="round")
        (self.back,) = ax.plot([], [], "-", lw=2.2, solid_capstyle="round")
        (self.swing,) = ax.plot([], [], "--", lw=1.3)
        (self.path,) = ax.plot([], [], "-", color="0.6", lw=0.8)
        (self.body,) = ax.plot([], [], "o", color="k", ms=10, zorder=5)
        self.text = ax.text(0.01, 0.97, "", transform=ax.transAxes, va="top", fontsize=8)

    def _legs(self, i: int, x: float, y: float, chart: int, k: int) -> None:
        tr = self.tr
        on = chart != CHART_FLIGHT and np.isfinite(tr.foot[i])
        self.front.set_data(([tr.foot[i], x], [0.0, y]) if on else ([], []))
        two = chart == CHART_DOUBLE_STANCE and np.isfinite(tr.back_foot[i])
        self.back.set_data(([tr.back_foot[i], x], [0.0, y]) if two else ([], []))
        if chart != CHART_DOUBLE_STANCE and k < len(tr.alphas_deg):
            # the massless swing leg is held at the angle of attack until it lands
            a, r0 = np.radians(tr.alphas_deg[k]), tr.params.r0
            self.swing.set_data([x, x + r0 * np.cos(a)], [y, y - r0 * np.sin(a)])
        else:
            self.swing.set_data([], [])

    def __call__(self, j: int):
        tr, i = self.tr, int(self.i[j])
        x, y, chart, k = self.x[j], self.y[j], int(tr.chart[i]), int(tr.step[i])
        gait = _step_gait(tr, k)
        self.body.set_data([x], [y])
        color = gait_color(gait) if gait else "0.5"
        for line in (self.front, self.back, self.swing):
            line.set_color(color)
        self._legs(i, x, y, chart, k)
        # the trail follows the samples (exact chart switches), ending at the body
        lo = np.searchsorted(tr.t, self.times[j] - self.trail)
        self.path.set_data(np.append(tr.x[lo : i + 1], x), np.append(tr.y[lo : i + 1], y))
        if self.window is not None:
            self.ax.set_xlim(x - self.window / 2, x + self.window / 2)
        step = f"step {k + 1}: {Gait.parse(gait).title}" if gait else f"step {k + 1}"
        if k < len(tr.alphas_deg):
            step += f", α = {tr.alphas_deg[k]:.2f}°"
        self.text.set_text(f"t = {self.times[j]:.2f} s   {step}")
        return self.front, self.back, self.swing, self.path, self.body, self.text


def _gait_legend(ax: Axes, tr: Trajectory) -> None:
    gaits = list(dict.fromkeys(g for g in tr.gaits if g))
    handles = [
        Line2D([], [], color=gait_color(g), lw=2.2, label=Gait.parse(g).title) for g in gaits
    ]
    if handles:
        ax.legend(handles=handles, fontsize=7, loc="upper right", ncol=len(handles))


def animate(
    tr: Trajectory,
    fps: float = 30.0,
    speed: float = 1.0,
    ax: Axes | None = None,
    window: float | None = 3.0,
    trail: float = 2.0,
    duration: float | None = None,
) -> animation.FuncAnimation:
    """Animation of the body and legs along any trajectory.

    The trajectory's dense samples are interpolated to frames evenly spaced in time
    (:func:`frame_times`), so the motion plays smoothly at ``fps`` whatever the sampling
    interval of the trajectory. Legs on the ground are solid lines from the feet to the body,
    the swing leg held at the angle of attack is dashed; colours are the gait of the current
    step. The axes are x [m] and y [m] at equal scale, with the ground line y = 0.

    Parameters
    ----------
    tr : Trajectory
        From :func:`slipgait.trajectory`.
    fps : float
        Frames per second of the animation [1/s].
    speed : float
        Simulated seconds per second of animation (1: real time; 0.25: slow motion).
    ax : matplotlib.axes.Axes, optional
        Where to draw (default: a new figure).
    window : float or None
        Width of the view that follows the body [m]; None shows the whole path.
    trail : float
        Length of the drawn path behind the body [s of simulated time].
    duration : float, optional
        Length of the animation [s]; overrides ``speed``.

    Returns
    -------
    matplotlib.animation.FuncAnimation
        ``.save("walk.gif", writer="pillow")``, ``.to_jshtml()`` in a notebook; the figure
        is ``anim._fig`` (also ``ax.figure`` of a given ``ax``).
    """
    times = frame_times(tr, fps, speed, duration)
    ax = _axes(ax, (7.0, 3.0))
    ax.set_aspect("equal")
    ax.axhline(0.0, color="0.3", lw=1.2)
    ax.set_ylim(-0.05, max(float(np.nanmax(tr.y)), tr.params.r0) + 0.2)
    if window is None:
        ax.set_xlim(np.nanmin(tr.x) - 0.6, np.nanmax(tr.x) + 0.8)
    ax.set_xlabel(label("x"))
    ax.set_ylabel(label("y"))
    _gait_legend(ax, tr)
    frames = _Frames(ax, tr, times, window, trail)
    return animation.FuncAnimation(
        ax.figure, frames, frames=times.size, interval=1000.0 / fps, blit=False
    )
