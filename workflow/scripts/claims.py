"""The paper's quantitative statements checked against the data (rule ``claims``)."""

import logging

from _wflog import run

from slipgait import Params, Tolerances
from slipgait.analyses.claims import evaluate_claims
from slipgait.data.io import open_dataset, write_json
from slipgait.data.provenance import provenance_attrs

LOG = logging.getLogger("slipgait.workflow")


def main(smk) -> None:
    params = Params(**smk.params.model)
    tol = Tolerances(**smk.params.tolerances)
    maps = open_dataset(smk.input.maps)
    regions = open_dataset(smk.input.regions)
    mesh = open_dataset(smk.input.mesh)
    claims = evaluate_claims(maps, regions, params, mesh)
    for claim in claims:
        LOG.info("%s", claim)
    document = {
        "energy": params.energy,
        "provenance": provenance_attrs(params, tol),
        "regions_max_steps": regions.attrs.get("max_steps"),
        "claims": claims,
    }
    # NaN in the measured numbers becomes null here, in the data layer's one JSON writer
    write_json(document, smk.output[0])


run(main, snakemake)  # noqa: F821
