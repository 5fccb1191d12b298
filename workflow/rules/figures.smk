# Stage 4: the paper's region figures (slipgait.plots.regions.plot_regions).


rule region_figures:
    input:
        regions=f"{RESULTS}/E{{energy}}/regions.nc",
        mesh=f"{RESULTS}/E{{energy}}/mesh.nc",
    output:
        expand(f"{RESULTS}/E{{{{energy}}}}/figures/{{name}}", name=REGION_FIGURES),
    log:
        f"{RESULTS}/E{{energy}}/logs/region_figures.log",
    params:
        model=model_params,
    threads: 1
    resources:
        mem_mb=figures_mem_mb,
        runtime=lambda wildcards, attempt: 15 * attempt,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/region_figures.py"
