"""One-step maps of all mesh vertices for one chunk of the angle grid (rule ``sweep_chunk``)."""

import logging

from _wflog import run

from slipgait import Params, Tolerances
from slipgait.data.datasets import chunk_alphas, require_usable, sweep_maps
from slipgait.data.io import open_dataset, write_netcdf
from slipgait.vocabulary import Family, is_success

LOG = logging.getLogger("slipgait.workflow")


def main(smk) -> None:
    params = Params(**smk.params.model)
    tol = Tolerances(**smk.params.tolerances)
    grid = smk.params.grid
    alphas = chunk_alphas(
        grid["alpha_min"], grid["alpha_max"], grid["count"], grid["chunk"], grid["n_chunks"]
    )
    mesh = open_dataset(smk.input.mesh, "mesh")
    LOG.info(
        "chunk %d of %d: %d angles in [%.6g, %.6g] deg x %d points",
        grid["chunk"],
        grid["n_chunks"],
        alphas.size,
        alphas[0],
        alphas[-1],
        mesh.sizes["point"],
    )
    maps = sweep_maps(mesh, alphas, params, tol, threads=smk.threads)
    for family in Family:
        outcome = maps[f"{family.prefix}_outcome"].values
        ok = int(is_success(outcome).sum())
        LOG.info("%s: %d of %d steps succeeded", family.prefix, ok, outcome.size)
    # a family without a single physical outcome means unusable integrator settings:
    # stop here rather than write maps that make every claim NaN
    where = f"sweep chunk {grid['chunk']} at E = {params.energy:g} J"
    write_netcdf(require_usable(maps, where), smk.output[0])


run(main, snakemake)  # noqa: F821
