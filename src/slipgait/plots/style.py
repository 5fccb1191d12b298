"""The one style of every figure: gait colours, colour maps and axis labels with units.

Every plotting function of :mod:`slipgait.plots` takes its colours and labels from here, so
a figure of the book and a figure a user draws with the package look and read the same.
Nothing here, nor anywhere in the package, selects a matplotlib backend: that is the
caller's choice (the workflow scripts use Agg).
"""

from __future__ import annotations

from slipgait.vocabulary import Gait

__all__ = [
    "GAIT_COLORS",
    "LABELS",
    "SEQUENTIAL_CMAP",
    "gait_color",
    "gait_title",
    "label",
]

#: Line and marker colour of each gait.
GAIT_COLORS: dict[str, str] = {"R": "tab:red", "W": "tab:blue", "GR": "tab:green"}

#: Colour map of every sequential field (step counts, window widths, angles).
SEQUENTIAL_CMAP = "viridis"

#: Axis labels, units in brackets, one spelling for the whole package.
LABELS: dict[str, str] = {
    "r": "leg length $r$ [m]",
    "vy": "vertical velocity $v_y$ [m/s]",
    "vx": "horizontal velocity $v_x$ [m/s]",
    "r_hat": r"$\hat r$ [m]",
    "vy_hat": r"$\hat v_y$ [m]",
    "alpha": r"angle of attack $\alpha$ [°]",
    "energy": "energy $E$ [J]",
    "k": "leg stiffness $k$ [N/m]",
    "x": "$x$ [m]",
    "y": "$y$ [m]",
    "t": "time $t$ [s]",
    "steps": "steps under a constant angle [-]",
    "viability": "viable window [°]",
    "spectral_radius": "spectral radius [-]",
}


def gait_color(gait: str | Gait) -> str:
    """The colour of a gait (``"R"``, ``"W"``, ``"GR"``)."""
    return GAIT_COLORS[Gait.parse(gait).name]


def gait_title(gait: str | Gait) -> str:
    """A panel title in words: ``"walking (W)"``."""
    g = Gait.parse(gait)
    return f"{g.title} ({g.name})"


def label(quantity: str) -> str:
    """The axis label of a quantity, with its unit."""
    try:
        return LABELS[quantity]
    except KeyError:
        raise ValueError(f"no axis label for {quantity!r}: known are {', '.join(LABELS)}") from None
