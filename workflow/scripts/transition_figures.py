"""Figures of the 26-step example: its paths on the section over the regions, and the time
series of the shown records (rule ``transition_figures``)."""

import logging

import matplotlib

matplotlib.use("Agg")  # the workflow draws to files only

from _wflog import run  # noqa: E402

from slipgait import Params, Tolerances  # noqa: E402
from slipgait.data.io import open_dataset, read_json  # noqa: E402
from slipgait.plots.transition_example import (  # noqa: E402
    plot_transition_sequence,
    plot_transition_timeseries,
)

LOG = logging.getLogger("slipgait.workflow")

# records shown in the time series, in order of preference
SERIES = ("paper_corrected_direct", "paper_corrected", "constructed")


def main(smk) -> None:
    params = Params(**smk.params.model)
    tol = Tolerances(**smk.params.tolerances)
    records = read_json(smk.input.json)
    regions = open_dataset(smk.input.regions)
    mesh = open_dataset(smk.input.mesh)
    plot_transition_sequence(records, regions, mesh, params, smk.output.sequence)
    by_name = {rec["name"]: rec for rec in records}
    series = [by_name[name] for name in SERIES if name in by_name]
    if not series:
        # a small search (the test config) may complete nothing: show the partial replay
        series = sorted(records, key=lambda rec: -rec["completed_steps"])[:1]
        LOG.info("no completed example: plotting the partial replay of %s", series[0]["name"])
    plot_transition_timeseries(series, params, tol, smk.output.timeseries)


run(main, snakemake)  # noqa: F821
