"""The paper's 26-step transition example: search, replay, construction, figures
(rule ``transition_example``)."""

import inspect
import logging

import matplotlib

matplotlib.use("Agg")  # the workflow draws to files only

import numba  # noqa: E402
from _wflog import run  # noqa: E402

from slipgait import Params, Tolerances  # noqa: E402
from slipgait.analyses.transition_example import analyse  # noqa: E402
from slipgait.data.io import open_dataset, write_json  # noqa: E402
from slipgait.data.provenance import provenance_attrs  # noqa: E402
from slipgait.plots.transition_example import (  # noqa: E402
    animate_transition,
    plot_transition_sequence,
    plot_transition_timeseries,
)

LOG = logging.getLogger("slipgait.workflow")

# records shown in the time series and the animation, in order of preference
SERIES = ("paper_corrected_direct", "paper_corrected", "constructed")
ANIMATED = ("paper_corrected_direct", "constructed")


def compute(params: Params, tol: Tolerances, options: dict) -> list[dict]:
    """The records of :func:`analyse` with the given options, provenance attached."""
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
    return records


def draw(records: list[dict], params: Params, tol: Tolerances, smk) -> None:
    """The section paths, the time series and the animation."""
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
    animated = next((by_name[n] for n in ANIMATED if n in by_name), records[0])
    LOG.info("animating %s", animated["name"])
    animate_transition(animated, params, tol, smk.output.gif)


def main(smk) -> None:
    params = Params(**smk.params.model)
    tol = Tolerances(**smk.params.tolerances)
    numba.set_num_threads(min(int(smk.threads), numba.config.NUMBA_NUM_THREADS))
    options = dict(smk.params.options)
    LOG.info("options %s", options)
    records = compute(params, tol, options)
    write_json(records, smk.output.json)
    draw(records, params, tol, smk)


run(main, snakemake)  # noqa: F821
