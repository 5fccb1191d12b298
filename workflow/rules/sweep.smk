# Stage 2: one-step maps R_alpha and D_alpha of every mesh vertex. The angle grid
# is split into sweep.chunks contiguous ranges, one job each (so -jN keeps N cores
# busy and a cluster runs them side by side); the chunks are merged into maps.nc.


rule sweep_chunk:
    input:
        mesh=f"{RESULTS}/E{{energy}}/mesh.nc",
    output:
        f"{RESULTS}/E{{energy}}/chunks/maps_{{chunk}}.nc",
    log:
        f"{RESULTS}/E{{energy}}/logs/sweep_{{chunk}}.log",
    params:
        model=model_params,
        tolerances=tolerance_params,
        grid=chunk_params,
    threads: config["sweep"]["threads"]
    resources:
        mem_mb=sweep_mem_mb,
        runtime=sweep_runtime,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/sweep_chunk.py"


rule merge_maps:
    input:
        chunks=expand(f"{RESULTS}/E{{{{energy}}}}/chunks/maps_{{chunk}}.nc", chunk=CHUNKS),
    output:
        f"{RESULTS}/E{{energy}}/maps.nc",
    log:
        f"{RESULTS}/E{{energy}}/logs/merge_maps.log",
    params:
        grid=alpha_params,
    threads: 1
    resources:
        mem_mb=merge_mem_mb,
        runtime=lambda wildcards, attempt: 30 * attempt,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/merge_maps.py"
