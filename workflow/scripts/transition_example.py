"""The paper's 26-step transition example: search, replay and construction (rule
``transition_example``). It needs no other result: it tabulates its own maps, so it runs
beside the sweep. The figures are drawn by ``transition_figures.py`` and
``transition_animation.py``."""

import inspect
import logging

import numba
from _wflog import run

from slipgait import Params, Tolerances
from slipgait.analyses.transition_example import analyse
from slipgait.data.io import write_json
from slipgait.data.provenance import provenance_attrs

LOG = logging.getLogger("slipgait.workflow")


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


def main(smk) -> None:
    params = Params(**smk.params.model)
    tol = Tolerances(**smk.params.tolerances)
    numba.set_num_threads(min(int(smk.threads), numba.config.NUMBA_NUM_THREADS))
    options = dict(smk.params.options)
    LOG.info("options %s", options)
    write_json(compute(params, tol, options), smk.output.json)


run(main, snakemake)  # noqa: F821
