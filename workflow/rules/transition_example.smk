# Stage: the paper's 26-step gait-transition example (slipgait.analyses.transition_example), at the
# energy the book shows (config book_energy). It tabulates its own maps on a fine mesh at the
# few angles of the example and reads the regions of that energy only for the figure
# background. Sizes come from the optional config section transition_example (keyword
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
TRANSITION_TARGETS = [
    "transition_example.json",
    "figures/transition_sequence.png",
    "figures/transition_timeseries.png",
    "figures/transition.gif",
]


rule transition_example:
    input:
        regions=f"{RESULTS}/E{BOOK_ENERGY}/regions.nc",
        mesh=f"{RESULTS}/E{BOOK_ENERGY}/mesh.nc",
    output:
        json=f"{RESULTS}/E{BOOK_ENERGY}/transition_example.json",
        sequence=f"{RESULTS}/E{BOOK_ENERGY}/figures/transition_sequence.png",
        timeseries=f"{RESULTS}/E{BOOK_ENERGY}/figures/transition_timeseries.png",
        gif=f"{RESULTS}/E{BOOK_ENERGY}/figures/transition.gif",
    log:
        f"{RESULTS}/E{BOOK_ENERGY}/logs/transition_example.log",
    params:
        model={**config["params"], "energy": float(config["book_energy"])},
        tolerances=dict(config["tolerances"]),
        options=TRANSITION_OPTIONS,
    threads: 2
    resources:
        mem_mb=lambda wildcards, attempt: TRANSITION_MEM_MB * attempt,
        runtime=lambda wildcards, attempt: TRANSITION_MINUTES * attempt,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/transition_example.py"
