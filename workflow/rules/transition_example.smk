# Stage: the paper's 26-step gait-transition example (slipgait.analyses.transition_example), at the
# energy the book shows (config book_energy). It tabulates its own maps on a fine mesh at the
# few angles of the example, so it needs no other result and runs beside the sweep; the
# figures (rule transition_figures) read the regions of that energy for their background,
# the animation (rule transition_animation) only the example. Sizes come from the optional config section transition_example (keyword
# arguments of slipgait.analyses.transition_example.analyse: n_vertices, check_vertices, n_initial,
# levels, pool_initial, beam_width, field_vertices); the defaults take about 1.5 min on 2 cores.
#   results_dir/E{book_energy}/transition_example.json
#   results_dir/E{book_energy}/figures/transition_sequence.png, transition_timeseries.png,
#   transition.gif

TRANSITION_OPTIONS = dict(config.get("transition_example", {}))
TRANSITION_VERTICES = int(TRANSITION_OPTIONS.get("n_vertices", 300_000))
# 14 angles x 2 map families x ~80 bytes per entry, a few copies; ~1e5 maps/s per core
TRANSITION_MEM_MB = int(1000 + TRANSITION_VERTICES * 14 * 2 * 80 * 3 / 1e6)
TRANSITION_MINUTES = int(10 + TRANSITION_VERTICES * 28 / 1e5 / 60)
TRANSITION_TARGETS = [TRANSITION_EXAMPLE, *(figure_name(name) for name in TRANSITION_FIGURES)]


rule transition_example:
    # no input: the example tabulates its own maps, so it can run beside the sweep
    output:
        json=pset_path(TRANSITION_EXAMPLE, BOOK_ENERGY_TAG),
    log:
        pset_log("transition_example", BOOK_ENERGY_TAG),
    benchmark:
        pset_benchmark("transition_example", BOOK_ENERGY_TAG),
    params:
        model={**config["params"], "energy": float(config["book_energy"])},
        tolerances=dict(config["tolerances"]),
        options=TRANSITION_OPTIONS,
    # one core: its search is mostly serial (its CPU time about equals its wall time with two
    # threads), and a long job without inputs is best started first, beside the sweep
    threads: 1
    priority: 50
    resources:
        mem_mb=lambda wildcards, attempt: TRANSITION_MEM_MB * attempt,
        runtime=lambda wildcards, attempt: TRANSITION_MINUTES * attempt,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/transition_example.py"


rule transition_figures:
    input:
        json=pset_path(TRANSITION_EXAMPLE, BOOK_ENERGY_TAG),
        regions=pset_path(REGIONS, BOOK_ENERGY_TAG),
        mesh=pset_path(MESH, BOOK_ENERGY_TAG),
    output:
        # the names of TRANSITION_FIGURES, in their order
        sequence=pset_path(figure_name(TRANSITION_FIGURES[0]), BOOK_ENERGY_TAG),
        timeseries=pset_path(figure_name(TRANSITION_FIGURES[1]), BOOK_ENERGY_TAG),
    log:
        pset_log("transition_figures", BOOK_ENERGY_TAG),
    benchmark:
        pset_benchmark("transition_figures", BOOK_ENERGY_TAG),
    params:
        model={**config["params"], "energy": float(config["book_energy"])},
        tolerances=dict(config["tolerances"]),
    threads: 1
    resources:
        mem_mb=figures_mem_mb,
        runtime=lambda wildcards, attempt: 10 * attempt,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/transition_figures.py"


rule transition_animation:
    input:
        json=pset_path(TRANSITION_EXAMPLE, BOOK_ENERGY_TAG),
    output:
        gif=pset_path(figure_name(TRANSITION_FIGURES[2]), BOOK_ENERGY_TAG),
    log:
        pset_log("transition_animation", BOOK_ENERGY_TAG),
    benchmark:
        pset_benchmark("transition_animation", BOOK_ENERGY_TAG),
    params:
        model={**config["params"], "energy": float(config["book_energy"])},
        tolerances=dict(config["tolerances"]),
    threads: 1
    resources:
        mem_mb=lambda wildcards, attempt: 1500 * attempt,
        runtime=lambda wildcards, attempt: 10 * attempt,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/transition_animation.py"
