"""The claims under model, numerics and reading variants (rule ``claim_variants``).

Two resolutions: the default run's maps and regions, and a coarse run made here (its own
mesh and angle grid, config section ``variants``), swept and analysed once with the config's
tolerances and once with the paper's numerics (slipgait.Tolerances.paper_numerics()).
"""

import logging

from _wflog import run

from slipgait import Params, Tolerances
from slipgait.analyses.claims.variants import (
    PAPER_FAILURE_RULES,
    VARIANTS,
    describe,
    evaluate_resolution,
    summary_sentences,
)
from slipgait.analyses.regions import compute_regions
from slipgait.analyses.table import table_variables
from slipgait.data.datasets import alpha_grid, read_chunks, sweep_maps
from slipgait.data.io import open_dataset, read_json, write_json
from slipgait.data.provenance import provenance_attrs
from slipgait.mesh import disk_mesh

LOG = logging.getLogger("slipgait.workflow")


def _coarse(params, tol, options, alpha, threads):
    """Mesh, maps and regions of the coarse run: default numerics and every numerics variant."""
    mesh = disk_mesh(params, int(options["n_vertices"]))
    alphas = alpha_grid(alpha["min"], alpha["max"], int(options["alpha_count"]))
    cap = int(options["max_steps"])
    runs = {}
    for name, v_tol in [("default", tol)] + [
        (v.name, v.make_tolerances(tol)) for v in VARIANTS if v.tolerances is not None
    ]:
        maps = sweep_maps(mesh, alphas, params, v_tol, threads=threads)
        runs[name] = (maps, compute_regions(maps, mesh, params, v_tol, cap, threads))
        LOG.info("coarse run %s: %d points x %d angles", name, mesh.sizes["point"], alphas.size)
    return mesh, runs


def _grid(results):
    measured = results["default"]["running_mean_steps"]["measured"]
    return {k: measured[k] for k in ("n_point", "n_alpha", "max_steps")}


def main(smk) -> None:
    params = Params(**smk.params.model)
    tol = Tolerances(**smk.params.tolerances)
    options = smk.params.options
    threads = smk.threads
    # the variants read the maps through the one-step tables: only their variables
    maps = read_chunks(smk.input.chunks, only=table_variables())
    regions = open_dataset(smk.input.regions)
    mesh = open_dataset(smk.input.mesh)
    fixed_points = open_dataset(smk.input.fixed_points)
    orbits = read_json(smk.input.orbits)
    evidence = dict(fixed_points=fixed_points, orbits=orbits)

    default, default_extra = evaluate_resolution(
        maps, regions, params, mesh, tol, **evidence,
        with_chains=bool(options.get("chains_at_default", False)), threads=threads,
    )  # fmt: skip
    c_mesh, runs = _coarse(params, tol, options, smk.params.alpha, threads)
    numerics = {k: v for k, v in runs.items() if k != "default"}
    coarse, coarse_extra = evaluate_resolution(
        *runs["default"], params, c_mesh, tol, **evidence, numerics=numerics, threads=threads
    )
    by_res = {"default": default, "coarse": coarse}
    results = {
        v.name: {
            cid: {res: (None if by_res[res][v.name] is None else by_res[res][v.name][cid])
                  for res in by_res}
            for cid in coarse["default"]
        }
        for v in VARIANTS
    }  # fmt: skip
    sentences = summary_sentences(results)
    for text in sentences.values():
        LOG.info("%s", text)
    document = {
        "energy": params.energy,
        "provenance": provenance_attrs(params, tol),
        "resolutions": {"default": _grid(default), "coarse": _grid(coarse)},
        "variants": describe(),
        "failure_rules": {
            o.label: {"state": state, "rule": rule}
            for o, (state, rule) in PAPER_FAILURE_RULES.items()
        },
        "results": results,
        "variant_numbers": {"default": default_extra, "coarse": coarse_extra},
        "sentences": sentences,
    }
    write_json(document, smk.output[0])


run(main, snakemake)  # noqa: F821
