"""The one style of every figure: colours, colour maps and axis labels with units.

Every plotting function of :mod:`slipgait.plots` takes its colours and labels from here, so
a figure of the book and a figure a user draws with the package look and read the same.
Nothing here, nor anywhere in the package, selects a matplotlib backend: that is the
caller's choice (the workflow scripts use Agg).

Colour choices
--------------
* Categorical colours (gaits, transition pairs, charts, legs, energy components) are taken
  from the colour-blind-safe palette of Okabe and Ito (2008), "Color Universal Design",
  :data:`OKABE_ITO`, plus black and greys. Each set stays distinguishable under simulated
  deuteranopia, protanopia and tritanopia (``tests/plots/test_style.py`` measures it in
  CIEDE2000). Where a distinction matters in print, a line style or marker carries it too
  (:data:`FIXED_POINT_STYLES`).
* Sequential fields use perceptually uniform colour maps (viridis, plasma, cividis), whose
  lightness rises monotonically, never a rainbow map.
* Axis and colour-bar labels end with the unit in square brackets, ``"leg length $r$ [m]"``,
  ``[-]`` for dimensionless quantities, ``[°]`` for angles (:data:`LABELS`, :func:`label`,
  :func:`unit_text`). Titles are words, not dataset keys.
"""

from __future__ import annotations

import math

from slipgait.analyses.terms import STABLE_VY_TOL
from slipgait.core.outcomes import CHART_DOUBLE_STANCE, CHART_FLIGHT, CHART_SINGLE_STANCE
from slipgait.vocabulary import TRANSITION_PAIRS, Gait, GaitPair

__all__ = [
    "ANGLE_CMAP",
    "CHART_COLORS",
    "ENERGY_COLORS",
    "FIXED_POINT_STYLES",
    "GAIT_COLORS",
    "LABELS",
    "LEG_COLORS",
    "LINE_COLORS",
    "OKABE_ITO",
    "PAIR_COLORS",
    "SEQUENTIAL_CMAP",
    "STABLE_SET_TEX",
    "VIABILITY_CMAP",
    "gait_color",
    "gait_title",
    "label",
    "pair_color",
    "pair_title",
    "tex_number",
    "unit_text",
]


def tex_number(value: float) -> str:
    """A number for a mathtext label: ``1e-3`` as ``10^{-3}``, other numbers with ``:g``."""
    exponent = math.log10(value) if value > 0 else math.nan
    if math.isfinite(exponent) and exponent == round(exponent) and abs(exponent) >= 3:
        return f"10^{{{int(round(exponent))}}}"
    return f"{value:g}"


#: The stable set in mathtext, ``|v_y| < 10^{-3}`` (no dollars).
STABLE_SET_TEX = f"|v_y| < {tex_number(STABLE_VY_TOL)}"

#: The palette of Okabe and Ito (2008), safe for the common colour-vision deficiencies.
OKABE_ITO: dict[str, str] = {
    "black": "#000000",
    "orange": "#E69F00",
    "sky_blue": "#56B4E9",
    "bluish_green": "#009E73",
    "yellow": "#F0E442",  # too light for lines on white: not used
    "blue": "#0072B2",
    "vermillion": "#D55E00",
    "reddish_purple": "#CC79A7",
}

#: Line and marker colour of each gait: running vermillion, walking blue, grounded running
#: bluish green (the red/blue/green of the literature, told apart without red-green vision).
GAIT_COLORS: dict[str, str] = {
    Gait.R.name: OKABE_ITO["vermillion"],
    Gait.W.name: OKABE_ITO["blue"],
    Gait.GR.name: OKABE_ITO["bluish_green"],
}

#: Colour of each transition pair (``"R->GR"``), none of them a gait colour: a pair's line
#: must not read as one gait.
PAIR_COLORS: dict[str, str] = dict(
    zip(
        (p.label for p in TRANSITION_PAIRS),
        (OKABE_ITO["orange"], OKABE_ITO["sky_blue"], "0.5", OKABE_ITO["black"]),
        strict=True,
    )
)

#: Colour of each chart of a path (flight, single stance, double stance): greys and sky
#: blue, so that gait-coloured markers on the path stand out.
CHART_COLORS: dict[int, str] = {
    CHART_FLIGHT: "0.6",
    CHART_SINGLE_STANCE: OKABE_ITO["black"],
    CHART_DOUBLE_STANCE: OKABE_ITO["sky_blue"],
}

#: Colour of each leg of a trajectory (leg 1 / front, leg 2 / back) and of their sum.
LEG_COLORS: dict[str, str] = {
    "leg1": OKABE_ITO["orange"],
    "leg2": OKABE_ITO["blue"],
    "total": OKABE_ITO["black"],
}

#: Colour of each energy component of a trajectory (the elastic energy per leg in its colour).
ENERGY_COLORS: dict[str, str] = {
    "kinetic": OKABE_ITO["bluish_green"],
    "gravitational": OKABE_ITO["sky_blue"],
    "elastic_leg1": LEG_COLORS["leg1"],
    "elastic_leg2": LEG_COLORS["leg2"],
    "total": OKABE_ITO["black"],
}

#: Line and marker style of stable and unstable fixed points: told apart without colour.
FIXED_POINT_STYLES: dict[str, dict[str, object]] = {
    "stable": {"ls": "-", "lw": 1.8, "marker": "o"},
    "unstable": {"ls": "--", "lw": 1.2, "marker": "x"},
}

#: Colour map of sequential fields without a map of their own (step counts).
SEQUENTIAL_CMAP = "viridis"

#: Colour map of viable-window widths (Fig. DARegion); designed for colour-vision deficiency.
VIABILITY_CMAP = "cividis"

#: Colour map of angles of attack (Figs. OneStepRegion, TransRegion). Coloured all along (no
#: grey middle as in cividis): TransRegion draws it over grey shades and beside grey lines.
ANGLE_CMAP = "plasma"

#: Colours of the lines and shades that frame a panel of the section (matplotlib colour
#: specs). Lines drawn over a colour map are black or near black: every map above keeps a
#: clear distance from them, also for colour-blind readers (mid greys vanish in cividis and,
#: for a dichromat, in plasma).
LINE_COLORS: dict[str, str] = {
    "disk": "0.2",  # boundary of the energy disk
    "r0": "k",  # the line r = r0 beyond which no stance is possible (dotted)
    "vy0": "k",  # the line vy = 0 (dashed)
    "cap": "k",  # the step cap (stand-in for E_infinity)
    "boundary": "k",  # the V(2 degree) boundary
    "start_gait": "0.85",  # V(2 degree) of a transition's start gait (shaded)
    "start_region": "0.2",  # E_n (n >= 1) of a transition's start gait (dashed)
}

#: Axis labels, units in brackets, one spelling for the whole package.
LABELS: dict[str, str] = {
    "r": "leg length $r$ [m]",
    "vy": "vertical velocity $v_y$ [m/s]",
    "vx": "horizontal velocity $v_x$ [m/s]",
    "r_hat": r"$\hat r$ [m]",
    "vy_hat": r"$\hat v_y$ [m]",
    "r_star": "leg length of the fixed point $r^*$ [m]",
    "alpha": r"angle of attack $\alpha$ [°]",
    "alpha_to_stable": f"angle of attack of the step into ${STABLE_SET_TEX}$ m/s [°]",
    "transition_alpha": "angle of attack of the transition step [°]",
    "energy": "energy $E$ [J]",
    "k": "leg stiffness $k$ [N/m]",
    "k_kN": "leg stiffness $k$ [kN/m]",
    "x": "$x$ [m]",
    "y": "$y$ [m]",
    "t": "time $t$ [s]",
    "steps": "steps under a constant angle before failing [-]",
    "viability": r"viable angle window $\Delta\alpha$ [°]",
    "spectral_radius": r"spectral radius $\max|\lambda|$ [-]",
    "min_spectral_radius": r"smallest spectral radius over $\alpha$ [-]",
    "area_fraction": "area fraction of the disk [-]",
    "force_N": "ground reaction force [N]",
    "force_bw": "ground reaction force [body weights]",
}

#: The label spelling of CF unit strings (``units`` attributes of the datasets).
_CF_UNITS: dict[str, str] = {
    "1": "-",
    "": "-",
    "degree": "°",
    "degrees": "°",
    "m s-1": "m/s",
    "N m-1": "N/m",
    "m s-2": "m/s²",
}


def gait_color(gait: str | Gait) -> str:
    """The colour of a gait (``"R"``, ``"W"``, ``"GR"``)."""
    return GAIT_COLORS[Gait.parse(gait).name]


def pair_color(pair: str | GaitPair) -> str:
    """The colour of a transition pair (``"W->R"``); pairs outside the paper's four: grey."""
    return PAIR_COLORS.get(GaitPair.parse(pair).label, "0.3")


def gait_title(gait: str | Gait) -> str:
    """A panel title in words: ``"walking (W)"``."""
    g = Gait.parse(gait)
    return f"{g.title} ({g.name})"


def pair_title(pair: str | GaitPair) -> str:
    """A transition in words: ``"walking → running (W → R)"``."""
    p = GaitPair.parse(pair)
    return f"{p.start.title} → {p.target.title} ({p.start.name} → {p.target.name})"


def unit_text(units: str | None) -> str:
    """A CF ``units`` string as written in labels: ``"m s-1"`` -> ``"m/s"``, ``"1"`` -> ``"-"``."""
    text = "" if units is None else str(units).strip()
    return _CF_UNITS.get(text, text)


def label(quantity: str, note: str | None = None) -> str:
    """The axis label of a quantity, with its unit; ``note`` goes before the unit.

    >>> label("steps", note="cap 25")
    'steps under a constant angle before failing, cap 25 [-]'
    """
    try:
        text = LABELS[quantity]
    except KeyError:
        raise ValueError(f"no axis label for {quantity!r}: known are {', '.join(LABELS)}") from None
    if note:
        words, unit = text.rsplit(" [", 1)
        text = f"{words}, {note} [{unit}"
    return text
