# Stage: the claims under model, numerics and reading variants
# (slipgait.analyses.claims.variants), at the energy the book shows (config book_energy).
# Two resolutions: the default run's maps and regions, and a coarse run swept here with the
# config's tolerances and with the paper's numerics (Tolerances.paper_numerics()). Sizes come
# from the optional config section `variants` (n_vertices, alpha_count, max_steps, threads,
# chains_at_default); the defaults (2,000 vertices x 100 angles, 25 steps) take about a
# minute on 2 cores.
#   results_dir/E{book_energy}/claim_variants.json: "results" is variant -> claim ->
#   resolution ("default", "coarse") -> {measured, verdict, reason, headline}, null where a
#   variant was not computed at that resolution; "sentences" one line per claim not
#   reproduced at the default run; "failure_rules" our outcomes against the paper's rules.

from slipgait.data.paths import CLAIM_VARIANTS

VARIANT_OPTIONS = {
    "n_vertices": 2000,
    "alpha_count": 100,
    "max_steps": 25,
    "threads": 2,
    "chains_at_default": False,
    **dict(config.get("variants", {})),
}
VARIANT_TARGETS = [CLAIM_VARIANTS]


rule claim_variants:
    input:
        chunks=pset_chunks(BOOK_ENERGY_TAG),
        regions=pset_path(REGIONS, BOOK_ENERGY_TAG),
        mesh=pset_path(MESH, BOOK_ENERGY_TAG),
        fixed_points=pset_path(FIXED_POINTS, BOOK_ENERGY_TAG),
        orbits=pset_path(ORBITS, BOOK_ENERGY_TAG),
    output:
        pset_path(CLAIM_VARIANTS, BOOK_ENERGY_TAG),
    log:
        pset_log("claim_variants", BOOK_ENERGY_TAG),
    benchmark:
        pset_benchmark("claim_variants", BOOK_ENERGY_TAG),
    params:
        model={**config["params"], "energy": float(config["book_energy"])},
        tolerances=dict(config["tolerances"]),
        alpha=dict(config["alpha"]),
        options=VARIANT_OPTIONS,
    threads: int(VARIANT_OPTIONS["threads"])
    resources:
        mem_mb=lambda wildcards, attempt: merge_mem_mb(wildcards, attempt) + 500,
        runtime=lambda wildcards, attempt: 20 * attempt,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/variants.py"
