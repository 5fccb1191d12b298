# Stage: the atlas of self-stable gaits (slipgait.analyses.atlas), only when the config has
# an `atlas` section (config/atlas.yaml): the fixed-point continuation of R, W and GR over
# (alpha, k) at one energy and over (alpha, E) at one leg stiffness, and its stability
# diagrams. Independent of the sweep (direct simulation, no mesh).
#   results_dir/atlas.nc, results_dir/figures/atlas.png
# ATLAS_TARGETS (empty without the section) joins GLOBAL_TARGETS in the Snakefile.

from slipgait.data.paths import ATLAS, ATLAS_FIGURE


ATLAS_TARGETS = []
if config.get("atlas"):
    _validate_atlas(config["atlas"])
    ATLAS_TARGETS = [ATLAS, figure_name(ATLAS_FIGURE)]

    rule atlas:
        output:
            dataset=results_path(ATLAS),
            figure=results_path(figure_name(ATLAS_FIGURE)),
        log:
            results_path(log_name("atlas")),
        benchmark:
            results_path(benchmark_name("atlas")),
        params:
            model=dict(config["params"]),
            tolerances=dict(config["tolerances"]),
            atlas=dict(config["atlas"]),
        threads: config["atlas"].get("threads", 2)
        resources:
            mem_mb=lambda wildcards, attempt: 1000 * attempt,
            runtime=atlas_runtime,
        conda:
            "../envs/slipgait.yaml"
        script:
            "../scripts/atlas.py"
