"""Parameter study (rules ``energy_summary`` and ``energy_study``).

``energy_summary``: region sizes, plateau angles and stable fixed-point angles of one
parameter set.
``energy_study``: the summaries of all parameter sets joined over the study's axes (the
energy, or one or two of k, m, r0, g), and its figures.
"""

import logging
from pathlib import Path

from _wflog import run

from slipgait import Params, Tolerances
from slipgait.analyses.energy_study import coexistence_summary, summarize_energy
from slipgait.analyses.table import table_variables
from slipgait.data.datasets import read_chunks
from slipgait.data.energy_study import join_study
from slipgait.data.io import open_dataset, write_netcdf
from slipgait.data.provenance import with_provenance
from slipgait.plots.energy_study import write_energy_figures

LOG = logging.getLogger("slipgait.workflow")


def summary(smk) -> None:
    params = Params(**smk.params.model)
    tol = Tolerances(**smk.params.tolerances)
    # an empty list when no rule of the workflow computes the fixed points
    found = list(smk.input.fixed_points)
    fixed_points = open_dataset(found[0]) if found else None
    LOG.info("fixed points: %s", "used" if fixed_points is not None else "not computed")
    ds = summarize_energy(
        open_dataset(smk.input.regions),
        open_dataset(smk.input.mesh),
        # the plateau angles read the maps through the one-step tables: only their variables
        read_chunks(smk.input.chunks, only=table_variables()),
        params,
        tol,
        fixed_points=fixed_points,
        max_steps=smk.params.max_steps,
        threads=smk.threads,
    )
    for name in (
        "frac_finite_stable",
        "frac_viable_2deg",
        "frac_one_step_to_stable",
        "plateau_alpha_min",
        "plateau_alpha_max",
    ):
        values = {str(g): round(float(ds[name].sel(gait=g)), 4) for g in ds["gait"].values}
        LOG.info("%s: %s", name, values)
    write_netcdf(with_provenance(ds, params, tol), smk.output[0])


def study(smk) -> None:
    axes = tuple(smk.params.axes)
    ds = join_study(list(smk.input.summaries), axes)
    for axis in axes:
        LOG.info("%s: %s", axis, ds[axis].values.tolist())
    for key, value in coexistence_summary(ds).items():
        LOG.info("%s: %s", key, value)
    write_netcdf(ds, smk.output.study)
    expected = [Path(path) for path in smk.output.figures]
    names = [path.name for path in expected]
    written = write_energy_figures(ds, expected[0].parent, names)
    LOG.info("wrote %s", [str(path) for path in written])
    missing = {p.resolve() for p in expected} - {p.resolve() for p in written}
    if missing:
        raise RuntimeError(f"write_energy_figures did not write {sorted(str(p) for p in missing)}")


run({"energy_summary": summary, "energy_study": study}[snakemake.rule], snakemake)  # noqa: F821
