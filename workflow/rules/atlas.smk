# Stage: the atlas of self-stable gaits (slipgait.analyses.atlas), only when the config has
# an `atlas` section (config/atlas.yaml): the fixed-point continuation of R, W and GR over
# (alpha, k) at one energy and over (alpha, E) at one leg stiffness, and its stability
# diagrams. Independent of the sweep (direct simulation, no mesh).
#   results_dir/atlas.nc, results_dir/figures/atlas.png
# ATLAS_TARGETS (empty without the section) joins GLOBAL_TARGETS in the Snakefile.

from slipgait.data.paths import ATLAS, ATLAS_FIGURE


def _validate_atlas(atlas):
    """Checks across keys, which the schema cannot express (a disk at every parameter set)."""
    try:
        alpha_grid(atlas["alpha"]["min"], atlas["alpha"]["max"], atlas["alpha"]["count"])
    except ValueError as err:
        raise _config_error("atlas.alpha", str(err)) from None
    planes = (
        ("k_plane", "k", atlas["k_plane"]["k"], {"energy": atlas["k_plane"]["energy"]}),
        ("energy_plane", "energy", atlas["energy_plane"]["energy"], {"k": atlas["energy_plane"]["k"]}),
    )
    for key, axis, grid, held in planes:
        if grid["count"] > 1 and not grid["max"] > grid["min"]:
            raise _config_error(f"atlas.{key}.{axis}", "max must exceed min when count > 1")
        for value in (grid["min"], grid["max"]):
            try:
                Params(**{**config["params"], **held, axis: value})
            except ValueError as err:
                raise _config_error(f"atlas.{key}", str(err)) from None


def atlas_runtime(wildcards, threads, attempt):
    # three gaits, one step per (row, angle, diameter point), plus roots and Jacobians
    atlas = config["atlas"]
    rows = atlas["k_plane"]["k"]["count"] + atlas["energy_plane"]["energy"]["count"]
    steps = 3 * rows * atlas["alpha"]["count"] * atlas.get("n_grid", 401) * 1.5
    return _minutes(steps * _STEP_SECONDS / threads, attempt)


ATLAS_TARGETS = []
if config.get("atlas"):
    _validate_atlas(config["atlas"])
    ATLAS_TARGETS = [ATLAS, figure_name(ATLAS_FIGURE)]

    rule atlas:
        output:
            dataset=results_path(ATLAS),
            figure=results_path(figure_name(ATLAS_FIGURE)),
        log:
            results_path(log_name("atlas")),
        params:
            model=dict(config["params"]),
            tolerances=dict(config["tolerances"]),
            atlas=dict(config["atlas"]),
        threads: config["atlas"].get("threads", 2)
        resources:
            mem_mb=lambda wildcards, attempt: 1000 * attempt,
            runtime=atlas_runtime,
        conda:
            "../envs/slipgait.yaml"
        script:
            "../scripts/atlas.py"
