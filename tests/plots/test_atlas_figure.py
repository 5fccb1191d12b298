"""The atlas figure draws the stability diagrams of both planes of a tiny atlas."""

from __future__ import annotations

from matplotlib.figure import Figure

from slipgait import Params
from slipgait.analyses.atlas import atlas_dataset
from slipgait.plots.atlas import plot_atlas, plot_spectral_margins


def test_plot_atlas_of_a_tiny_grid(tmp_path):
    ds = atlas_dataset(
        [69.0, 70.0, 71.0],
        [15000.0, 16000.0],
        [816.0, 820.0],
        Params(),
        816.0,
        15000.0,
        gaits=("W",),
        n_grid=301,
    )
    fig = plot_atlas(ds)
    assert isinstance(fig, Figure)
    ax_k, ax_e = fig.axes
    # W is stable around 70 degree at 816 J: filled bars in both planes
    assert ax_k.collections and ax_e.collections
    assert "kN/m" in ax_k.get_ylabel() and "J" in ax_e.get_ylabel()
    fig.savefig(tmp_path / "atlas.png")
    assert (tmp_path / "atlas.png").stat().st_size > 10_000
    margins = plot_spectral_margins(ds)
    ax_k, ax_e = margins.axes
    assert ax_k.get_yscale() == "log" and len(ax_e.lines) == 2  # W and the line rho = 1
    # W is stable at 816 J and 15 kN/m: its smallest spectral radius is below 1 there
    assert min(ax_k.lines[0].get_ydata()) < 1.0
