"""The fixed-points figure draws a dataset of the analysis, bare or as written."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from slipgait.analyses.fixed_points import fixed_point_curves, fixed_points_dataset
from slipgait.plots.fixed_points import plot_fixed_points


def test_plot_fixed_points_of_a_small_grid(tmp_path):
    curves = fixed_point_curves(np.arange(69.0, 71.1, 1.0), gaits=("W",), n_grid=301)
    fig = plot_fixed_points(fixed_points_dataset(curves))
    assert isinstance(fig, Figure)
    ax_r, ax_rho = fig.axes
    assert ax_r.lines and ax_rho.get_yscale() == "log"
    fig.savefig(tmp_path / "fixed_points.png")
    assert (tmp_path / "fixed_points.png").stat().st_size > 10_000
