# Stage 5: the paper's quantitative statements checked against the data
# (slipgait.analyses.claims.evaluate_claims).


rule claims:
    input:
        maps=f"{RESULTS}/E{{energy}}/maps.nc",
        regions=f"{RESULTS}/E{{energy}}/regions.nc",
    output:
        f"{RESULTS}/E{{energy}}/claims.json",
    log:
        f"{RESULTS}/E{{energy}}/logs/claims.log",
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
