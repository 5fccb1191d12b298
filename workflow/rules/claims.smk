# Stage 5: the paper's quantitative statements checked against the data
# (slipgait.analyses.claims.evaluate_claims).


rule claims:
    input:
        maps=energy_path(MAPS),
        regions=energy_path(REGIONS),
        # the area weights of the fractions of the disk and the triangles of the plateau
        mesh=energy_path(MESH),
    output:
        energy_path(CLAIMS),
    log:
        energy_log("claims"),
    params:
        model=model_params,
        tolerances=tolerance_params,
    threads: 1
    resources:
        mem_mb=merge_mem_mb,
        runtime=lambda wildcards, attempt: 15 * attempt,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/claims.py"
