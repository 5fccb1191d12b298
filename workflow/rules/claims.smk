# Stage 5: the paper's quantitative statements checked against the data
# (slipgait.analyses.claims.evaluate_claims): three-state verdicts with their reasons.
from slipgait.data.paths import ORBITS


rule claims:
    input:
        chunks=pset_chunks(),
        regions=pset_path(REGIONS),
        # the area weights of the fractions of the disk and the triangles of the plateau
        mesh=pset_path(MESH),
        # the running basin's explanation rests on the fixed points: the continuation of
        # the symmetric ones and the 2-D orbit search (rules fixed_points and orbits)
        fixed_points=pset_path(FIXED_POINTS),
        orbits=pset_path(ORBITS),
    output:
        pset_path(CLAIMS),
    log:
        pset_log("claims"),
    benchmark:
        pset_benchmark("claims"),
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
