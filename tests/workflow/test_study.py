"""A two-axis parameter study (energy x k, 2 x 2) through the workflow on the tiny grid.

The tiny config (config/test.yaml) with ``energies: [820, 850]`` and ``study: {k: [12000,
15000]}``: four parameter sets, keyed by folder (``E820`` is the session's tiny run, reused
untouched; ``E850``, ``E820_k12000``, ``E850_k12000`` are new), each computed with its own
parameters, and joined into ``energy_k_study.nc`` with dims (energy, k) and its figures.
Only the study's outputs are asked for (not the claims, the transition example or the
book), so that the run takes about a minute.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from slipgait.data import paths
from slipgait.data.io import open_dataset
from slipgait.data.provenance import params_from_attrs

REPO = Path(__file__).resolve().parents[2]
CONFIG = yaml.safe_load((REPO / "config" / "test.yaml").read_text())
ENERGIES = [820.0, 850.0]
STIFFNESSES = [12000.0, 15000.0]
FOLDERS = {
    (820.0, 12000.0): "E820_k12000",
    (820.0, 15000.0): "E820",
    (850.0, 12000.0): "E850_k12000",
    (850.0, 15000.0): "E850",
}


@pytest.fixture(scope="module")
def study_run(tiny_workdir, tmp_path_factory, run_snakemake):
    """The 2 x 2 study's outputs, from a copy of the tiny run: (workdir, E820 mtimes)."""
    workdir = tmp_path_factory.mktemp("study")
    shutil.copytree(tiny_workdir / "results" / "E820", workdir / "results" / "E820", symlinks=True)
    shutil.copytree(
        tiny_workdir / ".snakemake",
        workdir / ".snakemake",
        symlinks=True,
        ignore=shutil.ignore_patterns("log", "locks", "conda", "singularity"),
    )
    config = {**CONFIG, "energies": ENERGIES, "study": {"k": STIFFNESSES}}
    configfile = workdir / "study.yaml"
    configfile.write_text(yaml.safe_dump(config))
    reused = {p: p.stat().st_mtime_ns for p in (workdir / "results" / "E820").rglob("*.nc")}
    name = paths.study_name(("energy", "k"))
    targets = [
        f"results/{name}",
        *(f"results/figures/{f}" for f in paths.study_figures(("energy", "k"))),
    ]
    run_snakemake(workdir, "--cores", "2", *targets, configfile=configfile)
    return workdir, configfile, targets, reused


def test_results_are_keyed_by_parameter_set(study_run):
    workdir, _, _, reused = study_run
    results = workdir / "results"
    folders = [p.name for p in results.iterdir() if re.fullmatch(paths.PARAM_SET_PATTERN, p.name)]
    assert sorted(folders) == sorted(FOLDERS.values())
    for (energy, k), folder in FOLDERS.items():
        assert paths.parse_param_set(folder, CONFIG["params"]) == {
            **CONFIG["params"],
            "k": k,
            "energy": energy,
        }
        # the study reads the sweep chunks, not the merged maps (which `all` builds)
        first_chunk = paths.CHUNK_TEMPLATE.format(chunk=paths.chunk_label(0))
        first_chunk = f"{paths.CHUNKS_DIR}/{first_chunk}"
        for name in (paths.MESH, first_chunk, paths.REGIONS, paths.ENERGY_SUMMARY):
            params = params_from_attrs(open_dataset(results / folder / name))
            assert (params.energy, params.k) == (energy, k), f"{folder}/{name}"
            assert (params.m, params.r0, params.g) == (80.0, 1.0, 9.81)
    # the set at params (E820) is the tiny run's: nothing of it was recomputed
    assert {p: p.stat().st_mtime_ns for p in reused} == reused


def test_two_axis_study_dataset_and_figures(study_run):
    workdir, _, targets, _ = study_run
    results = workdir / "results"
    study = open_dataset(results / paths.study_name(("energy", "k")))
    assert study["frac_finite_stable"].dims == ("energy", "k", "gait")
    assert study["plateau"].dims == ("energy", "k", "gait", "alpha")
    np.testing.assert_array_equal(study["energy"].values, ENERGIES)
    np.testing.assert_array_equal(study["k"].values, STIFFNESSES)
    assert study["k"].attrs["units"] == "N m-1"
    assert "param_k" not in study.attrs and "param_energy" not in study.attrs
    assert study.attrs["param_m"] == 80.0
    # every cell is its set's summary
    for (energy, k), folder in FOLDERS.items():
        summary = open_dataset(results / folder / paths.ENERGY_SUMMARY)
        cell = study.sel(energy=energy, k=k)
        for name in ("frac_at_least_one_step", "n_transition_points", "L", "plateau"):
            np.testing.assert_array_equal(cell[name].values, summary[name].values, err_msg=name)
    # the disk shrinks with k at fixed energy and grows with the energy at fixed k
    L = study["L"].values
    assert L[0, 0] > L[0, 1] and L[1, 0] > L[0, 0]
    for target in targets[1:]:
        assert (workdir / target).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", target
    assert (results / "logs" / "energy_k_study.log").read_text().count("done in") == 1


def test_study_run_is_complete(study_run, run_snakemake):
    workdir, configfile, targets, _ = study_run
    dry = run_snakemake(workdir, "--dry-run", *targets, configfile=configfile)
    assert "Nothing to be done" in dry.stdout + dry.stderr
