"""Faults of issue 13 on the tiny workflow: each is found, said in one line, and repaired.

* a truncated sweep chunk, with its mtime changed or kept: the run names and removes it
  before planning and keeps the valid outputs made from it; when maps.nc has to be merged
  again the chunk is rebuilt first, and the outputs are a clean run's (fault 3);
* a full disk (a tmpfs the test mounts) is reported as a full disk naming the file,
  without tracebacks or "--- Logging error ---" blocks, and the run after freeing space
  ends with a clean run's outputs (fault 5);
* ``results_dir`` naming a file is one line before any job (fault 6);
* the same config with its keys in another order (and 80 for 80.0) reruns nothing
  (fault 9);
* integrator settings under which every map fails stop the sweep with the reason
  instead of ending in ``nan`` claims (fault 2).

The runs start from a copy of the session's tiny run (``tiny_workdir``) and ask for the
outputs up to the claims only, so that each takes seconds.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from slipgait.data.io import open_dataset

REPO = Path(__file__).resolve().parents[2]
TEST_CONFIG = REPO / "config" / "test.yaml"
CONFIG = yaml.safe_load(TEST_CONFIG.read_text())
E820 = "results/E820"
CHUNKS = [f"{E820}/chunks/maps_{i:03d}.nc" for i in range(CONFIG["sweep"]["chunks"])]
#: The outputs the fault runs rebuild and compare: the sweep stage and the regions on it.
OUTPUTS = [f"{E820}/mesh.nc", *CHUNKS, f"{E820}/maps.nc", f"{E820}/regions.nc"]
TARGET = f"{E820}/regions.nc"
#: Provenance that says when and from which checkout, not what: not compared.
WHEN = ("created", "git_commit")
#: Every final output but the book (whose inputs include the package's sources).
FINAL = [
    f"{E820}/claims.json",
    f"{E820}/fixed_points.nc",
    f"{E820}/figures/viability.png",
    "results/energy_study.nc",
    f"{E820}/transition_example.json",
    f"{E820}/planner.json",
]


def _copy_run(source: Path, dest: Path) -> Path:
    """The tiny run's results and Snakemake records (mtimes kept), without the book."""
    shutil.copytree(source / "results", dest / "results", symlinks=True)
    shutil.copytree(
        source / ".snakemake",
        dest / ".snakemake",
        symlinks=True,
        ignore=shutil.ignore_patterns("log", "locks", "conda", "singularity"),
    )
    return dest


def _output(proc: subprocess.CompletedProcess) -> str:
    return proc.stdout + proc.stderr


def _without_when(value):
    if isinstance(value, dict):
        return {k: _without_when(v) for k, v in value.items() if k not in WHEN}
    if isinstance(value, list):
        return [_without_when(v) for v in value]
    return value


def _assert_same_data(result: Path, clean: Path) -> None:
    """``result`` holds the data of ``clean`` (provenance timestamps aside)."""
    if result.suffix == ".json":
        a, b = json.loads(result.read_text()), json.loads(clean.read_text())
        assert _without_when(a) == _without_when(b), result
        return
    a, b = open_dataset(result, verify=False), open_dataset(clean, verify=False)
    for ds in (a, b):
        ds.attrs = {k: v for k, v in ds.attrs.items() if k not in WHEN}
    xr.testing.assert_identical(a, b)


def _assert_outputs_of_a_clean_run(
    workdir: Path, clean: Path, results: Path | None = None, names=OUTPUTS
) -> None:
    root = results if results is not None else workdir / "results"
    for name in names:
        relative = Path(name).relative_to("results")
        _assert_same_data(root / relative, clean / "results" / relative)


def _stamps(workdir: Path, names) -> dict[str, int]:
    return {name: (workdir / name).stat().st_mtime_ns for name in names}


# --- fault 3: a truncated chunk -------------------------------------------------------


@pytest.mark.parametrize("keep_mtime", [False, True], ids=["mtime-changed", "mtime-kept"])
def test_truncated_chunk_is_never_consumed(tiny_workdir, tmp_path, run_snakemake, keep_mtime):
    workdir = _copy_run(tiny_workdir, tmp_path / "run")
    victim = workdir / CHUNKS[1]
    stat = victim.stat()
    os.truncate(victim, stat.st_size // 2)
    if keep_mtime:
        os.utime(victim, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    downstream = [f"{E820}/maps.nc", TARGET]
    untouched = [f"{E820}/mesh.nc", CHUNKS[0], CHUNKS[2]]
    before = _stamps(workdir, untouched + downstream)
    proc = run_snakemake(workdir, "--cores", "2", TARGET)
    out = _output(proc)
    # named in one line and removed before the DAG is built; the valid maps.nc merged
    # from it before it was damaged, and all after it, are kept: nothing to redo
    lines = [line for line in out.splitlines() if "damaged result" in line]
    assert len(lines) == 1 and CHUNKS[1] in lines[0] and "removed it" in lines[0], out
    assert "Traceback" not in out and "HDF" not in out.replace(lines[0], ""), out
    assert not victim.exists()
    assert _stamps(workdir, untouched + downstream) == before, "valid files were redone"
    # when maps.nc (a final output) has to be merged again, the chunk is rebuilt first,
    # and only it
    (workdir / downstream[0]).unlink()
    proc = run_snakemake(workdir, "--cores", "2", downstream[0], TARGET)
    assert "damaged result" not in _output(proc)
    assert _stamps(workdir, untouched) == {k: before[k] for k in untouched}
    _assert_outputs_of_a_clean_run(workdir, tiny_workdir)
    again = run_snakemake(workdir, "--dry-run", TARGET)
    assert "Nothing to be done" in _output(again)


# --- fault 5: a full disk -------------------------------------------------------------


@pytest.fixture
def tmpfs(mount_tmpfs):
    """A 16 MiB tmpfs the test mounts and unmounts (needs root, as in CI)."""
    return mount_tmpfs("16m")


def _fill(folder: Path) -> Path:
    """Fill the file system of ``folder`` up to the last byte; the filler file."""
    filler = folder / "filler"
    block = b"\0" * 2**16
    with open(filler, "wb", buffering=0) as handle:
        try:
            while True:
                handle.write(block)
        except OSError:
            pass
        try:
            while True:
                handle.write(b"\0")
        except OSError:
            pass
    return filler


def test_full_disk_is_reported_and_recovered(tiny_workdir, tmp_path, tmpfs, run_snakemake):
    workdir = tmp_path / "run"
    workdir.mkdir()
    results = tmpfs / "results"
    config = {**CONFIG, "results_dir": str(results)}
    configfile = workdir / "disk.yaml"
    configfile.write_text(yaml.safe_dump(config, sort_keys=False))
    filler = _fill(tmpfs)
    target = str(results / "E820" / "maps.nc")
    proc = run_snakemake(workdir, "--cores", "1", target, configfile=configfile, check=False)
    out = _output(proc)
    assert proc.returncode != 0
    assert "disk full: cannot write" in out and str(results / "E820") in out, out
    for symptom in ("--- Logging error ---", "PermissionError", "Traceback", "HDF error"):
        assert symptom not in out, f"{symptom!r} in the output:\n{out[-5000:]}"
    filler.unlink()
    run_snakemake(workdir, "--cores", "2", target, configfile=configfile)
    sweep = [name for name in OUTPUTS if "regions" not in name]
    _assert_outputs_of_a_clean_run(workdir, tiny_workdir, results=results, names=sweep)
    assert list(results.rglob("*.tmp")) == []


# --- fault 6: results_dir is a file ---------------------------------------------------


def test_results_dir_naming_a_file_is_one_line(tmp_path, run_snakemake):
    (tmp_path / "taken").write_text("a file\n")
    configfile = tmp_path / "file.yaml"
    configfile.write_text(yaml.safe_dump({**CONFIG, "results_dir": "taken/results"}))
    proc = run_snakemake(tmp_path, "--cores", "1", configfile=configfile, check=False)
    out = _output(proc)
    assert proc.returncode != 0
    assert "Invalid config value results_dir: 'taken/results' lies in 'taken'" in out, out
    assert "Traceback" not in out and "NotADirectoryError" not in out, out


# --- fault 9: reordered config keys ---------------------------------------------------


def _reordered(value):
    """The same config with every mapping's keys reversed and whole floats as ints."""
    if isinstance(value, dict):
        return {k: _reordered(value[k]) for k in reversed(list(value))}
    if isinstance(value, list):
        return [_reordered(v) for v in value]
    if isinstance(value, float) and value.is_integer() and abs(value) < 1e15:
        return int(value)
    return value


def _plan(run_snakemake, workdir: Path, configfile: Path) -> str:
    """The jobs a dry run of the final outputs plans ("Nothing to be done" or its table)."""
    out = _output(run_snakemake(workdir, "--dry-run", *FINAL, configfile=configfile))
    if "Nothing to be done" in out:
        return "Nothing to be done"
    lines = out.splitlines()
    assert "Job stats:" in lines, out
    start = lines.index("Job stats:")
    return "\n".join(lines[start : start + lines[start:].index("")])


def test_reordered_config_keys_rerun_nothing(tiny_workdir, tmp_path, run_snakemake):
    workdir = _copy_run(tiny_workdir, tmp_path / "run")
    same = workdir / "reordered.yaml"
    same.write_text(yaml.safe_dump(_reordered(CONFIG), sort_keys=False))
    assert list(yaml.safe_load(same.read_text())) == list(reversed(list(CONFIG)))
    # the same plan as the config in its own order: nothing to do after the tiny run
    # (compared, not assumed, so that rules changed since that run do not matter)
    plan = _plan(run_snakemake, workdir, TEST_CONFIG)
    assert _plan(run_snakemake, workdir, same) == plan
    assert plan == "Nothing to be done" or "mesh" not in plan, plan
    # the check sees params: a changed value does plan jobs
    changed = workdir / "changed.yaml"
    tolerances = {**CONFIG["tolerances"], "rtol": CONFIG["tolerances"]["rtol"] * 2}
    changed.write_text(yaml.safe_dump({**CONFIG, "tolerances": tolerances}))
    assert "mesh" in _plan(run_snakemake, workdir, changed)


# --- fault 2: nothing usable ------------------------------------------------------------


def test_unusable_tolerances_stop_the_sweep(tmp_path, run_snakemake):
    configfile = tmp_path / "absurd.yaml"
    tolerances = {**CONFIG["tolerances"], "t_max": 1.0e-3}
    configfile.write_text(yaml.safe_dump({**CONFIG, "tolerances": tolerances}))
    proc = run_snakemake(
        tmp_path, "--cores", "2", f"{E820}/maps.nc", configfile=configfile, check=False
    )
    out = _output(proc)
    assert proc.returncode != 0
    assert "map gave a usable result" in out and "sweep chunk" in out, out
    assert "time_limit" in out and "Traceback" not in out, out
    assert not (tmp_path / E820 / "maps.nc").exists()
    assert not any((tmp_path / name).exists() for name in CHUNKS)
    np.testing.assert_equal(sorted(p.name for p in (tmp_path / E820).glob("*.nc")), ["mesh.nc"])
