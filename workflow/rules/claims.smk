# Stage 5: the paper's quantitative statements checked against the data
# (slipgait.analyses.claims.evaluate_claims): three-state verdicts with their reasons.
from slipgait.data.paths import ORBITS


rule claims:
    input:
        maps=energy_path(MAPS),
        regions=energy_path(REGIONS),
        # the area weights of the fractions of the disk and the triangles of the plateau
        mesh=energy_path(MESH),
        # the running basin's explanation rests on the fixed points: the continuation of
        # the symmetric ones and the 2-D orbit search (rules fixed_points and orbits)
        fixed_points=energy_path(FIXED_POINTS),
        orbits=energy_path(ORBITS),
    output:
        energy_path(CLAIMS),
    log:
        energy_log("claims"),
    benchmark:
        energy_benchmark("claims"),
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
