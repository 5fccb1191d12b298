"""Mesh of the energy disk of one energy (rule ``mesh``)."""

import logging

from _wflog import run

from slipgait import Params, Tolerances
from slipgait.data.io import write_netcdf
from slipgait.data.provenance import with_provenance
from slipgait.mesh import disk_mesh

LOG = logging.getLogger("slipgait.workflow")


def main(smk) -> None:
    params = Params(**smk.params.model)
    tol = Tolerances(**smk.params.tolerances)
    mesh = disk_mesh(params, smk.params.n_vertices)
    LOG.info(
        "%d vertices (%d on the boundary), %d triangles, L = %.6g m",
        mesh.sizes["point"],
        mesh.attrs["n_boundary"],
        mesh.sizes["triangle"],
        params.L,
    )
    # the CF attributes of the variables are set by write_netcdf
    write_netcdf(with_provenance(mesh, params, tol), smk.output[0])


run(main, snakemake)  # noqa: F821
