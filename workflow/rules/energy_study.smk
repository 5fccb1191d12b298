# Stage 6: the parameter study (slipgait.analyses.energy_study). For every parameter set a
# summary of its regions (area fractions of the disk, plateau angles of attack, stable fixed
# points when the workflow computes them), then one dataset over the study's axes and its
# figures:
#   results_dir/{pset}/energy_summary.nc   ->   results_dir/{axes}_study.nc
#                                               results_dir/figures/{axes}_study*.png
# An energy study (no `study` key) writes energy_study.nc and figures/energy_study*.png; a
# study over k at one energy k_study.nc, over energies and k energy_k_study.nc
# (slipgait.data.paths.study_name). With one configured energy the energy study has one
# point per curve; config/energies.yaml gives the full energy study, config/stiffness.yaml a
# study over k.

import re

# file names: ENERGY_SUMMARY, FIXED_POINTS from slipgait.data.paths (imported in
# common.smk); STUDY and STUDY_FIGURES of this config from common.smk


rule energy_summary:
    input:
        regions=pset_path(REGIONS),
        mesh=pset_path(MESH),
        chunks=pset_chunks(),
        # the set's fixed points if some rule of the workflow writes {pset}/fixed_points.nc
        # (an empty list otherwise); evaluated once all rules are defined
        fixed_points=lambda wildcards: [
            pset_path(FIXED_POINTS, wildcards.pset)
            for rule in workflow.rules
            for pattern in rule.output
            if re.sub(r"\{pset[^}]*\}", "{pset}", str(pattern)) == pset_path(FIXED_POINTS)
        ][:1],
    output:
        pset_path(ENERGY_SUMMARY),
    log:
        pset_log("energy_summary"),
    benchmark:
        pset_benchmark("energy_summary"),
    params:
        model=model_params,
        tolerances=tolerance_params,
        max_steps=config["regions"]["max_steps"],
    # constant-angle simulations like the regions stage, on its plateau points only
    threads: config["regions"]["threads"]
    resources:
        mem_mb=merge_mem_mb,
        runtime=regions_runtime,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/energy_study.py"


rule energy_study:
    input:
        summaries=[pset_path(ENERGY_SUMMARY, pset) for pset in PARAM_SETS],
    output:
        study=results_path(STUDY),
        figures=[results_path(figure_name(name)) for name in STUDY_FIGURES],
    log:
        # one log per study (logs/energy_study.log, logs/k_study.log): studies share a folder
        results_path(log_name(Path(STUDY).stem)),
    benchmark:
        results_path(benchmark_name(Path(STUDY).stem)),
    params:
        # the axes the summaries are joined along (their other parameters must agree)
        axes=list(STUDY_AXES),
    threads: 1
    resources:
        mem_mb=lambda wildcards, attempt: 1000 * attempt,
        runtime=lambda wildcards, attempt: 10 * attempt,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/energy_study.py"
