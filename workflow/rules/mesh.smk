# Stage 1: Delaunay mesh of the energy disk of the section, one per parameter set.


rule mesh:
    output:
        pset_path(MESH),
    log:
        pset_log("mesh"),
    benchmark:
        pset_benchmark("mesh"),
    params:
        model=model_params,
        tolerances=tolerance_params,
        n_vertices=config["mesh"]["n_vertices"],
    threads: 1
    # first of all: every sweep waits for its mesh, and it takes a second (without it, a job
    # without inputs such as fixed_points may take the core the sweep needs)
    priority: 100
    resources:
        mem_mb=lambda wildcards, attempt: 1000 * attempt,
        runtime=lambda wildcards, attempt: 10 * attempt,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/mesh.py"
