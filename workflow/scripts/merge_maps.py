"""Merge the sweep chunks of one parameter set into maps.nc (rule ``merge_maps``)."""

import logging

from _wflog import run

from slipgait.data.datasets import alpha_grid, merge_maps, require_usable
from slipgait.data.io import open_dataset, write_netcdf
from slipgait.data.paths import parse_param_set

LOG = logging.getLogger("slipgait.workflow")


def main(smk) -> None:
    grid = smk.params.grid
    expected = alpha_grid(grid["alpha_min"], grid["alpha_max"], grid["count"])
    # each chunk is checked against its checksum (a damaged one is removed, so the next
    # run recomputes it) and must be a complete maps dataset
    chunks = [open_dataset(path, "maps") for path in smk.input.chunks]
    maps = merge_maps(chunks, expected_alphas=expected)
    LOG.info("merged %d chunks: %s", len(chunks), dict(maps.sizes))
    # the set's folder name says its energy and the parameters that differ from params
    values = parse_param_set(smk.wildcards.pset)
    where = f"the maps at E = {values.pop('energy'):g} J" + "".join(
        f", {name} = {value:g}" for name, value in values.items()
    )
    write_netcdf(require_usable(maps, where, whole_grid=True), smk.output[0])


run(main, snakemake)  # noqa: F821
