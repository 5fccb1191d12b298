"""Figure of a fixed-points dataset: r* and the spectral radius against the angle of attack."""

from __future__ import annotations

import json

import numpy as np
import xarray as xr
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from numpy.typing import NDArray

from slipgait.plots.style import FIXED_POINT_STYLES, GAIT_COLORS, gait_title, label

__all__ = ["plot_fixed_points"]


def _styled_segments(alpha: NDArray, y: NDArray, stable: NDArray):
    """Runs of neighbouring finite points, split where stability changes (solid/dashed)."""
    ok = np.isfinite(y)
    runs = []
    i = 0
    n = y.size
    while i < n - 1:
        if not (ok[i] and ok[i + 1]):
            i += 1
            continue
        st = bool(stable[i] and stable[i + 1])
        j = i + 1
        while j < n - 1 and ok[j + 1] and bool(stable[j] and stable[j + 1]) == st:
            j += 1
        runs.append((alpha[i : j + 1], y[i : j + 1], st))
        i = j
    single = [
        k for k in range(n) if ok[k] and not (k > 0 and ok[k - 1]) and not (k < n - 1 and ok[k + 1])
    ]
    return runs, single


def _draw_gait(ax_r, ax_rho, alpha: NDArray, sub: xr.Dataset, colour: str) -> None:
    """The branches of one gait: r* above, the spectral radius below."""
    rho = np.hypot(sub["eig_re"].values, sub["eig_im"].values).max(axis=-1)
    for b in range(sub.sizes["branch"]):
        r = np.asarray(sub["r_star"].values[b], dtype=float)
        st = np.asarray(sub["stable"].values[b], dtype=bool)
        for ax, y in ((ax_r, r), (ax_rho, np.where(np.isfinite(r), rho[b], np.nan))):
            runs, single = _styled_segments(alpha, y, st)
            for a, v, is_stable in runs:
                style = FIXED_POINT_STYLES["stable" if is_stable else "unstable"]
                ax.plot(a, v, color=colour, lw=style["lw"], ls=style["ls"])
            for k in single:
                style = FIXED_POINT_STYLES["stable" if st[k] else "unstable"]
                ax.plot(alpha[k], y[k], style["marker"], color=colour, ms=3)


def plot_fixed_points(ds: xr.Dataset) -> Figure:
    """Figure of a fixed-points dataset: r* and the spectral radius against alpha.

    Stable stretches are solid, unstable ones dashed, one colour per gait
    (:data:`slipgait.plots.style.GAIT_COLORS`); the self-stable ranges of the dataset's
    attributes are shaded in the lower panel.

    Parameters
    ----------
    ds : xarray.Dataset
        A dataset of :func:`slipgait.analyses.fixed_points.fixed_points_dataset`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    alpha = np.asarray(ds["alpha"].values, dtype=float)
    gaits = [str(x) for x in ds["gait"].values]
    fig = Figure(figsize=(7.5, 6.5))
    ax_r, ax_rho = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    for g in gaits:
        colour = GAIT_COLORS.get(g, "k")
        _draw_gait(ax_r, ax_rho, alpha, ds.sel(gait=g), colour)
        for lo, hi in json.loads(str(ds.attrs.get(f"self_stable_ranges_{g}", "[]"))):
            ax_rho.axvspan(lo, hi, color=colour, alpha=0.12, lw=0)
    ax_rho.axhline(1.0, color="0.3", lw=0.8, ls=":")
    ax_rho.set_yscale("log")
    ax_rho.set_ylim(bottom=0.7)
    ax_r.set_ylabel(label("r_star"))
    ax_rho.set_ylabel(label("spectral_radius"))
    ax_rho.set_xlabel(label("alpha"))
    energy = ds.attrs.get("param_energy")
    title = "Symmetric fixed points on $v_y = 0$"
    ax_r.set_title(f"{title} (E = {energy:g} J)" if energy is not None else title)
    handles = [
        Line2D([], [], color=GAIT_COLORS[g], lw=1.8, label=gait_title(g))
        for g in gaits
        if g in GAIT_COLORS
    ]
    handles += [
        Line2D([], [], color="0.3", lw=s["lw"], ls=s["ls"], marker=s["marker"], ms=3, label=name)
        for name, s in FIXED_POINT_STYLES.items()
    ]
    ax_r.legend(handles=handles, loc="best", fontsize=8, ncol=2)
    ax_r.grid(alpha=0.3)
    ax_rho.grid(alpha=0.3, which="both")
    fig.set_layout_engine("tight")
    return fig
