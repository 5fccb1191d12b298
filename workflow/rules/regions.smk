# Stage 3: finite stability, viability, one step to the stable set and transition
# regions on the mesh (slipgait.analyses.regions.compute_regions).


rule regions:
    input:
        maps=f"{RESULTS}/E{{energy}}/maps.nc",
        mesh=f"{RESULTS}/E{{energy}}/mesh.nc",
    output:
        f"{RESULTS}/E{{energy}}/regions.nc",
    log:
        f"{RESULTS}/E{{energy}}/logs/regions.log",
    params:
        model=model_params,
        tolerances=tolerance_params,
        max_steps=config["regions"]["max_steps"],
    threads: config["regions"]["threads"]
    resources:
        mem_mb=regions_mem_mb,
        runtime=regions_runtime,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/regions.py"
