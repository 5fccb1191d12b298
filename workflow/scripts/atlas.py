"""The atlas of self-stable gaits over (alpha, k) and (alpha, E), and its stability diagrams
(rule ``atlas``)."""

import json
import logging

import numba
import numpy as np
from _wflog import run

from slipgait import Params, Tolerances
from slipgait.analyses.atlas import atlas_dataset
from slipgait.data.datasets import alpha_grid
from slipgait.data.io import save_figure, write_netcdf
from slipgait.data.provenance import with_provenance
from slipgait.plots.atlas import plot_atlas

LOG = logging.getLogger("slipgait.workflow")


def _linspace(grid: dict) -> np.ndarray:
    return np.linspace(float(grid["min"]), float(grid["max"]), int(grid["count"]))


def _logged_map(function, jobs):
    """``map`` that logs each row of the atlas as it is done (rows take seconds each)."""
    jobs = list(jobs)
    for i, job in enumerate(jobs, 1):
        row = function(job)
        params = job[1]
        LOG.info("row %d/%d done: k = %g N/m, E = %g J", i, len(jobs), params.k, params.energy)
        yield row


def main(smk) -> None:
    cfg = smk.params.atlas
    tol = Tolerances(**smk.params.tolerances)
    k_plane, e_plane = cfg["k_plane"], cfg["energy_plane"]
    # the provenance's parameters: the model's, at the k plane's energy
    params = Params(**smk.params.model, energy=float(k_plane["energy"]))
    alphas = alpha_grid(cfg["alpha"]["min"], cfg["alpha"]["max"], cfg["alpha"]["count"])
    numba.set_num_threads(max(1, min(int(smk.threads), numba.config.NUMBA_NUM_THREADS)))
    ds = atlas_dataset(
        alphas,
        _linspace(k_plane["k"]),
        _linspace(e_plane["energy"]),
        params,
        k_plane_energy=float(k_plane["energy"]),
        energy_plane_k=float(e_plane["k"]),
        tol=tol,
        n_grid=int(cfg.get("n_grid", 401)),
        map_rows=_logged_map,
    )
    for axis, info in json.loads(ds.attrs["coexistence"]).items():
        LOG.info(
            "%s plane: W stable at %d values, R at %d, both at %d, same angle at %d",
            axis,
            len(info["stable_values"]["W"]),
            len(info["stable_values"]["R"]),
            len(info["both_stable"]),
            len(info["same_alpha"]),
        )
    ds = with_provenance(ds, params, tol)
    LOG.info("atlas: %s", dict(ds.sizes))
    write_netcdf(ds, smk.output.dataset)
    save_figure(plot_atlas(ds), smk.output.figure)


run(main, snakemake)  # noqa: F821
