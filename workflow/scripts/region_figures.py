"""The paper's region figures of one energy (rule ``region_figures``)."""

import logging
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no display in a workflow job; the library never picks a backend

from _wflog import run  # noqa: E402

from slipgait import Params  # noqa: E402
from slipgait.data.io import open_dataset  # noqa: E402
from slipgait.plots.regions import plot_regions  # noqa: E402

LOG = logging.getLogger("slipgait.workflow")


def main(smk) -> None:
    params = Params(**smk.params.model)
    regions = open_dataset(smk.input.regions)
    mesh = open_dataset(smk.input.mesh)
    expected = {Path(path).resolve() for path in smk.output}
    outdir = Path(smk.output[0]).parent
    written = {Path(path).resolve() for path in plot_regions(regions, mesh, params, outdir)}
    LOG.info("wrote %s", sorted(str(path) for path in written))
    missing = expected - written
    if missing:
        raise RuntimeError(f"plot_regions did not write {sorted(str(p) for p in missing)}")


run(main, snakemake)  # noqa: F821
