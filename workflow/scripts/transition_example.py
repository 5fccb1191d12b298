"""The paper's 26-step transition example: search, replay, construction, figures
(rule ``transition_example``)."""

import inspect
import logging

import numba
from _wflog import run

from slipgait import Params, Tolerances
from slipgait.analyses.transition_example import (
    analyse,
    animate_transition,
    plot_transition_sequence,
    plot_transition_timeseries,
)
from slipgait.data.io import open_dataset, provenance_attrs, write_json

LOG = logging.getLogger("slipgait.workflow")


def main(smk) -> None:
    params = Params(**smk.params.model)
    tol = Tolerances(**smk.params.tolerances)
    numba.set_num_threads(min(int(smk.threads), numba.config.NUMBA_NUM_THREADS))
    options = dict(smk.params.options)
    LOG.info("options %s", options)
    known = set(inspect.signature(analyse).parameters) - {"params", "tol", "log", "alphas_deg"}
    unknown = sorted(set(options) - known)
    if unknown:
        raise ValueError(
            f"unknown transition_example option(s) {unknown}: expected some of {sorted(known)}"
        )
    records = analyse(params, tol, log=LOG.info, **options)
    provenance = provenance_attrs(params, tol)
    for rec in records:
        rec["provenance"] = provenance
        LOG.info(
            "%s (%s): %d steps by its method, %d by direct simulation, failure %s",
            rec["name"],
            rec["method"],
            rec["method_steps"],
            rec["completed_steps"],
            rec["failure"],
        )
    write_json(records, smk.output.json)
    regions = open_dataset(smk.input.regions)
    mesh = open_dataset(smk.input.mesh)
    plot_transition_sequence(records, regions, mesh, params, smk.output.sequence)
    by_name = {rec["name"]: rec for rec in records}
    series = [
        by_name[name]
        for name in ("paper_corrected_direct", "paper_corrected", "constructed")
        if name in by_name
    ]
    if not series:
        # a small search (the test config) may complete nothing: show the partial replay
        series = sorted(records, key=lambda rec: -rec["completed_steps"])[:1]
        LOG.info("no completed example: plotting the partial replay of %s", series[0]["name"])
    plot_transition_timeseries(series, params, tol, smk.output.timeseries)
    animated = next(
        (by_name[n] for n in ("paper_corrected_direct", "constructed") if n in by_name),
        records[0],
    )
    LOG.info("animating %s", animated["name"])
    animate_transition(animated, params, tol, smk.output.gif)


run(main, snakemake)  # noqa: F821
