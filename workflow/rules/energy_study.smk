# Stage 6: the energy study (slipgait.analyses.energy_study). For every configured energy a summary
# of its regions (area fractions of the disk, plateau angles of attack, stable fixed points
# when the workflow computes them), then one dataset and the figures over all energies:
#   results_dir/E{energy}/energy_summary.nc   ->   results_dir/energy_study.nc
#                                                  results_dir/figures/energy_study*.png
# With one configured energy the study has one point per curve; config/energies.yaml gives
# the full study.

import re

# file names: ENERGY_STUDY, ENERGY_STUDY_FIGURES, ENERGY_SUMMARY, FIXED_POINTS from
# slipgait.data.paths (imported in common.smk)


rule energy_summary:
    input:
        regions=energy_path(REGIONS),
        mesh=energy_path(MESH),
        maps=energy_path(MAPS),
        # the energy's fixed points if some rule of the workflow writes E{energy}/fixed_points.nc
        # (an empty list otherwise); evaluated once all rules are defined
        fixed_points=lambda wildcards: [
            energy_path(FIXED_POINTS, wildcards.energy)
            for rule in workflow.rules
            for pattern in rule.output
            if re.sub(r"\{energy[^}]*\}", "{energy}", str(pattern)) == energy_path(FIXED_POINTS)
        ][:1],
    output:
        energy_path(ENERGY_SUMMARY),
    log:
        energy_log("energy_summary"),
    benchmark:
        energy_benchmark("energy_summary"),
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
        summaries=[energy_path(ENERGY_SUMMARY, energy) for energy in ENERGIES],
    output:
        study=results_path(ENERGY_STUDY),
        figures=[results_path(figure_name(name)) for name in ENERGY_STUDY_FIGURES],
    log:
        results_path(log_name("energy_study")),
    benchmark:
        results_path(benchmark_name("energy_study")),
    threads: 1
    resources:
        mem_mb=lambda wildcards, attempt: 1000 * attempt,
        runtime=lambda wildcards, attempt: 10 * attempt,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/energy_study.py"
