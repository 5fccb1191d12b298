# Shared helpers of the slipgait workflow: config validation, paths, per-job
# parameters and resource estimates. Everything here runs when the workflow is
# parsed, i.e. before any job, so a bad config value stops the run at once.

import base64
import math
import os
import sys
from pathlib import Path

import jsonschema
import yaml
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

from slipgait.data.datasets import alpha_grid, chunk_bounds
from slipgait.data.integrity import check_results
from slipgait.data.paths import (
    CHUNK_PATTERN,
    CHUNK_TEMPLATE,
    CHUNKS_DIR,
    CLAIMS,
    ENERGY_SUMMARY,
    FIXED_POINTS,
    FIXED_POINTS_FIGURE,
    MAPS,
    MESH,
    PARAM_SET_PATTERN,
    REGION_FIGURES,
    REGIONS,
    STUDY_PARAMS,
    TRANSITION_EXAMPLE,
    TRANSITION_FIGURES,
    benchmark_name,
    chunk_label,
    energy_tag,
    figure_name,
    format_param_set,
    log_name,
    param_set_pattern,
    parse_param_set,
    study_figures,
    study_name,
)
from slipgait.params import Params, Tolerances


def _config_error(key, message):
    return WorkflowError(f"Invalid config value {key}: {message}")


def _schema_error(err):
    """One readable line naming the key of a jsonschema ValidationError."""
    key = ".".join(str(part) for part in err.absolute_path) or "(top level)"
    if err.validator == "additionalProperties":
        return WorkflowError(f"Invalid config key under {key}: {err.message}")
    if err.validator == "required":
        return WorkflowError(f"Missing config key under {key}: {err.message}")
    hint = ""
    if err.validator == "type" and isinstance(err.instance, str):
        hint = " (YAML reads a number like 1e-10 as text: write 1.0e-10)"
    return WorkflowError(f"Invalid config value {key} = {err.instance!r}: {err.message}{hint}")


def _validate_config(config):
    study = config.get("study")
    if isinstance(study, dict) and "energy" in study:
        # the schema would only say "additional property": say where the energies go
        raise WorkflowError(
            "Invalid config key study.energy: the energies of a study are the key energies "
            "(study takes k, m, r0, g)"
        )
    try:
        validate(config, "../schemas/config.schema.yaml")
    except WorkflowError as err:
        # snakemake raises its WorkflowError while handling jsonschema's ValidationError
        cause = err.__cause__ or err.__context__
        if not isinstance(cause, jsonschema.ValidationError):
            raise
        raise _schema_error(cause) from None
    # checks across keys, which the schema cannot express
    try:
        tolerances = Tolerances(**config["tolerances"])
    except ValueError as err:
        raise _config_error("tolerances", str(err)) from None
    axes, psets = _parameter_sets(config)
    alpha = config["alpha"]
    try:
        alpha_grid(alpha["min"], alpha["max"], alpha["count"])
    except ValueError as err:
        raise _config_error("alpha", str(err)) from None
    try:
        chunk_bounds(alpha["count"], config["sweep"]["chunks"])
    except ValueError as err:
        raise _config_error("sweep.chunks", str(err)) from None
    return axes, psets, tolerances


def _study_axes(config):
    """The study's axes: the energy unless a `study` holds it at one value, then `study`'s."""
    study = config.get("study") or {}
    swept = [name for name in STUDY_PARAMS[1:] if name in study]
    energy = ["energy"] if not study or len(config["energies"]) > 1 else []
    axes = tuple(energy + swept)
    if len(axes) > 2:
        raise _config_error(
            "study",
            f"a study grids at most two parameters, here {', '.join(axes)} (energies has "
            f"{len(config['energies'])} values): give energies one value or study one key",
        )
    return axes


def _parameter_sets(config):
    """The study's axes and its parameter sets {folder name: Params keywords}, all checked.

    The sets are the grid of `energies` and the values of `study`; every parameter not in
    the study is at `params`. Each must be a valid slipgait.Params (a disk at that energy).
    """
    study = config.get("study") or {}
    axes = _study_axes(config)
    key = "study" if study else "energies"
    grid = [{"energy": float(e)} for e in config["energies"]]
    for name in STUDY_PARAMS[1:]:
        if name in study:
            grid = [{**point, name: float(v)} for point in grid for v in study[name]]
    psets = {}
    for point in grid:
        values = {**config["params"], **point}
        where = ", ".join(f"{name} = {value:g}" for name, value in point.items())
        try:
            tag = format_param_set(point, config["params"])
        except ValueError as err:
            raise _config_error(key, f"parameter set {where}: {err}") from None
        try:
            Params(**values)
        except ValueError as err:
            raise _config_error(key, f"parameter set {tag} ({where}): {err}") from None
        if tag in psets:
            raise _config_error(key, f"two parameter sets name the same folder {tag}")
        psets[tag] = values
    book = energy_tag(config["book_energy"])
    if book not in psets:
        raise _config_error(
            "book_energy",
            f"{config['book_energy']!r} J at params (folder {book}) is not one of the "
            f"parameter sets {', '.join(psets)} (energies {config['energies']})",
        )
    return axes, psets


def _canonical(value, schema):
    """``value`` with the mappings' keys in the schema's order and numbers as the schema types.

    Snakemake compares a job's ``params:`` by their text (repr); a dict's text follows its
    key order and ``80`` is not ``80.0``. Canonical values make the same settings, in any
    order or spelling, the same params, so that they never trigger a rerun.
    """
    schema = schema or {}
    kind = schema.get("type")
    if isinstance(value, dict):
        props = schema.get("properties", {})
        order = {key: i for i, key in enumerate(props)}
        keys = sorted(value, key=lambda key: (order.get(key, len(order)), str(key)))
        return {key: _canonical(value[key], props.get(key)) for key in keys}
    if isinstance(value, list):
        return [_canonical(item, schema.get("items")) for item in value]
    if kind == "number" and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    return value


def _canonicalise(config):
    schema = yaml.safe_load(Path(workflow.basedir, "schemas", "config.schema.yaml").read_text())
    canonical = _canonical(dict(config), schema)
    config.clear()
    config.update(canonical)


def _check_results_dir(results):
    """A one-line error if the results folder cannot be a folder this run writes into."""
    path = Path(results)
    for folder in (path, *path.parents):
        if not (folder.exists() or folder.is_symlink()):
            continue
        if not folder.is_dir():
            what = "is" if folder == path else f"lies in {str(folder)!r}, which is"
            raise _config_error("results_dir", f"{results!r} {what} a file, not a folder")
        if not os.access(folder, os.W_OK | os.X_OK):
            raise _config_error("results_dir", f"{str(folder)!r} is not writable")
        return


def _incomplete_outputs():
    """Outputs Snakemake has marked incomplete (left to --rerun-incomplete, not judged here)."""
    folder = Path(".snakemake", "incomplete")
    names = []
    for marker in folder.rglob("*") if folder.is_dir() else ():
        parts = marker.relative_to(folder).parts
        if not marker.is_file() or parts[-1] == "migration_underway":
            continue
        try:
            names.append(base64.urlsafe_b64decode("".join(p.lstrip("@") for p in parts)).decode())
        except ValueError:
            continue
    return names


def _check_existing_results(results):
    """Remove the damaged results before the DAG is built, one line each.

    A damaged file (truncated, or not the bytes its checksum file records; see
    slipgait.data.integrity) is removed, so Snakemake plans the jobs that rebuild it and
    what depends on it as soon as a target needs it (a final output always; a sweep chunk
    when maps.nc must be merged again), and no job ever reads it. Valid files are never
    touched, valid outputs downstream of a damaged intermediate file are kept. This runs
    at every parse of the workflow by the main snakemake process (--dry-run included,
    which then shows the rebuild), not in the jobs of a cluster run.
    """
    for path, reason, removed in check_results(results, skip=_incomplete_outputs()):
        if removed:
            action = "removed it: `snakemake -j2` rebuilds it where an output needs it"
        else:
            action = "not written by this workflow: delete or move it"
        print(f"slipgait: damaged result {path} ({reason}); {action}", file=sys.stderr)


STUDY_AXES, PARAM_SETS, TOLERANCES = _validate_config(config)
_canonicalise(config)
# the checkout holding this workflow; envs/slipgait.post-deploy.sh installs it (--sdm conda)
os.environ.setdefault("SLIPGAIT_SOURCE", str(Path(workflow.basedir).resolve().parent))
RESULTS = config["results_dir"].rstrip("/")
_check_results_dir(RESULTS)
if getattr(workflow, "is_main_process", True):  # not in the jobs of a cluster run
    _check_existing_results(RESULTS)
N_CHUNKS = config["sweep"]["chunks"]
CHUNKS = [chunk_label(i) for i in range(N_CHUNKS)]
# the folder of the energy the book shows (at params), relative to the results folder (E820)
BOOK_ENERGY_TAG = energy_tag(config["book_energy"])
# the study's dataset and figures in the results folder (energy_study.nc, k_study.nc, ...)
STUDY = study_name(STUDY_AXES)
STUDY_FIGURES = study_figures(STUDY_AXES)


wildcard_constraints:
    pset=PARAM_SET_PATTERN,
    chunk=CHUNK_PATTERN,


# Paths: every file name comes from slipgait.data.paths, so that the rules, the scripts and
# the book agree on the layout of the results folder.


def pset_path(name, pset="{pset}"):
    """Pattern of the result ``name`` of one parameter set (slipgait.data.paths).

    ``pset`` is the wildcard unless given: a set's folder name (E820, E820_k12000), or the
    escaped wildcard inside ``expand``.
    """
    return param_set_pattern(RESULTS, name, pset)


def pset_chunks(pset="{pset}"):
    """The sweep chunks of one parameter set (the wildcard unless ``pset`` names a set).

    The analyses read the chunks themselves (slipgait.data.datasets.read_chunks), so they
    do not wait for maps.nc: the merge, which only the book and the users read, runs
    whenever a core is free.
    """
    escaped = "{{pset}}" if pset == "{pset}" else pset
    return expand(pset_path(f"{CHUNKS_DIR}/{CHUNK_TEMPLATE}", pset=escaped), chunk=CHUNKS)


def pset_log(job, pset="{pset}"):
    """Log file of a job of one parameter set (slipgait.data.paths.log_name in its folder)."""
    return pset_path(log_name(job), pset)


def pset_benchmark(job, pset="{pset}"):
    """Snakemake benchmark file of a job of one parameter set (wall time, CPU time, memory)."""
    return pset_path(benchmark_name(job), pset)


def results_path(name):
    """Path of a result in the results folder itself (results combining every set)."""
    return f"{RESULTS}/{name}"


def final_targets(per_set, global_targets):
    """Every final output: each per-set name for every parameter set, then the global ones."""
    targets = [pset_path(name, pset) for pset in PARAM_SETS for name in per_set]
    return targets + [results_path(name) for name in global_targets]


# The params of the rules: built from the canonical config (_canonicalise), so their
# text, which Snakemake compares to decide on reruns, does not depend on the key order.


def model_params(wildcards):
    """Keyword arguments of slipgait.Params for the job's parameter set (its folder name)."""
    # params' key order, then the energy: the text an energy-only study always had
    values = parse_param_set(wildcards.pset, config["params"])
    return {**{name: values[name] for name in config["params"]}, "energy": values["energy"]}


def tolerance_params(wildcards):
    """Keyword arguments of slipgait.Tolerances (as validated, canonical order)."""
    return dict(config["tolerances"])


def chunk_params(wildcards):
    """Angle grid and the chunk of it one sweep job computes."""
    return {
        "alpha_min": config["alpha"]["min"],
        "alpha_max": config["alpha"]["max"],
        "count": config["alpha"]["count"],
        "chunk": int(wildcards.chunk),
        "n_chunks": N_CHUNKS,
    }


def alpha_params(wildcards):
    """The whole angle grid (the merged maps must cover it exactly)."""
    return {
        "alpha_min": config["alpha"]["min"],
        "alpha_max": config["alpha"]["max"],
        "count": config["alpha"]["count"],
    }


# Resource estimates. Sizes: one (alpha, point) entry of a maps dataset takes
# about 80 bytes; the measured cost of one step is a few microseconds per core.
_ENTRY_BYTES = 80
_STEP_SECONDS = 2e-5


def _entries(per_chunk=False):
    n_alpha = config["alpha"]["count"]
    if per_chunk:
        n_alpha = max(b - a for a, b in chunk_bounds(n_alpha, N_CHUNKS))
    return config["mesh"]["n_vertices"] * n_alpha


def _mem_mb(entries, copies, attempt):
    return int(math.ceil((500 + copies * entries * _ENTRY_BYTES / 1e6) * attempt))


def _minutes(seconds, attempt):
    return int(math.ceil((5 + seconds / 60.0) * attempt))


def sweep_mem_mb(wildcards, attempt):
    return _mem_mb(_entries(per_chunk=True), 4, attempt)


def sweep_runtime(wildcards, threads, attempt):
    steps = 2 * _entries(per_chunk=True)
    return _minutes(10 * steps * _STEP_SECONDS / threads, attempt)


def merge_mem_mb(wildcards, attempt):
    return _mem_mb(_entries(), 3, attempt)


def regions_mem_mb(wildcards, attempt):
    return _mem_mb(_entries(), 6, attempt)


def regions_runtime(wildcards, threads, attempt):
    # direct multi-step simulation: up to max_steps steps per point, angle and gait
    steps = 3 * _entries() * config["regions"]["max_steps"]
    return _minutes(steps * _STEP_SECONDS / threads, attempt)


def figures_mem_mb(wildcards, attempt):
    return _mem_mb(config["mesh"]["n_vertices"] * 64, 2, attempt)


# points of the diameter vy = 0 scanned for roots at every angle (slipgait.analyses.fixed_points)
FIXED_POINTS_N_GRID = 1001


def fixed_points_runtime(wildcards, threads, attempt):
    # three gaits, one step per (angle, diameter point), plus root refinement and Jacobians
    steps = 3 * config["alpha"]["count"] * FIXED_POINTS_N_GRID * 1.5
    return _minutes(steps * _STEP_SECONDS / threads, attempt)


# the atlas (rules/atlas.smk), when the config has an `atlas` section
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
