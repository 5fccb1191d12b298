"""Every period-1 and period-2 orbit of R, W and GR over a coarse angle grid (rule
``orbits``)."""

import logging

import numba
from _wflog import run

from slipgait import Params, Tolerances
from slipgait.analyses.fixed_points.orbits import orbit_search
from slipgait.data.datasets import alpha_grid
from slipgait.data.io import write_json
from slipgait.data.provenance import provenance_attrs

LOG = logging.getLogger("slipgait.workflow")


def main(smk) -> None:
    params = Params(**smk.params.model)
    tol = Tolerances(**smk.params.tolerances)
    grid = smk.params.alpha
    alphas = alpha_grid(grid["alpha_min"], grid["alpha_max"], grid["count"])
    numba.set_num_threads(max(1, min(int(smk.threads), numba.config.NUMBA_NUM_THREADS)))
    search = orbit_search(alphas, params=params, tol=tol)
    for gait, info in search.summary().items():
        LOG.info(
            "%s: %d orbits %s, %d stable %s, smallest spectral radius %s at %s degree",
            gait,
            info["n_orbits"],
            info["n_orbits_by_kind"],
            info["n_stable"],
            info["n_stable_by_kind"],
            info["min_spectral_radius"],
            info["min_spectral_radius_alpha"],
        )
    document = {
        "energy": params.energy,
        "provenance": provenance_attrs(params, tol),
        "title": "orbits of period 1 and 2 of R, W, GR (2-D Newton search) and their stability",
        "comment": (
            f"searched on {alphas.size} angles, a coarser grid than the fixed-point "
            "continuation's (fixed_points.nc); an orbit that exists only between two "
            "searched angles is not in this list"
        ),
        **search.as_dict(),
    }
    # NaN (unknown eigenvalues) becomes null here, in the data layer's one JSON writer
    write_json(document, smk.output[0])


run(main, snakemake)  # noqa: F821
