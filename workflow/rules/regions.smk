# Stage 3: finite stability, viability, one step to the stable set and transition
# regions on the mesh (slipgait.analyses.regions.compute_regions).


rule regions:
    input:
        chunks=pset_chunks(),
        mesh=pset_path(MESH),
    output:
        pset_path(REGIONS),
    log:
        pset_log("regions"),
    benchmark:
        pset_benchmark("regions"),
    params:
        model=model_params,
        tolerances=tolerance_params,
        max_steps=config["regions"]["max_steps"],
    # the path to the regions, which most results wait for, goes first
    priority: 10
    threads: config["regions"]["threads"]
    resources:
        mem_mb=regions_mem_mb,
        runtime=regions_runtime,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/regions.py"
