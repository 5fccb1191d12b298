"""The animation of the 26-step example's direct simulation (rule ``transition_animation``)."""

import logging

import matplotlib

matplotlib.use("Agg")  # the workflow draws to files only

from _wflog import run  # noqa: E402

from slipgait import Params, Tolerances  # noqa: E402
from slipgait.data.io import read_json  # noqa: E402
from slipgait.plots.transition_example import animate_transition  # noqa: E402

LOG = logging.getLogger("slipgait.workflow")

# the record animated, in order of preference (else the first record)
ANIMATED = ("paper_corrected_direct", "constructed")


def main(smk) -> None:
    params = Params(**smk.params.model)
    tol = Tolerances(**smk.params.tolerances)
    records = read_json(smk.input.json)
    by_name = {rec["name"]: rec for rec in records}
    animated = next((by_name[n] for n in ANIMATED if n in by_name), records[0])
    LOG.info("animating %s", animated["name"])
    animate_transition(animated, params, tol, smk.output.gif)


run(main, snakemake)  # noqa: F821
