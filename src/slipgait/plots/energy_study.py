"""Figures of the energy study: region sizes and sustaining angles against the energy."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from slipgait.analyses.terms import VIABILITY_THRESHOLD
from slipgait.data.io import save_figure
from slipgait.data.paths import ENERGY_STUDY_FIGURES
from slipgait.plots.style import STABLE_SET_TEX, gait_color, gait_title, label
from slipgait.vocabulary import GAITS, TRANSITION_PAIRS, Gait

__all__ = ["plot_energy_angles", "plot_energy_study", "write_energy_figures"]

# markers tell the gaits and the pairs apart in print, where the colours may not
_GAIT_MARKERS = {Gait.R.name: "o", Gait.W.name: "s", Gait.GR.name: "^"}
_PAIR_STYLES = [
    {"color": color, "marker": marker}
    for color, marker in zip(
        ("tab:orange", "tab:cyan", "tab:olive", "tab:purple"), ("o", "s", "^", "D"), strict=True
    )
]
_FRACTION_TITLES = {
    "frac_finite_stable": "finite stability: at least max_steps steps",
    "frac_viable_2deg": f"viability: window of at least {VIABILITY_THRESHOLD:g}°",
    "frac_one_step_to_stable": f"one step into ${STABLE_SET_TEX}$ m/s",
}


def _gait_style(gait: str) -> dict[str, Any]:
    return {"color": gait_color(gait), "marker": _GAIT_MARKERS[gait], "label": gait_title(gait)}


def _new_figure(n_rows: int, n_cols: int, size: tuple[float, float]) -> tuple[Figure, Any]:
    fig = Figure(figsize=size, layout="constrained")
    axes = fig.subplots(n_rows, n_cols, squeeze=False)
    return fig, axes


def plot_energy_study(study: xr.Dataset) -> Figure:
    """Region sizes against the energy: one panel per region kind, one line per gait or pair.

    Parameters
    ----------
    study : xarray.Dataset
        The energy study (:func:`slipgait.data.energy_study.join_energy_summaries`).

    Returns
    -------
    matplotlib.figure.Figure
        2 x 2 panels: area fractions of the disk with at least ``max_steps`` steps, with a
        viable window of at least 2°, reaching the stable set in one step (per gait), and with
        a transition step (per pair), against the energy [J].
    """
    energy = np.asarray(study["energy"].values, dtype=np.float64)
    cap = study.attrs.get("max_steps", "max_steps")
    fig, axes = _new_figure(2, 2, (10.0, 7.5))
    for ax, name in zip(axes.flat[:3], _FRACTION_TITLES, strict=True):
        for gait in GAITS:
            ax.plot(energy, study[name].sel(gait=gait).values, **_gait_style(gait), lw=1.5, ms=5)
        ax.set_title(_FRACTION_TITLES[name].replace("max_steps", str(cap)), fontsize=10)
    ax = axes.flat[3]
    for pair, style in zip(TRANSITION_PAIRS, _PAIR_STYLES, strict=True):
        values = study["frac_transition"].sel(pair=pair.label).values
        ax.plot(energy, values, label=pair.label, **style, lw=1.5, ms=5)
    ax.set_title(
        f"transition step into V({VIABILITY_THRESHOLD:g}°) of the target gait", fontsize=10
    )
    for ax in axes.flat:
        ax.set_xlabel(label("energy"))
        ax.set_ylabel("area fraction of the disk [-]")
        ax.set_ylim(bottom=0.0)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Region sizes on the section S against the energy")
    return fig


def _draw_angles(ax, study: xr.Dataset, gait: str, has_fp: np.ndarray, span: float) -> None:
    """One gait's panel: plateau angles as marks, stable fixed-point angles as bars."""
    energy = np.asarray(study["energy"].values, dtype=np.float64)
    alphas = np.asarray(study["alpha"].values, dtype=np.float64)
    cap = study.attrs.get("max_steps", "max_steps")
    flags = np.asarray(study["plateau"].sel(gait=gait).values) == 1
    ie, ia = np.nonzero(flags)
    ax.scatter(
        energy[ie],
        alphas[ia],
        s=12,
        marker="s",
        color=gait_color(gait),
        label=f"plateau ({cap} steps)",
    )
    lo = np.asarray(study["self_stable_alpha_min"].sel(gait=gait).values)
    hi = np.asarray(study["self_stable_alpha_max"].sel(gait=gait).values)
    ok = has_fp & np.isfinite(lo)
    if ok.any():
        ax.vlines(
            energy[ok] + 0.01 * span,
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


def plot_energy_angles(study: xr.Dataset) -> Figure:
    """Angles of attack that sustain each gait, against the energy.

    Parameters
    ----------
    study : xarray.Dataset
        The energy study (:func:`slipgait.data.energy_study.join_energy_summaries`).

    Returns
    -------
    matplotlib.figure.Figure
        One panel per gait: a mark at (E, alpha) for every grid angle with a plateau (some
        vertex makes ``max_steps`` constant-angle steps), and, where fixed points were
        computed, a black bar from the smallest to the largest angle with a stable fixed point.
    """
    energy = np.asarray(study["energy"].values, dtype=np.float64)
    alphas = np.asarray(study["alpha"].values, dtype=np.float64)
    fig, axes = _new_figure(1, 3, (12.0, 4.2))
    has_fp = np.asarray(study["has_fixed_points"].values) == 1
    span = float(np.ptp(energy)) if energy.size > 1 else 20.0
    for ax, gait in zip(axes.flat, GAITS, strict=True):
        _draw_angles(ax, study, gait, has_fp, span)
        ax.set_title(gait_title(gait), fontsize=10)
        ax.set_xlabel(label("energy"))
        ax.set_ylabel(label("alpha"))
        ax.set_ylim(alphas.min() - 1.0, alphas.max() + 1.0)
        ax.set_xlim(energy.min() - 0.05 * span, energy.max() + 0.05 * span)
        ax.grid(True, alpha=0.3)
    fig.suptitle("Constant angles of attack that sustain each gait")
    return fig


def write_energy_figures(study: xr.Dataset, folder: str | Path) -> list[Path]:
    """Draw the figures of the study and write them atomically.

    Parameters
    ----------
    study : xarray.Dataset
        The energy study.
    folder : str or Path
        Folder receiving the files named in :data:`slipgait.data.paths.ENERGY_STUDY_FIGURES`
        (created if needed).

    Returns
    -------
    list of Path
        The files written, in the order of :data:`slipgait.data.paths.ENERGY_STUDY_FIGURES`.
    """
    plots = dict(zip(ENERGY_STUDY_FIGURES, (plot_energy_study, plot_energy_angles), strict=True))
    return [save_figure(plot(study), Path(folder) / name) for name, plot in plots.items()]
