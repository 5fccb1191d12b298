"""The Slurm profile on a real (one-node) Slurm cluster started by the test.

``slurm_cluster.LocalSlurm`` brings up munged, slurmctld and slurmd on localhost from
Debian's ``slurm-wlm`` and ``munge`` (installed here with apt-get if missing), with
accounting disabled. The tiny config then runs through ``workflow/profiles/slurm``
with ``snakemake-executor-plugin-slurm`` (all but the book, which adds minutes and no
data), and the test checks that

* every sweep chunk ran as its own Slurm job, and completed;
* every data output (netCDF and JSON under ``results/``) equals that of the local run
  of the same config (the shared ``tiny_run`` fixture), provenance aside.

Plugin options (``snakemake_executor_plugin_slurm.ExecutorSettings``, 2.x):
``--slurm-status-command squeue`` makes the plugin ask ``squeue --states=all`` for
job states, since ``sacct`` has no database to read without accounting; the plugin
keeps that choice only when the cluster's MinJobAge (here 3600 s) is at least three
times ``--slurm-init-seconds-before-status-checks``. ``--slurm-no-account`` submits
without an account; ``--slurm-keep-successful-logs`` keeps the per-job logs under
``.snakemake/slurm_logs``, which the test reads.

Skipped (with the reason) when not root, or when the packages or the plugin cannot be
installed.
"""

from __future__ import annotations

import importlib.util
import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from slurm_cluster import PARTITION, LocalSlurm, install_packages

REPO = Path(__file__).resolve().parents[2]
PROFILE = REPO / "workflow" / "profiles" / "slurm"
CONFIG = yaml.safe_load((REPO / "config" / "test.yaml").read_text())
N_CHUNKS = CONFIG["sweep"]["chunks"]
PLUGIN = "snakemake-executor-plugin-slurm"
#: Attribute names (or parts of them) that record when and by what a file was made.
PROVENANCE = ("created", "git_commit", "slipgait_version", "history", "date", "command")

pytestmark = pytest.mark.slow


def _plugin_missing() -> str | None:
    """Install the executor plugin into the test's Python if needed; why not, else None."""
    if importlib.util.find_spec("snakemake_executor_plugin_slurm") is not None:
        return None
    proc = subprocess.run(
        [sys.executable, "-m", "pip", "install", "-q", PLUGIN],
        capture_output=True,
        text=True,
        timeout=600,
    )
    if proc.returncode != 0:
        return f"pip install {PLUGIN} failed: {proc.stderr[-2000:]}"
    importlib.invalidate_caches()
    return None


@pytest.fixture(scope="module")
def slurm(tmp_path_factory):
    """A running one-node Slurm cluster (``LocalSlurm``), stopped after the module."""
    if os.geteuid() != 0:
        pytest.skip("the local Slurm cluster needs root (it runs slurmd and installs packages)")
    reason = install_packages() or _plugin_missing()
    if reason:
        pytest.skip(f"no local Slurm cluster: {reason}")
    cluster = LocalSlurm(tmp_path_factory.mktemp("slurm"))
    try:
        cluster.start()
    except (RuntimeError, OSError) as exc:
        cluster.stop()
        pytest.fail(f"the local Slurm cluster did not start: {exc}")
    yield cluster
    cluster.stop()


@pytest.fixture(scope="module")
def slurm_run(slurm, tmp_path_factory, run_snakemake):
    """The tiny workflow (all but the book) run through the Slurm profile: (workdir, proc)."""
    workdir = tmp_path_factory.mktemp("slurm_workflow")
    with pytest.MonkeyPatch.context() as mp:
        for name, value in slurm.env.items():
            if name in ("SLURM_CONF", "PATH"):
                mp.setenv(name, value)
        proc = run_snakemake(
            workdir,
            "--workflow-profile",
            str(PROFILE),
            "--omit-from",
            "book",
            "--slurm-status-command",
            "squeue",
            "--slurm-init-seconds-before-status-checks",
            "2",
            "--slurm-no-account",
            "--slurm-keep-successful-logs",
            "--default-resources",
            f"slurm_partition={PARTITION}",
            # the profile's threads fit a real node, not this 2-CPU one
            "--set-threads",
            f"sweep_chunk={CONFIG['sweep']['threads']}",
            f"regions={CONFIG['regions']['threads']}",
            "--latency-wait",
            "5",
        )
    return workdir, proc


def _slurm_jobs(slurm: LocalSlurm, run_id: str) -> list[dict[str, str]]:
    """Jobs of one workflow run (the plugin names every job by the run's id)."""
    proc = subprocess.run(
        ["squeue", "--states=all", "--noheader", "--format=%i|%T|%k", f"--name={run_id}"],
        capture_output=True,
        text=True,
        env=slurm.env,
        timeout=30,
        check=True,
    )
    rows = [line.split("|", 2) for line in proc.stdout.splitlines() if line.strip()]
    return [{"id": i, "state": s, "comment": c} for i, s, c in rows]


def test_each_sweep_chunk_is_a_slurm_job(slurm, slurm_run):
    workdir, proc = slurm_run
    output = proc.stdout + proc.stderr
    assert "Falling back to 'sacct'" not in output
    run_id = re.search(r"SLURM run ID: (\S+)", output).group(1)
    jobs = _slurm_jobs(slurm, run_id)
    assert jobs, f"squeue shows no job named {run_id}"
    assert {j["state"] for j in jobs} == {"COMPLETED"}, jobs
    # the plugin's comment is rule_<rule>_wildcards_<parameter set>_<chunk> (E820_000)
    chunk_jobs = {}
    for job in jobs:
        match = re.fullmatch(r"rule_sweep_chunk_wildcards_(E\S+)_(\d{3})", job["comment"])
        if match:
            assert int(match.group(2)) not in chunk_jobs, f"chunk ran twice: {jobs}"
            chunk_jobs[int(match.group(2))] = job["id"]
    assert sorted(chunk_jobs) == list(range(N_CHUNKS)), jobs
    assert len(set(chunk_jobs.values())) == N_CHUNKS
    # ... and each job's own log shows it wrote that chunk, and only that one
    logs = workdir / ".snakemake" / "slurm_logs" / "rule_sweep_chunk"
    for chunk, job_id in chunk_jobs.items():
        (log,) = logs.glob(f"*_{chunk:03d}/{job_id}.log")
        written = re.findall(r"output: \S*maps_(\d+)\.nc", log.read_text())
        assert {int(c) for c in written} == {chunk}, log
    # the other stages were cluster jobs too, not local rules
    rules = {re.sub(r"_wildcards_.*", "", j["comment"]) for j in jobs}
    assert {"rule_mesh", "rule_merge_maps", "rule_regions"} <= rules


def test_slurm_outputs_equal_local_run(slurm_run, tiny_run):
    workdir, _ = slurm_run
    local_workdir, local_proc = tiny_run
    assert local_proc.returncode == 0, "the local run failed (see test_workflow_completes)"
    slurm_results = workdir / "results"
    tiny_results = local_workdir / "results"
    data = sorted(
        p.relative_to(slurm_results)
        for p in slurm_results.rglob("*")
        if p.suffix in (".nc", ".json") and "logs" not in p.parts
    )
    local = sorted(
        p.relative_to(tiny_results)
        for p in tiny_results.rglob("*")
        if p.suffix in (".nc", ".json") and "logs" not in p.parts
    )
    assert data == local
    assert any(p.name == "maps.nc" for p in data)
    for rel in data:
        if rel.suffix == ".nc":
            diffs = _netcdf_differences(slurm_results / rel, tiny_results / rel)
        else:
            diffs = _json_differences(slurm_results / rel, tiny_results / rel)
        assert not diffs, f"{rel} differs from the local run:\n" + "\n".join(diffs[:20])


# --- comparison, provenance aside --------------------------------------------------------


def _is_provenance(key: str) -> bool:
    return any(p in key for p in PROVENANCE)


def _same_value(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    nan = a.dtype.kind in "fc" and b.dtype.kind in "fc"  # NaN equals NaN here
    return a.shape == b.shape and np.array_equal(a, b, equal_nan=nan)


def _same_attrs(a: dict, b: dict) -> list[str]:
    keys = {k for k in set(a) | set(b) if not _is_provenance(k)}
    return [k for k in sorted(keys) if k not in a or k not in b or not _same_value(a[k], b[k])]


def _netcdf_differences(a: Path, b: Path) -> list[str]:
    with xr.open_dataset(a) as x, xr.open_dataset(b) as y:
        out = []
        if set(x.variables) != set(y.variables):
            out.append(f"variables: {sorted(set(x.variables) ^ set(y.variables))}")
        for name in sorted(set(x.variables) & set(y.variables)):
            u, v = x[name], y[name]
            if u.dims != v.dims or not _same_value(u.values, v.values):
                out.append(f"{name}: values differ")
            if bad := _same_attrs(u.attrs, v.attrs):
                out.append(f"{name}: attributes {bad} differ")
        if bad := _same_attrs(x.attrs, y.attrs):
            out.append(f"global attributes {bad} differ")
        return out


def _flatten(obj, prefix: str = ""):
    if isinstance(obj, dict):
        for key, value in obj.items():
            yield from _flatten(value, f"{prefix}.{key}")
    elif isinstance(obj, list):
        for i, value in enumerate(obj):
            yield from _flatten(value, f"{prefix}[{i}]")
    else:
        yield prefix, obj


def _json_differences(a: Path, b: Path) -> list[str]:
    x = dict(_flatten(json.loads(a.read_text())))
    y = dict(_flatten(json.loads(b.read_text())))
    out = []
    for key in sorted(set(x) | set(y)):
        if _is_provenance(key):
            continue
        u, v = x.get(key, "<missing>"), y.get(key, "<missing>")
        both_nan = isinstance(u, float) and isinstance(v, float) and math.isnan(u) and math.isnan(v)
        if u != v and not both_nan:
            out.append(f"{key}: {u!r} vs {v!r}")
    return out
