"""The energy-study figures draw a study of known content."""

from __future__ import annotations

import numpy as np
import xarray as xr

from slipgait.data.paths import ENERGY_STUDY_FIGURES
from slipgait.plots.energy_study import plot_energy_angles, plot_energy_study, write_energy_figures
from slipgait.vocabulary import GAITS, TRANSITION_PAIRS


def _study() -> xr.Dataset:
    energies, alphas = [790.0, 820.0, 850.0], np.array([60.0, 65.0, 70.0, 75.0])
    n_e, n_g, n_a = len(energies), len(GAITS), alphas.size
    plateau = np.zeros((n_e, n_g, n_a), np.int8)
    plateau[1, GAITS.index("W"), 1:3] = 1
    lo = np.full((n_e, n_g), np.nan)
    lo[1, GAITS.index("W")] = 68.3
    data = {
        name: (("energy", "gait"), np.linspace(0.0, 0.5, n_e * n_g).reshape(n_e, n_g))
        for name in ("frac_finite_stable", "frac_viable_2deg", "frac_one_step_to_stable")
    }
    data["frac_transition"] = (("energy", "pair"), np.full((n_e, len(TRANSITION_PAIRS)), 0.1))
    data["plateau"] = (("energy", "gait", "alpha"), plateau)
    data["self_stable_alpha_min"] = (("energy", "gait"), lo)
    data["self_stable_alpha_max"] = (("energy", "gait"), lo + 2.9)
    data["has_fixed_points"] = ("energy", np.array([0, 1, 1], np.int8))
    return xr.Dataset(
        data,
        coords={
            "energy": energies,
            "gait": list(GAITS),
            "pair": [p.label for p in TRANSITION_PAIRS],
            "alpha": alphas,
        },
        attrs={"max_steps": 25},
    )


def test_figures_have_a_panel_per_region_and_per_gait(tmp_path):
    study = _study()
    sizes = plot_energy_study(study)
    assert len(sizes.axes) == 4 and all(len(ax.lines) for ax in sizes.axes)
    angles = plot_energy_angles(study)
    assert [ax.get_title() for ax in angles.axes] == [
        "running (R)",
        "walking (W)",
        "grounded running (GR)",
    ]
    written = write_energy_figures(study, tmp_path)
    assert [f.name for f in written] == list(ENERGY_STUDY_FIGURES)
    assert all(f.stat().st_size > 10_000 for f in written)


def _two_axis_study() -> xr.Dataset:
    """The study above as a 3 x 2 grid over (energy, k): the second k halves every fraction."""
    one = _study()
    parts = [one.assign_coords(k=12000.0), (one * 1).assign_coords(k=18000.0)]
    for name in ("frac_finite_stable", "frac_viable_2deg", "frac_one_step_to_stable"):
        parts[1][name] = parts[1][name] / 2
    study = xr.concat([p.expand_dims("k") for p in parts], dim="k").transpose("energy", "k", ...)
    study["k"].attrs = {"units": "N m-1", "long_name": "leg stiffness"}
    study.attrs = {"max_steps": 25}
    return study


def test_two_axis_figures_draw_one_curve_per_value_of_the_second_axis(tmp_path):
    study = _two_axis_study()
    sizes = plot_energy_study(study)
    # 3 fractions x 3 gaits, then the 4 pairs; each with a curve per k
    assert len(sizes.axes) == 3 * len(GAITS) + len(TRANSITION_PAIRS)
    for ax in sizes.axes:
        assert len(ax.lines) == 2
        assert [t.get_text() for t in ax.get_legend().get_texts()] == [
            "$k$ = 12000 N/m",
            "$k$ = 18000 N/m",
        ]
    # the second curve of a fraction is the first halved
    first = sizes.axes[0]
    np.testing.assert_allclose(first.lines[1].get_ydata(), first.lines[0].get_ydata() / 2)
    np.testing.assert_array_equal(first.lines[0].get_xdata(), study["energy"].values)
    angles = plot_energy_angles(study)
    assert len(angles.axes) == 2 * len(GAITS)
    assert angles.axes[3].get_title() == "running (R), $k$ = 18000 N/m"
    written = write_energy_figures(study, tmp_path)
    assert [f.name for f in written] == ["energy_k_study.png", "energy_k_study_angles.png"]
    assert all(f.stat().st_size > 10_000 for f in written)


def test_one_axis_study_over_k_is_drawn_against_k(tmp_path):
    study = _two_axis_study().isel(energy=1, drop=True)
    sizes = plot_energy_study(study)
    assert sizes.axes[0].get_xlabel() == "leg stiffness $k$ [N/m]"
    np.testing.assert_array_equal(sizes.axes[0].lines[0].get_xdata(), [12000.0, 18000.0])
    assert "leg stiffness" in sizes.get_suptitle()
    written = write_energy_figures(study, tmp_path)
    assert [f.name for f in written] == ["k_study.png", "k_study_angles.png"]
