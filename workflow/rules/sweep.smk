# Stage 2: one-step maps R_alpha and D_alpha of every mesh vertex. The angle grid
# is split into sweep.chunks interleaved parts (chunk i of n: every n-th angle from the i-th,
# so that the chunks cost about the same), one job each (so -jN keeps N cores busy and a
# cluster runs them side by side); the chunks are merged into maps.nc.


rule sweep_chunk:
    input:
        mesh=pset_path(MESH),
    output:
        pset_path(f"{CHUNKS_DIR}/{CHUNK_TEMPLATE}"),
    log:
        pset_log("sweep_{chunk}"),
    benchmark:
        pset_benchmark("sweep_{chunk}"),
    params:
        model=model_params,
        tolerances=tolerance_params,
        grid=chunk_params,
    # the path to the regions, which most results wait for, goes first
    priority: 10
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
        chunks=pset_chunks(),
    output:
        pset_path(MAPS),
    log:
        pset_log("merge_maps"),
    benchmark:
        pset_benchmark("merge_maps"),
    params:
        grid=alpha_params,
    # no analysis waits for maps.nc (they read the chunks): it fills a free core
    threads: 1
    resources:
        mem_mb=merge_mem_mb,
        runtime=lambda wildcards, attempt: 30 * attempt,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/merge_maps.py"
