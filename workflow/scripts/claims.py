"""The paper's quantitative statements checked against the data (rule ``claims``)."""

import logging

from _wflog import run

from slipgait import Params, Tolerances
from slipgait.analyses.claims import evaluate_claims
from slipgait.data.datasets import read_chunks
from slipgait.data.io import open_dataset, read_json, write_json
from slipgait.data.provenance import provenance_attrs

LOG = logging.getLogger("slipgait.workflow")


def main(smk) -> None:
    params = Params(**smk.params.model)
    tol = Tolerances(**smk.params.tolerances)
    # the claims read only the maps' angle grid: no variable is decompressed
    maps = read_chunks(smk.input.chunks, only=[])
    regions = open_dataset(smk.input.regions)
    mesh = open_dataset(smk.input.mesh)
    fixed_points = open_dataset(smk.input.fixed_points)
    orbits = read_json(smk.input.orbits)
    claims = evaluate_claims(maps, regions, params, mesh, fixed_points, orbits)
    for claim in claims:
        LOG.info("%s: %s (%s)", claim["id"], claim["verdict"], claim["reason"])
    document = {
        "energy": params.energy,
        "provenance": provenance_attrs(params, tol),
        "regions_max_steps": regions.attrs.get("max_steps"),
        "orbit_search_n_alpha": orbits.get("n_alpha"),
        "claims": claims,
    }
    # NaN in the measured numbers becomes null here, in the data layer's one JSON writer
    write_json(document, smk.output[0])


run(main, snakemake)  # noqa: F821
