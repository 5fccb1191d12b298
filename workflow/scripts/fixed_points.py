"""Symmetric fixed points of R, W and GR over the angle grid, and their figure (rule
``fixed_points``)."""

import json
import logging

import numba
import numpy as np
from _wflog import run

from slipgait import Params, Tolerances
from slipgait.analyses.fixed_points import fixed_point_curves, fixed_points_dataset
from slipgait.data.datasets import alpha_grid
from slipgait.data.io import nan_to_none, save_figure, write_netcdf
from slipgait.data.provenance import with_provenance
from slipgait.plots.fixed_points import plot_fixed_points

LOG = logging.getLogger("slipgait.workflow")


def main(smk) -> None:
    params = Params(**smk.params.model)
    tol = Tolerances(**smk.params.tolerances)
    grid = smk.params.alpha
    alphas = alpha_grid(grid["alpha_min"], grid["alpha_max"], grid["count"])
    numba.set_num_threads(max(1, min(int(smk.threads), numba.config.NUMBA_NUM_THREADS)))
    curves = fixed_point_curves(alphas, params=params, tol=tol, n_grid=smk.params.n_grid)
    summary = curves.summary()
    for gait, info in summary.items():
        LOG.info(
            "%s: fixed points for alpha in %s, stable ranges %s, smallest spectral radius %s",
            gait,
            info["alpha_with_fixed_points"],
            [(x["alpha_min"], x["alpha_max"]) for x in info["stable_ranges"]],
            info["min_spectral_radius"],
        )
    ds = fixed_points_dataset(curves)
    # the summary as strict JSON (NaN -> null by the data layer's one converter)
    ds.attrs["summary"] = json.dumps(nan_to_none(summary))
    ds = with_provenance(ds, params, tol)
    LOG.info(
        "fixed points: %s, %d fixed points", dict(ds.sizes), int(np.sum(curves.n_fixed_points))
    )
    write_netcdf(ds, smk.output.dataset)
    save_figure(plot_fixed_points(ds), smk.output.figure)


run(main, snakemake)  # noqa: F821
