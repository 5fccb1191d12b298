# Stage 1: Delaunay mesh of the energy disk of the section, one per energy.


rule mesh:
    output:
        energy_path(MESH),
    log:
        energy_log("mesh"),
    benchmark:
        energy_benchmark("mesh"),
    params:
        model=model_params,
        tolerances=tolerance_params,
        n_vertices=config["mesh"]["n_vertices"],
    threads: 1
    resources:
        mem_mb=lambda wildcards, attempt: 1000 * attempt,
        runtime=lambda wildcards, attempt: 10 * attempt,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/mesh.py"
