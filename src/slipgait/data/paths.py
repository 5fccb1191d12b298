"""Layout of the results folder: one ``E{energy}`` folder per energy.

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
    {results_dir}/E820/logs/*.log
    {results_dir}/energy_study.nc, figures/energy_study*.png, logs/*.log
    {results_dir}/atlas.nc, figures/atlas.png (config/atlas.yaml)

Energies are written without a trailing ``.0`` (820 J -> ``E820``, 820.5 J ->
``E820.5``) and the text always reads back to the same float.
"""

from __future__ import annotations

import math
import os
import re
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
    "FIGURES_DIR",
    "FIXED_POINTS",
    "FIXED_POINTS_FIGURE",
    "LOGS_DIR",
    "MAPS",
    "MESH",
    "PAPER_ENERGY",
    "REGIONS",
    "REGION_FIGURES",
    "TRANSITION_EXAMPLE",
    "TRANSITION_FIGURES",
    "chunk_label",
    "chunk_name",
    "energy_dir",
    "energy_pattern",
    "energy_tag",
    "figure_name",
    "format_energy",
    "log_name",
    "parse_energy_tag",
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
CHUNKS_DIR = "chunks"
FIGURES_DIR = "figures"
LOGS_DIR = "logs"
#: Folder of the Snakemake ``benchmark:`` files of a folder of results (one TSV per job).
BENCHMARKS_DIR = "benchmarks"

#: File names directly in the results folder (results combining every energy).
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

#: The figures of the energy study, in ``figures/`` of the results folder.
ENERGY_STUDY_FIGURES = ("energy_study.png", "energy_study_angles.png")

#: Regular expression of a formatted energy (the text after ``E``).
ENERGY_PATTERN = r"[0-9]+(\.[0-9]+)?"

_ENERGY_RE = re.compile(ENERGY_PATTERN)


def format_energy(energy: float) -> str:
    """Format an energy for a folder name.

    Parameters
    ----------
    energy : float
        Total energy [J]; finite and positive.

    Returns
    -------
    str
        The shortest decimal text that reads back to the same float, without a
        trailing ``.0``: ``820.0 -> "820"``, ``820.5 -> "820.5"``.

    Raises
    ------
    ValueError
        If the energy is not finite and positive, or needs an exponent to be written.
    """
    value = float(energy)
    if not math.isfinite(value) or value <= 0.0:
        raise ValueError(f"energy must be finite and positive, got {energy!r}")
    text = repr(value)
    if text.endswith(".0"):
        text = text[:-2]
    if _ENERGY_RE.fullmatch(text) is None:
        raise ValueError(f"energy {energy!r} cannot be written as a plain decimal folder name")
    return text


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


def energy_pattern(results_dir: str | Path, name: str, energy: str = "{energy}") -> str:
    """Path pattern of a result of one energy, for the Snakemake rules.

    Parameters
    ----------
    results_dir : str or Path
        Root of the results.
    name : str
        File name relative to the energy folder (e.g. :data:`MAPS`, ``figure_name(...)``).
    energy : str, optional
        Text of the energy: the ``{energy}`` wildcard by default, ``"{{energy}}"`` inside
        ``expand``, or a formatted energy (:func:`format_energy`).

    Returns
    -------
    str
        ``"{results_dir}/E{energy}/{name}"``.
    """
    return f"{str(results_dir).rstrip('/')}/{ENERGY_PREFIX}{energy}/{name}"


def results_root(default: str | Path = "results") -> Path:
    """The results folder: ``$SLIPGAIT_RESULTS`` if set, else ``default``.

    Notebooks and scripts call this instead of writing a path, so that the book can
    be built on any workflow run (the test suite builds it on a tiny one).
    """
    return Path(os.environ.get(RESULTS_ENV) or default)


def book_energy(results_dir: str | Path | None = None) -> float:
    """The energy the book shows [J].

    ``$SLIPGAIT_BOOK_ENERGY`` if set (the workflow's book rule sets it from the
    config's ``book_energy``); else the only ``E*`` folder of ``results_dir``; else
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
