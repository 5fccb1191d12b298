"""Every figure of the package reads in words: units written one way, no raw identifiers.

Each figure is drawn on small synthetic or tiny computed data, and every title, axis label
and colour-bar label is checked: a label ends with its unit in square brackets (one of the
units the package uses, ``[-]`` for dimensionless), and outside mathtext no title, label or
legend entry holds an underscore (a dataset key or variable name), a record tag like
``E820``, or an ASCII pair id like ``W->R``.
"""

from __future__ import annotations

import re

import matplotlib

matplotlib.use("Agg")  # tests only: the library never selects a backend

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import xarray as xr  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from test_region_figures import synthetic_regions  # noqa: E402

import slipgait  # noqa: E402
from slipgait.analyses.atlas import atlas_dataset  # noqa: E402
from slipgait.analyses.fixed_points import fixed_point_curves, fixed_points_dataset  # noqa: E402
from slipgait.mesh import disk_mesh  # noqa: E402
from slipgait.plots import style  # noqa: E402
from slipgait.plots.atlas import plot_atlas, plot_spectral_margins  # noqa: E402
from slipgait.plots.energy_study import plot_energy_angles, plot_energy_study  # noqa: E402
from slipgait.plots.fixed_points import plot_fixed_points  # noqa: E402
from slipgait.plots.regions import (  # noqa: E402
    finite_stability_figure,
    one_step_to_stable_figure,
    transitions_figure,
    viability_figure,
)
from slipgait.plots.section import plot_iterates, plot_region  # noqa: E402
from slipgait.plots.trajectory import animate, plot_com_path, plot_energy, plot_forces  # noqa: E402
from slipgait.plots.transition_example import (  # noqa: E402
    transition_animation,
    transition_sequence_figure,
    transition_timeseries_figure,
)
from slipgait.vocabulary import GAITS, TRANSITION_PAIRS  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore:Animation was deleted without rendering")

P = slipgait.Params()
TOL = slipgait.Tolerances()
W_FIXED = (0.976289775, 0.0, 70.0)

#: The units of the package's labels, as written between the brackets.
UNITS = {"m", "m/s", "°", "J", "N/m", "kN/m", "s", "-", "N", "body weights"}

_MATH = re.compile(r"\$[^$]*\$")
_UNIT = re.compile(r" \[(?P<unit>[^\[\]]+)\]$")
_RAW = {
    "an underscore (a key or variable name)": re.compile(r"_"),
    "a record tag like E820": re.compile(r"\bE\d+\b"),
    "an ASCII pair id like W->R": re.compile(r"->"),
}


def raw_identifiers(text: str) -> list[str]:
    """What in ``text`` (mathtext removed) reads as a raw identifier."""
    words = _MATH.sub("", text)
    return [what for what, pattern in _RAW.items() if pattern.search(words)]


def unit_problem(text: str) -> str | None:
    """Why a label breaks the unit convention, or None."""
    words = _MATH.sub("", text)
    m = _UNIT.search(words)
    if m is None:
        return "does not end with ' [unit]'"
    if m["unit"] not in UNITS:
        return f"unit [{m['unit']}] is not one of {sorted(UNITS)}"
    if words.count("[") != 1 or re.search(r"\((?:m|s|J|N|deg|degree|m/s)\)", words):
        return "writes a unit another way"
    return None


def figure_texts(fig: Figure) -> dict[str, list[str]]:
    """Titles, axis labels and legend entries of a figure (empty strings left out)."""
    titles = [fig._suptitle.get_text()] if fig._suptitle is not None else []
    labels, legends = [], []
    for ax in fig.axes:
        titles += [ax.get_title(loc) for loc in ("left", "center", "right")]
        labels += [ax.get_xlabel(), ax.get_ylabel()]
        for legend in [ax.get_legend(), *fig.legends]:
            if legend is not None:
                legends += [t.get_text() for t in legend.get_texts()]
    return {
        "titles": [t for t in titles if t],
        "labels": [t for t in labels if t],
        "legends": [t for t in legends if t],
    }


def check_figure(fig: Figure, legends: bool = True) -> None:
    texts = figure_texts(fig)
    assert texts["labels"], "a figure without axis labels"
    problems = [f"label {t!r} {why}" for t in texts["labels"] if (why := unit_problem(t))]
    kinds = ("titles", "labels", "legends") if legends else ("titles", "labels")
    problems += [
        f"{kind[:-1]} {t!r} holds {what}"
        for kind in kinds
        for t in texts[kind]
        for what in raw_identifiers(t)
    ]
    assert not problems, "\n".join(problems)


def _first_frame(anim) -> Figure:
    """The figure of an animation with its first frame drawn (text set as it plays)."""
    anim._init_draw()  # marks the animation as drawn: no warning when it is discarded
    anim._func(0)
    return anim._fig


def test_the_checks_catch_raw_identifiers_and_stray_units():
    assert raw_identifiers("E820: frac_viable_2deg") == [
        "an underscore (a key or variable name)",
        "a record tag like E820",
    ]
    assert raw_identifiers("R->GR") and raw_identifiers("paper_corrected_direct")
    assert raw_identifiers("finite stability $E_n$ (E = 820 J)") == []
    assert unit_problem("leg length r (m)") is not None
    assert unit_problem("viable window [deg]") is not None
    assert unit_problem("vertical velocity $v_y$ [m/s]") is None
    for text in style.LABELS.values():
        assert unit_problem(text) is None and not raw_identifiers(text), text


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def mesh() -> xr.Dataset:
    return disk_mesh(P, 600)


@pytest.fixture(scope="module")
def regions(mesh) -> xr.Dataset:
    return synthetic_regions(mesh)


@pytest.mark.parametrize(
    "draw",
    [finite_stability_figure, viability_figure, one_step_to_stable_figure, transitions_figure],
)
def test_region_figures_read_in_words(draw, regions, mesh):
    check_figure(draw(regions, mesh, P))


def test_section_and_trajectory_plots_read_in_words(regions, mesh):
    speed = xr.DataArray(
        np.linspace(0.0, 1.0, mesh.sizes["point"]),
        dims="point",
        name="touchdown_speed",
        attrs={"long_name": "speed at touchdown", "units": "m s-1"},
    )
    ax = plot_region(speed, mesh, params=P)
    assert ax.figure.axes[-1].get_ylabel() == "speed at touchdown [m/s]"  # CF units, our spelling
    check_figure(ax.figure)
    check_figure(plot_region(regions, mesh, variable="steps", gait="W").figure)
    steps = slipgait.iterate("W", 0.98, 0.2, [70.0] * 4 + [60.0], P)
    check_figure(plot_iterates(steps, start=(0.98, 0.2), params=P).figure)
    walk = slipgait.trajectory(*W_FIXED[:2], [W_FIXED[2]] * 2, "W", P)
    for ax in (
        plot_com_path(walk),
        plot_forces(walk),
        plot_forces(walk, unit="N"),
        plot_energy(walk),
    ):
        check_figure(ax.figure)
    check_figure(_first_frame(animate(walk, fps=10)))


def test_fixed_point_and_atlas_figures_read_in_words():
    curves = fixed_point_curves(np.arange(69.0, 71.1, 1.0), gaits=("W",), n_grid=301)
    fig = plot_fixed_points(fixed_points_dataset(curves))
    check_figure(fig)
    assert "walking (W)" in figure_texts(fig)["legends"]
    atlas = atlas_dataset(
        [69.0, 70.0, 71.0],
        [15000.0, 16000.0],
        [816.0, 820.0],
        P,
        816.0,
        15000.0,
        gaits=("W",),
        n_grid=301,
    )
    check_figure(plot_atlas(atlas))
    check_figure(plot_spectral_margins(atlas))


def _study() -> xr.Dataset:
    """A tiny energy study of the shape :func:`plot_energy_study` draws."""
    energies, alphas = [790.0, 820.0], np.array([65.0, 70.0])
    n_e, n_g = len(energies), len(GAITS)
    plateau = np.zeros((n_e, n_g, alphas.size), np.int8)
    plateau[1, GAITS.index("W"), 1] = 1
    fractions = np.linspace(0.0, 0.5, n_e * n_g).reshape(n_e, n_g)
    data = {
        name: (("energy", "gait"), fractions)
        for name in ("frac_finite_stable", "frac_viable_2deg", "frac_one_step_to_stable")
    }
    data["frac_transition"] = (("energy", "pair"), np.full((n_e, len(TRANSITION_PAIRS)), 0.1))
    data["plateau"] = (("energy", "gait", "alpha"), plateau)
    data["self_stable_alpha_min"] = (("energy", "gait"), np.full((n_e, n_g), 68.0))
    data["self_stable_alpha_max"] = (("energy", "gait"), np.full((n_e, n_g), 71.0))
    data["has_fixed_points"] = ("energy", np.array([0, 1], np.int8))
    coords = {
        "energy": energies,
        "gait": list(GAITS),
        "pair": [p.label for p in TRANSITION_PAIRS],
        "alpha": alphas,
    }
    return xr.Dataset(data, coords=coords, attrs={"max_steps": 25})


def test_energy_study_figures_have_titles_and_labels_in_words():
    # legends are the energy-study module's own (its pairs are labelled by their ids)
    check_figure(plot_energy_study(_study()), legends=False)
    check_figure(plot_energy_angles(_study()), legends=False)


def example_records() -> list[dict]:
    """Two records of the transition example's shape: one complete, one failing."""
    r0, vy0, alpha = W_FIXED
    steps = slipgait.iterate("W", r0, vy0, [alpha] * 3, P)
    states = [[s.r, s.vy] for s in steps]
    done = {
        "name": "constructed",
        "method": "simulation",
        "r0": r0,
        "vy0": vy0,
        "alphas": [alpha] * 3,
        "gaits": ["W"] * 3,
        "states": states,
        "simulated_states": states,
        "method_steps": 3,
        "completed_steps": 3,
        "failure": None,
        "transitions": [],
    }
    failing = dict(
        done,
        name="paper_printed",
        method="interpolation",
        completed_steps=2,
        simulated_states=states[:2] + [None],
        failure={"step": 3, "outcome": "liftoff_before_section"},
    )
    return [done, failing]


def test_transition_example_figures_name_the_examples_in_words(regions, mesh):
    records = example_records()
    for fig in (
        transition_sequence_figure(records, regions, mesh, P),
        transition_timeseries_figure(records, P, TOL),
    ):
        check_figure(fig)
        titles = " ".join(figure_texts(fig)["titles"])
        assert "A constructed example" in titles and "as printed" in titles
        assert "liftoff before section" in titles
    check_figure(_first_frame(transition_animation(records[0], P, TOL, fps=10)))
