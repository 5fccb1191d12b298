# Stage: symmetric fixed points of the one-step maps R, W and GR on the diameter vy = 0,
# their eigenvalues and the self-stable angle ranges (slipgait.analyses.fixed_points), on the
# config's angle grid; independent of the sweep (direct simulation, no mesh).
#   results_dir/{pset}/fixed_points.nc, results_dir/{pset}/figures/fixed_points.png

rule fixed_points:
    output:
        dataset=pset_path(FIXED_POINTS),
        figure=pset_path(figure_name(FIXED_POINTS_FIGURE)),
    log:
        pset_log("fixed_points"),
    benchmark:
        pset_benchmark("fixed_points"),
    params:
        model=model_params,
        tolerances=tolerance_params,
        alpha=alpha_params,
        n_grid=FIXED_POINTS_N_GRID,
    threads: config["regions"]["threads"]
    resources:
        mem_mb=lambda wildcards, attempt: 1000 * attempt,
        runtime=fixed_points_runtime,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/fixed_points.py"


# Stage: the 2-D orbit search (slipgait.analyses.fixed_points.orbits): every fixed point,
# symmetric or not, and every period-2 orbit of R, W and GR, by Newton's method on
# P^p(x) - x = 0 from a grid of starts (no sign change of vy' needed), with eigenvalues.
# On a coarser angle grid than the continuation (ORBITS_ALPHA_COUNT angles over the same
# range; 1 degree apart for the default 55-90 degree), to keep the default workflow cheap;
# orbits.json says which grid it used. The claims read it.
#   results_dir/{pset}/orbits.json
ORBITS_ALPHA_COUNT = 36


rule orbits:
    output:
        pset_path(ORBITS),
    log:
        pset_log("orbits"),
    benchmark:
        pset_benchmark("orbits"),
    params:
        model=model_params,
        tolerances=tolerance_params,
        # the continuation's angle range, at most ORBITS_ALPHA_COUNT angles
        alpha=lambda wildcards: {
            **alpha_params(wildcards),
            "count": min(int(alpha_params(wildcards)["count"]), ORBITS_ALPHA_COUNT),
        },
    threads: 1
    resources:
        mem_mb=lambda wildcards, attempt: 1000 * attempt,
        # about 5e5 steps per gait at 36 angles, and the fixed cost of ~1000 step calls
        runtime=lambda wildcards, attempt: 15 * attempt,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/orbits.py"
