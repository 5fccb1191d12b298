"""Layout of the results folder: one folder per parameter set (``E820``, ``E820_k12000``).

Every file name the workflow writes and the notebooks read is defined here, so
that the Snakemake rules (which import this module), the scripts and the book
agree on where things are::

    {results_dir}/E820/mesh.nc
    {results_dir}/E820/chunks/maps_000.nc ...
    {results_dir}/E820/maps.nc
    {results_dir}/E820/regions.nc
    {results_dir}/E820/figures/finite_stability.png ...
    {results_dir}/E820/claims.json
    {results_dir}/E820/claim_variants.json (the book energy only)
    {results_dir}/E820/fixed_points.nc, figures/fixed_points.png
    {results_dir}/E820/energy_summary.nc
    {results_dir}/E820/transition_example.json, figures/transition_*.png, transition.gif
    {results_dir}/E820/planner.json (the book energy only)
    {results_dir}/E820/logs/*.log
    {results_dir}/energy_study.nc, figures/energy_study*.png, logs/*.log
    {results_dir}/E820_k12000/... (a parameter set with k other than the config's params)
    {results_dir}/k_study.nc, figures/k_study*.png (a study over k; energy_k_study.nc ...)
    {results_dir}/atlas.nc, figures/atlas.png (config/atlas.yaml)

Energies are written without a trailing ``.0`` (820 J -> ``E820``, 820.5 J ->
``E820.5``) and the text always reads back to the same float.

A parameter set (:func:`format_param_set`, :func:`parse_param_set`) is named by its energy
and, after ``_``, every other parameter of :data:`STUDY_PARAMS` that differs from the
reference values (the config's ``params``), as the parameter's name followed by its value:
``E820`` (all at the reference), ``E820_k12000``, ``E820_m70_k12000``, ``E820_r00.9`` (r0 =
0.9 m). An energy-only study therefore keeps the ``E{energy}`` folders.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping, Sequence
from pathlib import Path

__all__ = [
    "CHUNKS_DIR",
    "CHUNK_PATTERN",
    "CHUNK_TEMPLATE",
    "CLAIMS",
    "CLAIM_VARIANTS",
    "ORBITS",
    "ENERGY_PATTERN",
    "ENERGY_PREFIX",
    "ATLAS",
    "ATLAS_FIGURE",
    "ENERGY_STUDY",
    "ENERGY_STUDY_FIGURES",
    "ENERGY_SUMMARY",
    "PARAM_SET_PATTERN",
    "STUDY_PARAMS",
    "STUDY_SUFFIX",
    "VALUE_PATTERN",
    "FIGURES_DIR",
    "FIXED_POINTS",
    "FIXED_POINTS_FIGURE",
    "LOGS_DIR",
    "MAPS",
    "MESH",
    "PAPER_ENERGY",
    "PLANNER",
    "REGIONS",
    "REGION_FIGURES",
    "TRANSITION_EXAMPLE",
    "TRANSITION_FIGURES",
    "chunk_label",
    "chunk_name",
    "energy_dir",
    "energy_tag",
    "figure_name",
    "format_energy",
    "format_param_set",
    "format_value",
    "log_name",
    "param_set_dir",
    "param_set_pattern",
    "parse_energy_tag",
    "parse_param_set",
    "parse_study_name",
    "study_figures",
    "study_files",
    "study_name",
    "result_path",
    "results_root",
    "book_energy",
    "RESULTS_ENV",
    "BOOK_ENERGY_ENV",
]

#: Environment variable naming the results folder (the book build sets it).
RESULTS_ENV = "SLIPGAIT_RESULTS"
#: Environment variable naming the energy the book shows [J] (the book rule sets it).
BOOK_ENERGY_ENV = "SLIPGAIT_BOOK_ENERGY"
#: Energy of the paper [J], shown when nothing else says which.
PAPER_ENERGY = 820.0

#: File names inside one energy folder.
MESH = "mesh.nc"
MAPS = "maps.nc"
REGIONS = "regions.nc"
CLAIMS = "claims.json"
#: The claims under model, numerics and reading variants (slipgait.analyses.claims.variants).
CLAIM_VARIANTS = "claim_variants.json"
FIXED_POINTS = "fixed_points.nc"
#: The 2-D orbit search: fixed points and period-2 orbits, symmetric or not.
ORBITS = "orbits.json"
ENERGY_SUMMARY = "energy_summary.nc"
TRANSITION_EXAMPLE = "transition_example.json"
#: The planner on the paper's four transitions (slipgait.analyses.planner.example).
PLANNER = "planner.json"
CHUNKS_DIR = "chunks"
FIGURES_DIR = "figures"
LOGS_DIR = "logs"
#: Folder of the Snakemake ``benchmark:`` files of a folder of results (one TSV per job).
BENCHMARKS_DIR = "benchmarks"

#: File names directly in the results folder (results combining every energy).
#: The energy study (:func:`study_name` of other studies: ``k_study.nc`` ...).
ENERGY_STUDY = "energy_study.nc"
#: The atlas of self-stable gaits over (alpha, k) and (alpha, E) (slipgait.analyses.atlas).
ATLAS = "atlas.nc"
#: Its stability diagrams, in ``figures/`` of the results folder.
ATLAS_FIGURE = "atlas.png"

#: Prefix of an energy folder's name (``E820``).
ENERGY_PREFIX = "E"

#: File name of one sweep chunk inside :data:`CHUNKS_DIR`; ``{chunk}`` is :func:`chunk_label`.
CHUNK_TEMPLATE = "maps_{chunk}.nc"
#: Regular expression of a chunk label (:func:`chunk_label`).
CHUNK_PATTERN = r"[0-9]{3}"

#: The figures :func:`slipgait.plots.regions.plot_regions` writes into ``figures/``.
REGION_FIGURES = (
    "finite_stability.png",
    "viability.png",
    "one_step_to_stable.png",
    "transitions.png",
)

#: The figure of the fixed points of one energy, in ``figures/``.
FIXED_POINTS_FIGURE = "fixed_points.png"

#: The figures of the transition example, in ``figures/`` of the book's energy.
TRANSITION_FIGURES = (
    "transition_sequence.png",
    "transition_timeseries.png",
    "transition.gif",
)

#: The figures of the energy study, in ``figures/`` of the results folder
#: (:func:`study_figures` of other studies).
ENERGY_STUDY_FIGURES = ("energy_study.png", "energy_study_angles.png")

#: Regular expression of a formatted parameter value (:func:`format_value`).
VALUE_PATTERN = r"[0-9]+(\.[0-9]+)?"
#: Regular expression of a formatted energy (the text after ``E``).
ENERGY_PATTERN = VALUE_PATTERN

_ENERGY_RE = re.compile(ENERGY_PATTERN)

#: The model parameters a study can vary (slipgait.Params), in the order a folder name
#: writes them: the energy first (every parameter set has one), then m, k, r0, g.
STUDY_PARAMS = ("energy", "m", "k", "r0", "g")
# the text before the value in a folder name: E820, m70, k12000, r00.9, g9.81
_PREFIXES = {"energy": ENERGY_PREFIX, "m": "m", "k": "k", "r0": "r0", "g": "g"}
_OTHER = "|".join(_PREFIXES[name] for name in STUDY_PARAMS[1:])

#: Regular expression of the name of a parameter set's folder (:func:`format_param_set`),
#: the workflow's ``{pset}`` wildcard.
PARAM_SET_PATTERN = rf"{ENERGY_PREFIX}{VALUE_PATTERN}(_({_OTHER}){VALUE_PATTERN})*"

_PARAM_SET_RE = re.compile(PARAM_SET_PATTERN)
_ITEM_RE = re.compile(rf"({_OTHER})({VALUE_PATTERN})")

#: Ending of a study's dataset name (``k_study.nc``); its axes come before it.
STUDY_SUFFIX = "_study"
_STUDY_RE = re.compile(
    rf"({'|'.join(STUDY_PARAMS)})(_({'|'.join(STUDY_PARAMS)}))?{STUDY_SUFFIX}\.nc"
)


def format_value(name: str, value: float) -> str:
    """Format a parameter value for a folder name.

    Parameters
    ----------
    name : str
        The parameter (one of :data:`STUDY_PARAMS`), named in the error.
    value : float
        Its value [its unit]; finite and positive.

    Returns
    -------
    str
        The shortest decimal text that reads back to the same float, without a
        trailing ``.0``: ``820.0 -> "820"``, ``820.5 -> "820.5"``.

    Raises
    ------
    ValueError
        If the value is not finite and positive, or needs an exponent to be written.
    """
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(number) or number <= 0.0:
        raise ValueError(f"{name} must be finite and positive, got {value!r}")
    text = repr(number)
    if text.endswith(".0"):
        text = text[:-2]
    if _ENERGY_RE.fullmatch(text) is None:
        raise ValueError(f"{name} {value!r} cannot be written as a plain decimal folder name")
    return text


def format_energy(energy: float) -> str:
    """Format an energy for a folder name (:func:`format_value` of ``"energy"``).

    Parameters
    ----------
    energy : float
        Total energy [J]; finite and positive.

    Returns
    -------
    str
        ``820.0 -> "820"``, ``820.5 -> "820.5"``.

    Raises
    ------
    ValueError
        If the energy is not finite and positive, or needs an exponent to be written.
    """
    return format_value("energy", energy)


def format_param_set(values: Mapping[str, float], reference: Mapping[str, float]) -> str:
    """Name of the folder of one parameter set.

    Parameters
    ----------
    values : mapping
        The set's ``energy`` [J] and any of ``m`` [kg], ``k`` [N/m], ``r0`` [m], ``g``
        [m/s^2] (:data:`STUDY_PARAMS`); a parameter left out is at its reference value.
    reference : mapping
        The reference values of ``m``, ``k``, ``r0``, ``g`` (the config's ``params``).

    Returns
    -------
    str
        ``E{energy}`` followed by ``_{name}{value}`` for every parameter that differs from
        its reference, in the order of :data:`STUDY_PARAMS`: ``"E820"``, ``"E820_k12000"``.

    Raises
    ------
    ValueError
        If the energy is missing, a name is not a study parameter, a value cannot be
        written (:func:`format_value`) or a parameter has no reference value.
    """
    unknown = sorted(set(values) - set(STUDY_PARAMS))
    if unknown:
        raise ValueError(f"not a study parameter: {', '.join(unknown)} (one of {STUDY_PARAMS})")
    if "energy" not in values:
        raise ValueError(f"a parameter set needs an energy, got {dict(values)!r}")
    parts = [f"{ENERGY_PREFIX}{format_energy(values['energy'])}"]
    for name in STUDY_PARAMS[1:]:
        if name not in values:
            continue
        if name not in reference:
            raise ValueError(f"no reference value of {name} to name a parameter set by")
        text = format_value(name, values[name])
        if float(values[name]) != float(reference[name]):
            parts.append(f"{_PREFIXES[name]}{text}")
    return "_".join(parts)


def parse_param_set(tag: str, reference: Mapping[str, float] | None = None) -> dict[str, float]:
    """Parameters of a folder name written by :func:`format_param_set`.

    Parameters
    ----------
    tag : str
        Folder name such as ``"E820"`` or ``"E820_k12000"`` (a leading path is allowed).
    reference : mapping, optional
        The reference values of ``m``, ``k``, ``r0``, ``g``; if given, the result holds every
        parameter (the reference where the name does not say), and the name must be the one
        :func:`format_param_set` writes for it (no parameter at its reference value).

    Returns
    -------
    dict
        ``energy`` [J] and the parameters the name gives (with ``reference``: all five, in
        the order ``m, k, r0, g, energy`` of slipgait.Params).

    Raises
    ------
    ValueError
        If the name is not a parameter set's, repeats a parameter, lists them out of
        order, or (with ``reference``) names a parameter at its reference value.
    """
    name = Path(tag).name
    if _PARAM_SET_RE.fullmatch(name) is None:
        raise ValueError(
            f"not a parameter-set folder name: {tag!r} (expected e.g. 'E820' or 'E820_k12000')"
        )
    first, *items = name.split("_")
    found: dict[str, float] = {"energy": float(first[len(ENERGY_PREFIX) :])}
    order = []
    for item in items:
        match = _ITEM_RE.fullmatch(item)
        key = next(k for k in STUDY_PARAMS[1:] if _PREFIXES[k] == match.group(1))
        if key in found:
            raise ValueError(f"parameter-set folder name {tag!r} gives {key} twice")
        order.append(STUDY_PARAMS.index(key))
        found[key] = float(match.group(2))
    if order != sorted(order):
        raise ValueError(f"parameter-set folder name {tag!r} lists its parameters out of order")
    if reference is None:
        return found
    full = {key: float(reference[key]) for key in ("m", "k", "r0", "g")}
    full.update({key: value for key, value in found.items() if key != "energy"})
    full["energy"] = found["energy"]
    if format_param_set(found, reference) != name:
        raise ValueError(
            f"parameter-set folder name {tag!r} names a parameter at its reference value: "
            f"the folder is {format_param_set(found, reference)!r}"
        )
    return full


def energy_tag(energy: float) -> str:
    """Name of the folder of one energy.

    Parameters
    ----------
    energy : float
        Total energy [J].

    Returns
    -------
    str
        :data:`ENERGY_PREFIX` followed by :func:`format_energy`, e.g. ``"E820"``.
    """
    return f"{ENERGY_PREFIX}{format_energy(energy)}"


def parse_energy_tag(tag: str) -> float:
    """Energy of a folder name written by :func:`energy_tag`.

    Parameters
    ----------
    tag : str
        Folder name such as ``"E820"`` or ``"E820.5"`` (a leading path is allowed).

    Returns
    -------
    float
        The energy [J].

    Raises
    ------
    ValueError
        If the name is not ``E`` followed by a plain decimal number.
    """
    name = Path(tag).name
    number = name[len(ENERGY_PREFIX) :]
    if not name.startswith(ENERGY_PREFIX) or _ENERGY_RE.fullmatch(number) is None:
        raise ValueError(f"not an energy folder name: {tag!r} (expected e.g. 'E820' or 'E820.5')")
    return float(number)


def energy_dir(results_dir: str | Path, energy: float) -> Path:
    """Folder holding every result of one energy.

    Parameters
    ----------
    results_dir : str or Path
        Root of the results (the workflow's ``results_dir`` config key).
    energy : float
        Total energy [J].

    Returns
    -------
    Path
        ``results_dir / energy_tag(energy)``.
    """
    return Path(results_dir) / energy_tag(energy)


def result_path(results_dir: str | Path, energy: float, name: str) -> Path:
    """Path of one result file of one energy.

    Parameters
    ----------
    results_dir : str or Path
        Root of the results.
    energy : float
        Total energy [J].
    name : str
        File name relative to the energy folder, e.g. :data:`MAPS` or
        ``"figures/viability.png"``.

    Returns
    -------
    Path
        ``energy_dir(results_dir, energy) / name``.
    """
    return energy_dir(results_dir, energy) / name


def chunk_name(index: int) -> str:
    """File name of one sweep chunk inside :data:`CHUNKS_DIR`.

    Parameters
    ----------
    index : int
        Chunk index, 0-based, below 1000.

    Returns
    -------
    str
        ``"maps_007.nc"`` for index 7.

    Raises
    ------
    ValueError
        If the index is negative or above 999.
    """
    return CHUNK_TEMPLATE.format(chunk=chunk_label(index))


def chunk_label(index: int) -> str:
    """Three-digit label of one sweep chunk (the workflow's ``{chunk}`` wildcard).

    Parameters
    ----------
    index : int
        Chunk index, 0-based, below 1000.

    Returns
    -------
    str
        ``"007"`` for index 7.

    Raises
    ------
    ValueError
        If the index is negative or above 999.
    """
    if not 0 <= int(index) <= 999:
        raise ValueError(f"chunk index must be in 0..999, got {index!r}")
    return f"{int(index):03d}"


def figure_name(name: str) -> str:
    """Path of a figure relative to its folder of results: ``figures/{name}``."""
    return f"{FIGURES_DIR}/{name}"


def log_name(job: str) -> str:
    """Path of a job's log relative to its folder of results: ``logs/{job}.log``."""
    return f"{LOGS_DIR}/{job}.log"


def benchmark_name(job: str) -> str:
    """Path of a job's Snakemake benchmark file relative to its folder: ``benchmarks/{job}.tsv``."""
    return f"{BENCHMARKS_DIR}/{job}.tsv"


def param_set_dir(results_dir: str | Path, tag: str) -> Path:
    """Folder holding every result of one parameter set: ``results_dir / tag``.

    Parameters
    ----------
    results_dir : str or Path
        Root of the results.
    tag : str
        The set's folder name (:func:`format_param_set`).

    Raises
    ------
    ValueError
        If ``tag`` is not a parameter set's folder name.
    """
    parse_param_set(tag)
    return Path(results_dir) / tag


def param_set_pattern(results_dir: str | Path, name: str, pset: str = "{pset}") -> str:
    """Path pattern of a result of one parameter set, for the Snakemake rules.

    Parameters
    ----------
    results_dir : str or Path
        Root of the results.
    name : str
        File name relative to the set's folder (e.g. :data:`MAPS`, ``figure_name(...)``).
    pset : str, optional
        The set's folder name: the ``{pset}`` wildcard (:data:`PARAM_SET_PATTERN`) by
        default, ``"{{pset}}"`` inside ``expand``, or a name of :func:`format_param_set`.

    Returns
    -------
    str
        ``"{results_dir}/{pset}/{name}"``.
    """
    return f"{str(results_dir).rstrip('/')}/{pset}/{name}"


def study_name(axes: Sequence[str]) -> str:
    """File name of the dataset of a study over ``axes``, in the results folder.

    Parameters
    ----------
    axes : sequence of str
        The study's axes, one or two of :data:`STUDY_PARAMS` in that order.

    Returns
    -------
    str
        ``"energy_study.nc"`` (:data:`ENERGY_STUDY`) for an energy study, ``"k_study.nc"``,
        ``"energy_k_study.nc"`` ...

    Raises
    ------
    ValueError
        If there are no axes or more than two, one repeats, is not a study parameter, or
        they are out of order.
    """
    axes = tuple(axes)
    if not 1 <= len(axes) <= 2 or any(a not in STUDY_PARAMS for a in axes):
        raise ValueError(f"a study has one or two axes of {STUDY_PARAMS}, got {axes!r}")
    if len(axes) == 2 and not STUDY_PARAMS.index(axes[0]) < STUDY_PARAMS.index(axes[1]):
        raise ValueError(f"study axes must be distinct and in the order {STUDY_PARAMS}: {axes!r}")
    return f"{'_'.join(axes)}{STUDY_SUFFIX}.nc"


def parse_study_name(name: str) -> tuple[str, ...]:
    """Axes of a study dataset's file name written by :func:`study_name`.

    Raises
    ------
    ValueError
        If ``name`` (a leading path is allowed) is not a study dataset's name.
    """
    base = Path(name).name
    if _STUDY_RE.fullmatch(base) is None:
        raise ValueError(f"not a study dataset name: {name!r} (expected e.g. 'k_study.nc')")
    axes = tuple(base[: -len(f"{STUDY_SUFFIX}.nc")].split("_"))
    try:
        study_name(axes)
    except ValueError:
        raise ValueError(f"not a study dataset name: {name!r} (axes out of order)") from None
    return axes


def study_figures(axes: Sequence[str]) -> tuple[str, str]:
    """File names of the two figures of a study, in ``figures/`` of the results folder.

    Returns
    -------
    tuple of str
        Region sizes and sustaining angles: :data:`ENERGY_STUDY_FIGURES` for an energy
        study, ``("k_study.png", "k_study_angles.png")`` for a study over k ...
    """
    stem = study_name(axes)[: -len(".nc")]
    return f"{stem}.png", f"{stem}_angles.png"


def study_files(results_dir: str | Path) -> list[Path]:
    """The study datasets in a results folder: the energy study first, then by name."""
    root = Path(results_dir)
    found = []
    for path in sorted(root.glob(f"*{STUDY_SUFFIX}.nc")) if root.is_dir() else []:
        try:
            found.append((parse_study_name(path.name) != ("energy",), path.name, path))
        except ValueError:
            continue
    return [path for *_, path in sorted(found)]


def results_root(default: str | Path = "results") -> Path:
    """The results folder: ``$SLIPGAIT_RESULTS`` if set, else ``default``.

    Notebooks and scripts call this instead of writing a path, so that the book can
    be built on any workflow run (the test suite builds it on a tiny one).
    """
    return Path(os.environ.get(RESULTS_ENV) or default)


def book_energy(results_dir: str | Path | None = None) -> float:
    """The energy the book shows [J].

    ``$SLIPGAIT_BOOK_ENERGY`` if set (the workflow's book rule sets it from the
    config's ``book_energy``); else the only energy folder (``E820``) of ``results_dir``; else
    the paper's 820 J.
    """
    if os.environ.get(BOOK_ENERGY_ENV):
        return float(os.environ[BOOK_ENERGY_ENV])
    root = Path(results_dir) if results_dir is not None else results_root()
    tags = sorted(p.name for p in root.glob("E*") if p.is_dir()) if root.is_dir() else []
    energies = []
    for tag in tags:
        try:
            energies.append(parse_energy_tag(tag))
        except ValueError:
            continue
    if len(energies) == 1:
        return energies[0]
    return PAPER_ENERGY
