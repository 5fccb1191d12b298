"""Tests of the region figures on a synthetic regions dataset."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest
import xarray as xr
from matplotlib.figure import Figure

import slipgait
from slipgait.data.integrity import checksum_path
from slipgait.data.paths import REGION_FIGURES
from slipgait.mesh import disk_mesh
from slipgait.plots.regions import (
    finite_stability_figure,
    one_step_to_stable_figure,
    plot_regions,
    transitions_figure,
    viability_figure,
)

_PNG = b"\x89PNG\r\n\x1a\n"


def synthetic_regions(mesh: xr.Dataset, cap: int = 25) -> xr.Dataset:
    """Regions whose fields are simple functions of the hat coordinates."""
    rh = mesh["r_hat"].values / np.abs(mesh["r_hat"].values).max()
    vh = mesh["vy_hat"].values / np.abs(mesh["vy_hat"].values).max()
    rho = np.hypot(rh, vh)
    n = rh.size
    steps = np.stack(
        [
            np.clip(np.round(10 * (1 - rho)), 0, cap),
            np.where(rho < 0.4, cap, np.clip(np.round(20 * (1 - rho)), 0, cap)),
            np.where(rh > 0, np.clip(np.round(5 * (1 - rho)), 0, cap), 0),
        ]
    ).astype(np.int16)
    viability = np.where(steps > 0, 12.0 * (1 - rho)[None, :], np.nan)
    alpha_stable = np.where(np.abs(vh) < 0.5, 55.0 + 35.0 * (rh + 1) / 2, np.nan)
    transition = np.full((4, n), np.nan)
    transition[1, rho < 0.5] = 70.0
    transition[2, (rho < 0.7) & (rh > 0)] = 60.0
    ds = xr.Dataset(
        {
            "steps": (("gait", "point"), steps),
            "steps_interp": (("gait", "point"), steps),
            "viability": (("gait", "point"), viability),
            "viability_alpha_min": (("gait", "point"), 60.0 + 0 * viability),
            "viability_alpha_max": (("gait", "point"), 60.0 + viability),
            "alpha_to_stable": (("gait", "point"), np.stack([alpha_stable] * 3)),
            "vy_after_stable_step": (("gait", "point"), np.zeros((3, n))),
            "transition_alpha": (("pair", "point"), transition),
        },
        coords={
            "gait": ["R", "W", "GR"],
            "pair": ["R->GR", "GR->W", "W->GR", "W->R"],
            "r": ("point", mesh["r"].values),
            "vy": ("point", mesh["vy"].values),
            "r_hat": ("point", mesh["r_hat"].values),
            "vy_hat": ("point", mesh["vy_hat"].values),
        },
        attrs={"max_steps": cap, "alpha_min": 55.0, "alpha_max": 90.0, "n_alpha": 400},
    )
    return ds


@pytest.fixture(scope="module")
def mesh_and_regions():
    params = slipgait.Params()
    mesh = disk_mesh(params, 600)
    return params, mesh, synthetic_regions(mesh)


def test_plot_regions_writes_the_four_pngs(tmp_path: Path, mesh_and_regions):
    params, mesh, ds = mesh_and_regions
    out = plot_regions(ds, mesh, params, tmp_path / "figs")
    assert [p.name for p in out] == list(REGION_FIGURES)
    for p in out:
        data = p.read_bytes()
        assert data.startswith(_PNG) and len(data) > 20_000
    # atomic writes leave no temporary files behind (the data layer's checksum files may stay)
    written = set((tmp_path / "figs").iterdir()) - {checksum_path(p) for p in out}
    assert sorted(x.name for x in written) == sorted(REGION_FIGURES)


def test_plot_regions_handles_empty_regions(tmp_path: Path, mesh_and_regions):
    params, mesh, ds = mesh_and_regions
    empty = ds.copy(deep=True)
    empty["steps"][:] = 0
    empty["viability"][:] = np.nan
    empty["alpha_to_stable"][:] = np.nan
    empty["transition_alpha"][:] = np.nan
    out = plot_regions(empty, mesh, params, tmp_path)
    assert all(p.exists() for p in out)


def test_plot_regions_rejects_mismatched_mesh(tmp_path: Path, mesh_and_regions):
    params, mesh, ds = mesh_and_regions
    with pytest.raises(ValueError, match="points"):
        plot_regions(ds.isel(point=slice(0, 100)), mesh, params, tmp_path)


@pytest.mark.parametrize(
    "draw", [finite_stability_figure, viability_figure, one_step_to_stable_figure]
)
def test_gait_figures_draw_into_given_axes(draw, mesh_and_regions):
    params, mesh, ds = mesh_and_regions
    fig, axes = plt.subplots(1, 3)
    try:
        assert draw(ds, mesh, params, axes=axes) is fig
        assert all(ax.get_title() for ax in axes)
    finally:
        plt.close(fig)


def test_transitions_figure_returns_a_figure(mesh_and_regions):
    params, mesh, ds = mesh_and_regions
    fig = transitions_figure(ds, mesh, params)
    try:
        assert isinstance(fig, Figure) and len(fig.axes) == 5  # four panels and a colour bar
    finally:
        plt.close(fig)


def test_library_selects_no_backend():
    code = (
        "import matplotlib; matplotlib.use('pdf'); import slipgait.plots.regions; "
        "assert matplotlib.get_backend() == 'pdf', matplotlib.get_backend()"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
