"""The planner on the paper's four transitions (rule ``planner``): plans, noisy executions
with feedback, start states and target sets, for the book's planner chapter. It needs no
other result: it finds its own fixed points."""

import logging

import numba
from _wflog import run

from slipgait import Params, Tolerances
from slipgait.analyses.planner.example import analyse
from slipgait.data.io import write_json
from slipgait.data.provenance import provenance_attrs

LOG = logging.getLogger("slipgait.workflow")


def main(smk) -> None:
    params = Params(**smk.params.model)
    tol = Tolerances(**smk.params.tolerances)
    numba.set_num_threads(min(int(smk.threads), numba.config.NUMBA_NUM_THREADS))
    result = analyse(params, tol, log=LOG.info)
    result["provenance"] = provenance_attrs(params, tol)
    write_json(result, smk.output.json)


run(main, snakemake)  # noqa: F821
