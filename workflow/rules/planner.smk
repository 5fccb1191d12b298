# Stage: the gait-transition planner on the paper's four transitions R -> GR, GR -> W,
# W -> GR and W -> R (slipgait.analyses.planner.example), at the energy the book shows
# (config book_energy): each started on a fixed point of the start gait, planned by direct
# simulation and executed with angle noise and feedback re-planning (10 trials each). It
# finds its own fixed points and tabulates nothing, so it needs no other result and runs
# beside the sweep; the book's planner chapter reads it. About 25 s on one core.
#   results_dir/E{book_energy}/planner.json

from slipgait.data.paths import PLANNER

PLANNER_TARGETS = [PLANNER]


rule planner:
    # no input: the planner finds its own fixed points and simulates every step directly
    output:
        json=pset_path(PLANNER, BOOK_ENERGY_TAG),
    log:
        pset_log("planner", BOOK_ENERGY_TAG),
    benchmark:
        pset_benchmark("planner", BOOK_ENERGY_TAG),
    params:
        model={**config["params"], "energy": float(config["book_energy"])},
        tolerances=dict(config["tolerances"]),
    # one core: the beam search and the Monte Carlo are serial; the default priority lets the
    # path to the regions go first, this short job fills a core it leaves idle
    threads: 1
    resources:
        mem_mb=lambda wildcards, attempt: 1000 * attempt,
        runtime=lambda wildcards, attempt: 10 * attempt,
    conda:
        "../envs/slipgait.yaml"
    script:
        "../scripts/planner.py"
