# Stage 6: the energy study (slipgait.analyses.energy_study). For every configured energy a summary
# of its regions (area fractions of the disk, plateau angles of attack, stable fixed points
# when the workflow computes them), then one dataset and the figures over all energies:
#   results_dir/E{energy}/energy_summary.nc   ->   results_dir/energy_study.nc
#                                                  results_dir/figures/energy_study*.png
# With one configured energy the study has one point per curve; config/energies.yaml gives
# the full study.

import re

from slipgait.analyses.energy_study import (
    ENERGY_STUDY,
    ENERGY_STUDY_FIGURES,
    ENERGY_SUMMARY,
    FIXED_POINTS,
)


rule energy_summary:
    input:
        regions=f"{RESULTS}/E{{energy}}/regions.nc",
        mesh=f"{RESULTS}/E{{energy}}/mesh.nc",
        maps=f"{RESULTS}/E{{energy}}/maps.nc",
        # the energy's fixed points if some rule of the workflow writes E{energy}/fixed_points.nc
        # (an empty list otherwise); evaluated once all rules are defined
        fixed_points=lambda wildcards: [
            f"{RESULTS}/E{wildcards.energy}/{FIXED_POINTS}"
            for rule in workflow.rules
            for pattern in rule.output
            if re.sub(r"\{energy[^}]*\}", "{energy}", str(pattern))
            == f"{RESULTS}/E{{energy}}/{FIXED_POINTS}"
        ][:1],
    output:
        f"{RESULTS}/E{{energy}}/{ENERGY_SUMMARY}",
    log:
        f"{RESULTS}/E{{energy}}/logs/energy_summary.log",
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
        summaries=expand(f"{RESULTS}/E{{energy}}/{ENERGY_SUMMARY}", energy=ENERGIES),
    output:
        study=f"{RESULTS}/{ENERGY_STUDY}",
        figures=expand(f"{RESULTS}/figures/{{name}}", name=ENERGY_STUDY_FIGURES),
    log:
        f"{RESULTS}/logs/energy_study.log",
    threads: 1
    resources:
        mem_mb=lambda wildcards, attempt: 1000 * attempt,
        runtime=lambda wildcards, attempt: 10 * attempt,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/energy_study.py"
