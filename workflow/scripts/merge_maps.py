"""Merge the sweep chunks of one energy into maps.nc (rule ``merge_maps``)."""

import logging

from _wflog import run

from slipgait.data.datasets import alpha_grid, merge_maps, require_usable
from slipgait.data.io import open_dataset, write_netcdf

LOG = logging.getLogger("slipgait.workflow")


def main(smk) -> None:
    grid = smk.params.grid
    expected = alpha_grid(grid["alpha_min"], grid["alpha_max"], grid["count"])
    # each chunk is checked against its checksum (a damaged one is removed, so the next
    # run recomputes it) and must be a complete maps dataset
    chunks = [open_dataset(path, "maps") for path in smk.input.chunks]
    maps = merge_maps(chunks, expected_alphas=expected)
    LOG.info("merged %d chunks: %s", len(chunks), dict(maps.sizes))
    where = f"the maps at E = {float(smk.wildcards.energy):g} J"
    write_netcdf(require_usable(maps, where, whole_grid=True), smk.output[0])


run(main, snakemake)  # noqa: F821
