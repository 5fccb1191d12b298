"""The style's colours stay apart for colour-blind readers, and its colour maps are uniform.

The colour science is written out here from the standard formulas, with no dependency:
sRGB (IEC 61966-2-1) to CIELAB (D65 white), colour-vision deficiency simulated with the
matrices of Machado, Oliveira and Fernandes (2009, severity 1: dichromacy) applied to linear
RGB, and colour differences in CIEDE2000 (Sharma, Wu and Dalal 2005), checked against their
published test pairs.

Thresholds. A CIEDE2000 difference of about 10 is clearly visible between large patches; thin
lines and small markers need more, because the visible difference shrinks with the size of the
mark (Stone, Albers Szafir and Setlur 2014). The tests ask for ΔE00 >= 15 between any two
colours of one categorical set, in normal vision and under deuteranopia and protanopia (about
8% of men together), and ΔE00 >= 10 under tritanopia (rare, about 1 in 10 000). The old
red/green gait colours are 4.6 apart under deuteranopia.
"""

from __future__ import annotations

import ast
import itertools
import re
from pathlib import Path

import matplotlib
import numpy as np
import pytest
from matplotlib.colors import to_rgb

from slipgait.plots import style
from slipgait.vocabulary import GAITS, TRANSITION_PAIRS

REPO = Path(__file__).resolve().parents[2]
PLOTS = REPO / "src" / "slipgait" / "plots"

#: Minimal CIEDE2000 difference within a categorical set, per kind of vision.
MIN_DELTA_E = {"normal": 15.0, "deuteranopia": 15.0, "protanopia": 15.0, "tritanopia": 10.0}

#: Machado et al. (2009), Table 1, severity 1.0, for linear RGB.
MACHADO = {
    "normal": np.eye(3),
    "protanopia": np.array(
        [
            [0.152286, 1.052583, -0.204868],
            [0.114503, 0.786281, 0.099216],
            [-0.003882, -0.048116, 1.051998],
        ]
    ),
    "deuteranopia": np.array(
        [
            [0.367322, 0.860646, -0.227968],
            [0.280085, 0.672501, 0.047413],
            [-0.011820, 0.042940, 0.968881],
        ]
    ),
    "tritanopia": np.array(
        [
            [1.255528, -0.076749, -0.178779],
            [-0.078411, 0.930809, 0.147602],
            [0.004733, 0.691367, 0.303900],
        ]
    ),
}
VISIONS = tuple(MACHADO)

#: Linear sRGB to CIE XYZ (D65), and the D65 white point.
_RGB_TO_XYZ = np.array(
    [
        [0.4124564, 0.3575761, 0.1804375],
        [0.2126729, 0.7151522, 0.0721750],
        [0.0193339, 0.1191920, 0.9503041],
    ]
)
_WHITE = np.array([0.95047, 1.0, 1.08883])


def srgb_to_linear(rgb) -> np.ndarray:
    c = np.asarray(rgb, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_lab(lin) -> np.ndarray:
    xyz = (np.asarray(lin, dtype=np.float64) @ _RGB_TO_XYZ.T) / _WHITE
    d = 6.0 / 29.0
    f = np.where(xyz > d**3, np.cbrt(xyz), xyz / (3 * d * d) + 4.0 / 29.0)
    return np.array([116 * f[1] - 16, 500 * (f[0] - f[1]), 200 * (f[1] - f[2])])


def lab_seen(colour, vision: str = "normal") -> np.ndarray:
    """CIELAB of a matplotlib colour as seen with ``vision`` (a dichromat's simulation)."""
    lin = srgb_to_linear(to_rgb(colour)) @ MACHADO[vision].T
    return linear_to_lab(np.clip(lin, 0.0, 1.0))


def delta_e00(lab1, lab2) -> float:
    """CIEDE2000 colour difference (kL = kC = kH = 1)."""
    (L1, a1, b1), (L2, a2, b2) = lab1, lab2
    c_bar = (np.hypot(a1, b1) + np.hypot(a2, b2)) / 2
    g = 0.5 * (1 - np.sqrt(c_bar**7 / (c_bar**7 + 25.0**7)))
    a1p, a2p = (1 + g) * a1, (1 + g) * a2
    c1p, c2p = np.hypot(a1p, b1), np.hypot(a2p, b2)
    h1 = np.degrees(np.arctan2(b1, a1p)) % 360 if c1p else 0.0
    h2 = np.degrees(np.arctan2(b2, a2p)) % 360 if c2p else 0.0
    dh = 0.0
    if c1p * c2p:
        dh = h2 - h1
        dh = dh - 360 if dh > 180 else dh + 360 if dh < -180 else dh
    d_big_h = 2 * np.sqrt(c1p * c2p) * np.sin(np.radians(dh / 2))
    l_bar, cp_bar = (L1 + L2) / 2, (c1p + c2p) / 2
    if not c1p * c2p:
        h_bar = h1 + h2
    elif abs(h1 - h2) <= 180:
        h_bar = (h1 + h2) / 2
    else:
        h_bar = (h1 + h2 + 360) / 2 if h1 + h2 < 360 else (h1 + h2 - 360) / 2
    t = (
        1
        - 0.17 * np.cos(np.radians(h_bar - 30))
        + 0.24 * np.cos(np.radians(2 * h_bar))
        + 0.32 * np.cos(np.radians(3 * h_bar + 6))
        - 0.20 * np.cos(np.radians(4 * h_bar - 63))
    )
    d_theta = 30 * np.exp(-(((h_bar - 275) / 25) ** 2))
    r_c = 2 * np.sqrt(cp_bar**7 / (cp_bar**7 + 25.0**7))
    s_l = 1 + 0.015 * (l_bar - 50) ** 2 / np.sqrt(20 + (l_bar - 50) ** 2)
    s_c = 1 + 0.045 * cp_bar
    s_h = 1 + 0.015 * cp_bar * t
    r_t = -np.sin(np.radians(2 * d_theta)) * r_c
    dl, dc, dh_ = (L2 - L1) / s_l, (c2p - c1p) / s_c, d_big_h / s_h
    return float(np.sqrt(dl**2 + dc**2 + dh_**2 + r_t * dc * dh_))


def min_difference(colours, vision: str) -> tuple[float, tuple]:
    """The smallest ΔE00 between two of ``colours`` as seen with ``vision``, and the pair."""
    labs = {c: lab_seen(c, vision) for c in colours}
    return min((delta_e00(labs[a], labs[b]), (a, b)) for a, b in itertools.combinations(colours, 2))


# --- the colour science itself ---------------------------------------------------------------

# Sharma, Wu and Dalal (2005), Table 1: pairs 1, 7, 17, 25 and 32 (Lab, Lab, ΔE00)
SHARMA = [
    ((50.0, 2.6772, -79.7751), (50.0, 0.0, -82.7485), 2.0425),
    ((50.0, 0.0, 0.0), (50.0, -1.0, 2.0), 2.3669),
    ((50.0, 2.5, 0.0), (73.0, 25.0, -18.0), 27.1492),
    ((60.2574, -34.0099, 36.2677), (60.4626, -34.1751, 39.4387), 1.2644),
    ((2.0776, 0.0795, -1.1350), (0.9033, -0.0636, -0.5514), 0.9082),
]


@pytest.mark.parametrize(("lab1", "lab2", "expected"), SHARMA)
def test_ciede2000_reproduces_the_published_test_pairs(lab1, lab2, expected):
    assert delta_e00(lab1, lab2) == pytest.approx(expected, abs=1e-4)
    assert delta_e00(lab2, lab1) == pytest.approx(expected, abs=1e-4)


def test_cielab_of_reference_colours():
    np.testing.assert_allclose(lab_seen("white"), [100.0, 0.0, 0.0], atol=1e-3)
    np.testing.assert_allclose(lab_seen("#FF0000"), [53.24, 80.09, 67.20], atol=0.01)
    np.testing.assert_allclose(lab_seen("#0000FF"), [32.30, 79.19, -107.86], atol=0.01)


def test_dichromat_simulations_keep_greys_and_merge_their_confusion_colours():
    for vision, matrix in MACHADO.items():
        np.testing.assert_allclose(matrix.sum(axis=1), 1.0, atol=1e-5, err_msg=vision)
        assert delta_e00(lab_seen("0.5", vision), lab_seen("0.5")) < 0.5  # greys unchanged
    # a red and a green of equal lightness: far apart in normal vision, close to a deuteranope
    red, green = "#B05050", "#5A8A3A"
    assert delta_e00(lab_seen(red), lab_seen(green)) > 30
    assert delta_e00(lab_seen(red, "deuteranopia"), lab_seen(green, "deuteranopia")) < 12


# --- categorical colours ---------------------------------------------------------------------

PALETTES = {
    "gaits": [style.GAIT_COLORS[g] for g in GAITS],
    "transition pairs": [style.PAIR_COLORS[p.label] for p in TRANSITION_PAIRS],
    "charts": list(style.CHART_COLORS.values()),
    "legs": list(style.LEG_COLORS.values()),
    "energy components": list(style.ENERGY_COLORS.values()),
}


@pytest.mark.parametrize("vision", VISIONS)
@pytest.mark.parametrize("palette", PALETTES)
def test_categorical_colours_stay_apart_for_colour_blind_readers(palette, vision):
    colours = PALETTES[palette]
    assert len(set(colours)) == len(colours), f"{palette}: a colour is used twice"
    distance, pair = min_difference(colours, vision)
    assert distance >= MIN_DELTA_E[vision], (
        f"{palette} under {vision}: {pair} only ΔE00 = {distance:.1f}"
    )


def test_old_red_green_gait_colours_fail_and_the_new_ones_pass():
    old = ["tab:red", "tab:blue", "tab:green"]  # the gait colours before the palette change
    distance, pair = min_difference(old, "deuteranopia")
    assert pair == ("tab:red", "tab:green") and distance < 5.0 < MIN_DELTA_E["deuteranopia"]
    assert min_difference(old, "protanopia")[0] < 30.0
    new = PALETTES["gaits"]
    for vision in VISIONS:
        assert min_difference(new, vision)[0] >= MIN_DELTA_E[vision], vision
    assert set(new) <= set(style.OKABE_ITO.values())


def test_gait_and_pair_colours_are_visible_on_white_and_pairs_are_not_gaits():
    for vision in VISIONS:
        for colour in PALETTES["gaits"] + PALETTES["transition pairs"]:
            assert delta_e00(lab_seen(colour, vision), lab_seen("white", vision)) >= 20.0
    assert not set(PALETTES["gaits"]) & set(PALETTES["transition pairs"])
    assert style.pair_color("W->R") == style.PAIR_COLORS["W->R"]


def test_stable_and_unstable_fixed_points_differ_without_colour():
    stable, unstable = style.FIXED_POINT_STYLES["stable"], style.FIXED_POINT_STYLES["unstable"]
    assert stable["ls"] != unstable["ls"] and stable["marker"] != unstable["marker"]


#: The frame lines of the section figures and the colour maps they are drawn over.
LINES_OVER_MAPS = {
    "cap": ("SEQUENTIAL_CMAP",),
    "r0": ("SEQUENTIAL_CMAP", "VIABILITY_CMAP", "ANGLE_CMAP"),
    "boundary": ("VIABILITY_CMAP", "ANGLE_CMAP"),
    "vy0": ("ANGLE_CMAP",),
    "start_region": ("ANGLE_CMAP",),
    "start_gait": ("ANGLE_CMAP",),  # the grey shade beneath the transition angles
}


@pytest.mark.parametrize("vision", VISIONS)
def test_lines_drawn_over_colour_maps_stay_visible(vision):
    for key, maps in LINES_OVER_MAPS.items():
        line = lab_seen(style.LINE_COLORS[key], vision)
        for name in maps:
            cmap = matplotlib.colormaps[getattr(style, name)]
            closest = min(
                delta_e00(line, lab_seen(cmap(x)[:3], vision)) for x in np.linspace(0, 1, 65)
            )
            assert closest >= MIN_DELTA_E[vision], f"{key} over {name} under {vision}"


def test_angle_map_never_turns_grey():
    # its faces lie on a grey shade beside grey lines: a grey stretch of the map would read
    # as the shade (cividis is grey in its middle, chroma 2)
    cmap = matplotlib.colormaps[style.ANGLE_CMAP]
    chroma = [np.hypot(*lab_seen(cmap(x)[:3])[1:]) for x in np.linspace(0, 1, 65)]
    assert min(chroma) >= 30.0
    grey_middle = lab_seen(matplotlib.colormaps["cividis"](0.5)[:3])
    assert np.hypot(*grey_middle[1:]) < 5.0


# --- colour maps -----------------------------------------------------------------------------

#: Perceptually uniform sequential maps of matplotlib (and their reverses).
UNIFORM_MAPS = {"viridis", "plasma", "inferno", "magma", "cividis"}
UNIFORM_MAPS |= {f"{m}_r" for m in UNIFORM_MAPS}

#: Rainbow and other hue-cycling maps whose lightness goes up and down.
RAINBOW_MAPS = (
    "jet|turbo|hsv|rainbow|gist_rainbow|nipy_spectral|Spectral|gist_ncar|prism|flag|brg"
    "|gist_stern|CMRmap|terrain|ocean|gist_earth|gnuplot2|gnuplot"
)
_RAINBOW = re.compile(rf"""(?:["']|\bcm\.|\bcolormaps\.)(?:{RAINBOW_MAPS})(?:_r)?(?:["']|\b)""")


def lightness_is_monotonic(name: str) -> bool:
    """Lightness L* rises (or falls) all along the map, over at least 60 units of L*."""
    cmap = matplotlib.colormaps[name]
    lightness = np.array([lab_seen(cmap(x)[:3])[0] for x in np.linspace(0, 1, 65)])
    steps = np.diff(lightness)
    return bool((np.all(steps > 0) or np.all(steps < 0)) and np.ptp(lightness) >= 60)


def _style_colour_maps() -> set[str]:
    """Every colour-map name in style.py: the *_CMAP constants and any string literal naming
    a registered colour map."""
    names = {v for k, v in vars(style).items() if k.endswith("_CMAP")}
    tree = ast.parse((PLOTS / "style.py").read_text())
    literals = {
        n.value for n in ast.walk(tree) if isinstance(n, ast.Constant) and isinstance(n.value, str)
    }
    return names | {s for s in literals if s in matplotlib.colormaps}


def test_every_colour_map_of_the_style_is_perceptually_uniform():
    names = _style_colour_maps()
    assert {style.SEQUENTIAL_CMAP, style.VIABILITY_CMAP, style.ANGLE_CMAP} <= names
    for name in names:
        assert name in UNIFORM_MAPS, f"{name} is not a perceptually uniform map"
        assert lightness_is_monotonic(name), name


@pytest.mark.parametrize("name", ["turbo", "jet", "hsv", "rainbow", "Spectral", "nipy_spectral"])
def test_rainbow_maps_fail_the_uniformity_check(name):
    assert not lightness_is_monotonic(name)
    assert _RAINBOW.search(f'ax.tripcolor(tri, v, cmap="{name}")')
    assert _RAINBOW.search(f"plt.cm.{name}(0.5)")


def _figure_sources() -> list[Path]:
    return sorted(PLOTS.glob("*.py")) + sorted((REPO / "notebooks").glob("*.md"))


def test_no_plotting_module_or_notebook_names_a_rainbow_map():
    files = _figure_sources()
    assert len(files) > 10
    found = [
        f"{path.relative_to(REPO)}:{n}: {line.strip()}"
        for path in files
        for n, line in enumerate(path.read_text().splitlines(), 1)
        if _RAINBOW.search(line)
    ]
    assert not found, "rainbow colour maps:\n" + "\n".join(found)
    assert not _RAINBOW.search('cmap="viridis", label="jets of air"')
