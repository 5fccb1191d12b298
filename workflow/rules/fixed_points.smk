# Stage: symmetric fixed points of the one-step maps R, W and GR on the diameter vy = 0,
# their eigenvalues and the self-stable angle ranges (slipgait.analyses.fixed_points), on the
# config's angle grid; independent of the sweep (direct simulation, no mesh).
#   results_dir/E{energy}/fixed_points.nc, results_dir/E{energy}/figures/fixed_points.png

rule fixed_points:
    output:
        dataset=energy_path(FIXED_POINTS),
        figure=energy_path(figure_name(FIXED_POINTS_FIGURE)),
    log:
        energy_log("fixed_points"),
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
