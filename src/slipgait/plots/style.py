"""The one style of every figure: gait colours, colour maps and axis labels with units.

Every plotting function of :mod:`slipgait.plots` takes its colours and labels from here, so
a figure of the book and a figure a user draws with the package look and read the same.
Nothing here, nor anywhere in the package, selects a matplotlib backend: that is the
caller's choice (the workflow scripts use Agg).
"""

from __future__ import annotations

import math

from slipgait.analyses.terms import STABLE_VY_TOL
from slipgait.vocabulary import Gait, GaitPair

__all__ = [
    "ANGLE_CMAP",
    "GAIT_COLORS",
    "LABELS",
    "LINE_COLORS",
    "SEQUENTIAL_CMAP",
    "STABLE_SET_TEX",
    "VIABILITY_CMAP",
    "gait_color",
    "gait_title",
    "label",
    "pair_title",
    "tex_number",
]


def tex_number(value: float) -> str:
    """A number for a mathtext label: ``1e-3`` as ``10^{-3}``, other numbers with ``:g``."""
    exponent = math.log10(value) if value > 0 else math.nan
    if math.isfinite(exponent) and exponent == round(exponent) and abs(exponent) >= 3:
        return f"10^{{{int(round(exponent))}}}"
    return f"{value:g}"


#: The stable set in mathtext, ``|v_y| < 10^{-3}`` (no dollars).
STABLE_SET_TEX = f"|v_y| < {tex_number(STABLE_VY_TOL)}"

#: Line and marker colour of each gait.
GAIT_COLORS: dict[str, str] = {
    Gait.R.name: "tab:red",
    Gait.W.name: "tab:blue",
    Gait.GR.name: "tab:green",
}

#: Colour map of sequential fields without a map of their own (step counts).
SEQUENTIAL_CMAP = "viridis"

#: Colour map of viable-window widths (Fig. DARegion).
VIABILITY_CMAP = "plasma"

#: Colour map of angles of attack (Figs. OneStepRegion, TransRegion).
ANGLE_CMAP = "turbo"

#: Colours of the lines and shades that frame a panel of the section (matplotlib colour specs).
LINE_COLORS: dict[str, str] = {
    "disk": "0.2",  # boundary of the energy disk
    "r0": "0.4",  # the line r = r0 beyond which no stance is possible
    "vy0": "k",  # the line vy = 0
    "cap": "red",  # the step cap (stand-in for E_infinity)
    "boundary": "k",  # the V(2 degree) boundary
    "start_gait": "0.85",  # V(2 degree) of a transition's start gait (shaded)
    "start_region": "0.45",  # E_n (n >= 1) of a transition's start gait (dashed)
}

#: Axis labels, units in brackets, one spelling for the whole package.
LABELS: dict[str, str] = {
    "r": "leg length $r$ [m]",
    "vy": "vertical velocity $v_y$ [m/s]",
    "vx": "horizontal velocity $v_x$ [m/s]",
    "r_hat": r"$\hat r$ [m]",
    "vy_hat": r"$\hat v_y$ [m]",
    "alpha": r"angle of attack $\alpha$ [°]",
    "alpha_to_stable": f"angle of attack of the step into ${STABLE_SET_TEX}$ m/s [°]",
    "transition_alpha": "angle of attack of the transition step [°]",
    "energy": "energy $E$ [J]",
    "k": "leg stiffness $k$ [N/m]",
    "x": "$x$ [m]",
    "y": "$y$ [m]",
    "t": "time $t$ [s]",
    "steps": "steps under a constant angle before failing [-]",
    "viability": r"viable angle window $\Delta\alpha$ [°]",
    "spectral_radius": "spectral radius [-]",
}


def gait_color(gait: str | Gait) -> str:
    """The colour of a gait (``"R"``, ``"W"``, ``"GR"``)."""
    return GAIT_COLORS[Gait.parse(gait).name]


def gait_title(gait: str | Gait) -> str:
    """A panel title in words: ``"walking (W)"``."""
    g = Gait.parse(gait)
    return f"{g.title} ({g.name})"


def pair_title(pair: str | GaitPair) -> str:
    """A transition in words: ``"walking → running (W → R)"``."""
    p = GaitPair.parse(pair)
    return f"{p.start.title} → {p.target.title} ({p.start.name} → {p.target.name})"


def label(quantity: str) -> str:
    """The axis label of a quantity, with its unit."""
    try:
        return LABELS[quantity]
    except KeyError:
        raise ValueError(f"no axis label for {quantity!r}: known are {', '.join(LABELS)}") from None
