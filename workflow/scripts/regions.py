"""Finite stability, viability, stable-step and transition regions (rule ``regions``)."""

import logging

from _wflog import run

from slipgait import Params, Tolerances
from slipgait.analyses.regions import compute_regions
from slipgait.analyses.table import table_variables
from slipgait.data.attrs import apply_cf_attrs
from slipgait.data.datasets import read_chunks
from slipgait.data.io import open_dataset, write_netcdf
from slipgait.data.provenance import with_provenance

LOG = logging.getLogger("slipgait.workflow")


def main(smk) -> None:
    params = Params(**smk.params.model)
    tol = Tolerances(**smk.params.tolerances)
    # the regions read the maps through the one-step tables: only their variables
    maps = read_chunks(smk.input.chunks, only=table_variables())
    mesh = open_dataset(smk.input.mesh)
    regions = compute_regions(
        maps, mesh, params, tol, max_steps=smk.params.max_steps, threads=smk.threads
    )
    LOG.info("regions: %s", dict(regions.sizes))
    regions = with_provenance(apply_cf_attrs(regions), params, tol, max_steps=smk.params.max_steps)
    write_netcdf(regions, smk.output[0])


run(main, snakemake)  # noqa: F821
