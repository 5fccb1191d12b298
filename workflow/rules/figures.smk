# Stage 4: the paper's region figures (slipgait.plots.regions.plot_regions).


rule region_figures:
    input:
        regions=pset_path(REGIONS),
        mesh=pset_path(MESH),
    output:
        [pset_path(figure_name(name)) for name in REGION_FIGURES],
    log:
        pset_log("region_figures"),
    benchmark:
        pset_benchmark("region_figures"),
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
