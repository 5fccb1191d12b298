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
