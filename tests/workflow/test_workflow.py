"""The Snakemake workflow end to end on the tiny config, and its data-safety promises.

* the whole DAG runs (mesh -> sweep chunks -> maps -> regions -> figures -> claims)
  and every output is checked for content, not just existence;
* every output records parameters, tolerances, package version and git commit;
* a second run has nothing to do;
* ``snakemake --lint`` is clean;
* an invalid config value stops the run before any job, naming the key;
* an interrupted run (hard kill or Ctrl-C) never leaves a truncated file that is
  taken as done, and the restarted run finishes without redoing finished chunks.
"""

from __future__ import annotations

import base64
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from slipgait import OUTCOME_NAMES
from slipgait.data.datasets import alpha_grid
from slipgait.data.io import open_dataset
from slipgait.data.paths import REGION_FIGURES
from slipgait.data.provenance import params_from_attrs, tolerances_from_attrs

REPO = Path(__file__).resolve().parents[2]
TEST_CONFIG = REPO / "config" / "test.yaml"
CONFIG = yaml.safe_load(TEST_CONFIG.read_text())
N_CHUNKS = CONFIG["sweep"]["chunks"]
N_POINT = CONFIG["mesh"]["n_vertices"]
ALPHAS = alpha_grid(CONFIG["alpha"]["min"], CONFIG["alpha"]["max"], CONFIG["alpha"]["count"])
MAX_STEPS = CONFIG["regions"]["max_steps"]
#: Sweep jobs of the paper's config (one energy).
PAPER_CHUNKS = yaml.safe_load((REPO / "config" / "paper.yaml").read_text())["sweep"]["chunks"]
CHUNK_FILES = [f"results/E820/chunks/maps_{i:03d}.nc" for i in range(N_CHUNKS)]
PROVENANCE = (
    "param_m",
    "param_k",
    "param_r0",
    "param_g",
    "param_energy",
    "tolerance_rtol",
    "tolerance_atol",
    "tolerance_t_max",
    "slipgait_version",
    "git_commit",
    "created",
)


def _e820(results: Path) -> Path:
    return results / "E820"


# --- the whole run -----------------------------------------------------------------------


def test_workflow_completes(tiny_run):
    workdir, proc = tiny_run
    assert proc.returncode == 0, (
        f"workflow failed (status {proc.returncode}):\n{proc.stderr[-10000:]}"
    )
    for name in ("maps.nc", "regions.nc", "claims.json", *(f"figures/{f}" for f in REGION_FIGURES)):
        assert (workdir / "results" / "E820" / name).is_file(), name


def test_mesh_output(tiny_results):
    mesh = open_dataset(_e820(tiny_results) / "mesh.nc")
    h = int(mesh.attrs["n_boundary"])
    assert mesh.sizes["point"] == N_POINT
    assert mesh.sizes["triangle"] == 2 * N_POINT - h - 2
    assert mesh["triangles"].dtype == np.int32
    params = params_from_attrs(mesh)
    assert params.energy == 820.0
    radius = np.hypot(mesh["r_hat"].values, mesh["vy_hat"].values)
    assert radius.max() <= params.L * (1 + 1e-15)


def test_chunks_cover_the_grid(tiny_workdir):
    seen = []
    for i, path in enumerate(CHUNK_FILES):
        chunk = open_dataset(tiny_workdir / path)
        assert chunk.sizes["point"] == N_POINT
        # interleaved: chunk i holds every N_CHUNKS-th angle from the i-th
        np.testing.assert_array_equal(chunk["alpha"].values, ALPHAS[i::N_CHUNKS])
        seen.extend(chunk["alpha"].values.tolist())
    np.testing.assert_array_equal(np.sort(seen), ALPHAS)


def test_maps_output(tiny_results):
    maps = open_dataset(_e820(tiny_results) / "maps.nc")
    assert dict(maps.sizes) == {"alpha": ALPHAS.size, "point": N_POINT}
    np.testing.assert_array_equal(maps["alpha"].values, ALPHAS)
    assert maps["alpha"].attrs["units"] == "degree"
    for name in ("r", "vy", "r_hat", "vy_hat"):
        assert maps[name].dims == ("point",)
    for fam in ("R", "D"):
        for var in ("r", "vy", "outcome", "step_time", "step_length", "energy_error"):
            assert maps[f"{fam}_{var}"].dims == ("alpha", "point")
        outcome = maps[f"{fam}_outcome"]
        assert outcome.attrs["flag_meanings"].split() == list(OUTCOME_NAMES)
        assert 0 <= int(outcome.min()) and int(outcome.max()) < len(OUTCOME_NAMES)
        ok = outcome.values == 0
        r = maps[f"{fam}_r"].values
        assert np.all(np.isfinite(r[ok])) and np.all(np.isnan(r[~ok]))
        assert np.all((0.5 < r[ok]) & (r[ok] <= 1.0 + 1e-9))  # a step ends in stance, r < r0
        assert np.all(maps[f"{fam}_energy_error"].values[ok] < 1e-6)
        assert np.all(maps[f"{fam}_step_time"].values[ok] > 0)
    # at least one successful step of each gait
    d_ok = maps["D_outcome"].values == 0
    assert (maps["R_outcome"].values == 0).any(), "no successful R step"
    assert (d_ok & (maps["D_gait"].values == 2)).any(), "no successful W step"
    assert (d_ok & (maps["D_gait"].values == 3)).any(), "no successful GR step"
    assert maps.attrs["n_chunks"] == N_CHUNKS


def test_regions_output(tiny_results):
    regions = open_dataset(_e820(tiny_results) / "regions.nc")
    assert list(regions["gait"].values) == ["R", "W", "GR"]
    assert list(regions["pair"].values) == ["R->GR", "GR->W", "W->GR", "W->R"]
    assert regions.sizes["point"] == N_POINT
    for name in (
        "steps",
        "steps_interp",
        "viability",
        "viability_alpha_min",
        "viability_alpha_max",
        "alpha_to_stable",
        "vy_after_stable_step",
    ):
        assert regions[name].dims == ("gait", "point"), name
        assert "long_name" in regions[name].attrs, name
    assert regions["transition_alpha"].dims == ("pair", "point")
    steps = regions["steps"].values
    assert steps.dtype == np.int16
    assert steps.min() >= 0 and steps.max() <= MAX_STEPS
    for g, gait in enumerate(["R", "W", "GR"]):
        assert (steps[g] >= 1).any(), f"no point takes a {gait} step"
    width = regions["viability"].values
    finite = np.isfinite(width)
    span = ALPHAS[-1] - ALPHAS[0]
    assert finite.any() and np.all((width[finite] >= 0) & (width[finite] <= span))
    lo, hi = regions["viability_alpha_min"].values, regions["viability_alpha_max"].values
    both = np.isfinite(lo) & np.isfinite(hi)
    assert np.all(lo[both] <= hi[both])
    assert np.all((lo[both] >= ALPHAS[0]) & (hi[both] <= ALPHAS[-1]))
    assert int(regions.attrs["max_steps"]) == MAX_STEPS


def test_figures_output(tiny_results):
    import matplotlib.image as mpimg

    for name in REGION_FIGURES:
        path = _e820(tiny_results) / "figures" / name
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
        image = mpimg.imread(path)
        assert image.shape[0] >= 200 and image.shape[1] >= 200, name
        assert float(np.std(image[..., :3])) > 0.01, f"{name} is blank"


def test_claims_output(tiny_results):
    document = json.loads((_e820(tiny_results) / "claims.json").read_text())
    assert document["energy"] == 820.0
    claims = document["claims"]
    assert isinstance(claims, list) and claims
    ids = [claim["id"] for claim in claims]
    assert len(set(ids)) == len(ids)
    for claim in claims:
        assert claim["statement"] and claim["sentence"], claim["id"]
        assert isinstance(claim["reproduced"], bool), claim["id"]
    for key in PROVENANCE:
        assert key in document["provenance"], key


def test_claim_variants_output(tiny_results):
    document = json.loads((_e820(tiny_results) / "claim_variants.json").read_text())
    assert set(document["resolutions"]) == {"default", "coarse"}
    results = document["results"]
    assert "paper_numerics" in results and "interpolated" in results
    for claims in results.values():
        for per_resolution in claims.values():
            rec = per_resolution["coarse"]  # every variant runs at the coarse resolution
            assert rec["verdict"] in {"reproduced", "not reproduced", "not testable here"}
    for key in PROVENANCE:
        assert key in document["provenance"], key


def test_every_output_records_provenance(tiny_results):
    per_energy = sorted(_e820(tiny_results).rglob("*.nc"))
    names = sorted(p.name for p in per_energy)
    expected = ["energy_summary.nc", "fixed_points.nc", "maps.nc", "mesh.nc", "regions.nc"]
    assert names == sorted(expected + [f"maps_{i:03d}.nc" for i in range(N_CHUNKS)])
    for path in per_energy:
        ds = open_dataset(path)
        for key in PROVENANCE:
            assert key in ds.attrs, f"{path.name} lacks {key}"
        assert params_from_attrs(ds).energy == 820.0
        assert tolerances_from_attrs(ds).rtol == CONFIG["tolerances"]["rtol"]
        assert ds.attrs["git_commit"] != ""
    # the study joins energies: its per-energy parameters live on the energy dimension
    study = open_dataset(tiny_results / "energy_study.nc")
    assert list(study["energy"].values) == [820.0]
    assert study.attrs["git_commit"] != "" and "slipgait_version" in study.attrs


def test_every_job_wrote_its_log(tiny_results):
    logs = _e820(tiny_results) / "logs"
    expected = ["mesh.log", "merge_maps.log", "regions.log", "region_figures.log", "claims.log"]
    expected += ["fixed_points.log", "energy_summary.log", "claim_variants.log"]
    expected += [f"sweep_{i:03d}.log" for i in range(N_CHUNKS)]
    for name in expected:
        text = (logs / name).read_text()
        assert "done in" in text, name
        # jobs run with the Python that runs snakemake (here the test's environment)
        assert f"python {sys.executable}\n" in text, name


def test_no_temporary_files_left(tiny_results):
    assert [p for p in tiny_results.rglob("*.tmp")] == []


def test_second_run_has_nothing_to_do(tiny_run, run_snakemake):
    workdir, _ = tiny_run
    before = {p: p.stat().st_mtime_ns for p in (workdir / "results").rglob("*") if p.is_file()}
    dry = run_snakemake(workdir, "--dry-run")
    assert "Nothing to be done" in dry.stdout + dry.stderr
    real = run_snakemake(workdir, "--cores", "2")
    assert "Nothing to be done" in real.stdout + real.stderr
    after = {p: p.stat().st_mtime_ns for p in (workdir / "results").rglob("*") if p.is_file()}
    assert after == before


# --- static checks and config validation -----------------------------------------------


def test_lint_is_clean(tmp_path, run_snakemake):
    proc = run_snakemake(tmp_path, "--lint", check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    assert "Congratulations, your workflow is in a good condition!" in out
    assert "Lints for" not in out


@pytest.mark.parametrize(
    "extra, jobs",
    [
        (None, {"mesh": 3, "sweep_chunk": 24}),
        ("paper.yaml", {"mesh": 1, "sweep_chunk": PAPER_CHUNKS}),
        ("energies.yaml", {"mesh": 7, "sweep_chunk": 56}),
        ("atlas.yaml", {"mesh": 3, "sweep_chunk": 24, "atlas": 1}),
        # three stiffnesses at 820 J, 4 chunks each, one study
        ("stiffness.yaml", {"mesh": 3, "sweep_chunk": 12, "energy_study": 1}),
    ],
)
def test_shipped_configs_are_valid(tmp_path, extra, jobs, run_snakemake):
    """config.yaml alone, and paper.yaml / energies.yaml on top of it, plan the full DAG."""
    shutil.copytree(REPO / "config", tmp_path / "config")
    configfile = None if extra is None else tmp_path / "config" / extra
    planned, out = _jobs_planned(run_snakemake, tmp_path, configfile=configfile)
    assert "Invalid config" not in out, out
    for rule, count in jobs.items():
        assert planned.get(rule) == count, out
    for rule in ("merge_maps", "regions", "region_figures", "claims"):
        assert planned.get(rule) == jobs["mesh"], out


@pytest.mark.parametrize(
    "change, key",
    [
        ({"mesh": {"n_vertices": 5}}, "mesh.n_vertices"),
        ({"mesh": {"n_vertex": 300}}, "n_vertex"),
        ({"alpha": {"count": 2}}, "sweep.chunks"),
        ({"tolerances": {"rtol": "1e-10"}}, "tolerances.rtol"),
        ({"energies": [700.0]}, "energies"),
        ({"book_energy": 830.0}, "book_energy"),
        ({"regions": {"max_steps": 0}}, "regions.max_steps"),
        # issue 13: a huge atol hung the integrator, a huge max_steps made every map fail
        ({"tolerances": {"atol": 1e300}}, "tolerances.atol"),
        ({"tolerances": {"atol": 1e100}}, "tolerances.atol"),
        ({"tolerances": {"max_steps": 10**19}}, "tolerances.max_steps"),
        ({"tolerances": {"method": "euler"}}, "tolerances.method"),
        # parameter studies: an unknown parameter, the energy (whose axis is `energies`),
        # a bad or missing value, more than two axes, a set with no energy disk
        ({"study": {"L": [1.0]}}, "study"),
        ({"study": {"energy": [820.0]}}, "study.energy"),
        ({"study": {"k": [-5.0]}}, "study.k"),
        ({"study": {"k": []}}, "study.k"),
        ({"study": {"k": [12000.0, 12000]}}, "study.k"),
        ({"study": {"k": ["12000"]}}, "study.k"),
        ({"study": {}}, "study"),
        ({"study": {"k": [1.0e4], "m": [70.0], "g": [9.0]}}, "study"),
        ({"energies": [820.0, 850.0], "study": {"k": [1.0e4], "m": [70.0]}}, "study"),
        ({"study": {"m": [80.0, 90.0]}}, "E820_m90"),
        ({"study": {"k": [12000.0]}}, "book_energy"),
    ],
)
def test_invalid_config_stops_before_any_job(tmp_path, change, key, run_snakemake):
    config = yaml.safe_load(TEST_CONFIG.read_text())
    for name, value in change.items():
        if isinstance(value, dict):
            config[name] = {**config.get(name, {}), **value}
        else:
            config[name] = value
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(config))
    proc = run_snakemake(tmp_path, "--cores", "1", configfile=bad, check=False)
    message = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert key in message, message[-3000:]
    assert "Invalid config" in message or "Missing config" in message, message[-3000:]
    assert not (tmp_path / "results").exists(), "a job ran despite the invalid config"
    # one line says it all: the key (and the parameter set) and what is wrong
    (line,) = [x for x in message.splitlines() if "Invalid config" in x or "Missing config" in x]
    assert key in line, line


def test_a_parameter_set_without_a_disk_is_named(tmp_path, run_snakemake):
    config = {**CONFIG, "study": {"m": [80.0, 90.0]}}
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(config))
    proc = run_snakemake(tmp_path, "--dry-run", configfile=bad, check=False)
    lines = [x for x in (proc.stdout + proc.stderr).splitlines() if "Invalid config" in x]
    assert proc.returncode != 0 and len(lines) == 1, proc.stdout + proc.stderr
    # the study's key, the set's folder and values, and why (90 kg: the disk starts above 820 J)
    assert lines[0].startswith("Invalid config value study: parameter set E820_m90 "), lines[0]
    assert "(energy = 820, m = 90)" in lines[0] and "too low" in lines[0], lines[0]


# --- interrupted runs --------------------------------------------------------------------


def _incomplete_outputs(workdir: Path) -> set[str]:
    """Outputs Snakemake has marked as incomplete (jobs started, not finished)."""
    folder = workdir / ".snakemake" / "incomplete"
    names = set()
    if folder.exists():
        for marker in folder.rglob("*"):
            if marker.is_file() and marker.name != "migration_underway":
                names.add(base64.urlsafe_b64decode(marker.name.encode()).decode())
    return names


def _jobs_planned(
    run, workdir: Path, *args: str, configfile: Path | None = TEST_CONFIG
) -> tuple[dict[str, int], str]:
    proc = run(workdir, "--dry-run", *args, configfile=configfile, check=False)
    out = proc.stdout + proc.stderr
    counts: dict[str, int] = {}
    lines = out.splitlines()
    if "Job stats:" in lines:
        for line in lines[lines.index("Job stats:") + 3 :]:
            parts = line.split()
            if len(parts) != 2 or parts[0] == "total":
                break
            counts[parts[0]] = int(parts[1])
    return counts, out


def test_restart_after_a_killed_atomic_write(tiny_workdir, tmp_path, run_snakemake):
    """A writer killed before its rename leaves only a hidden temp file: not taken as done."""
    workdir = tmp_path / "run"
    shutil.copytree(tiny_workdir, workdir, symlinks=True)
    victim = workdir / CHUNK_FILES[1]
    others = [workdir / path for path in CHUNK_FILES if path != CHUNK_FILES[1]]
    stamps = {p: p.stat().st_mtime_ns for p in others}
    # the state a run killed while writing chunk 001 leaves: no maps.nc yet, no chunk
    # 001, only the writer's hidden temporary file
    (workdir / "results" / "E820" / "maps.nc").unlink()
    data = victim.read_bytes()
    victim.unlink()
    partial = victim.parent / f".{victim.name}.k1ll3d.tmp"
    partial.write_bytes(data[: len(data) // 3])
    planned, out = _jobs_planned(run_snakemake, workdir, "results/E820/maps.nc")
    assert planned == {"sweep_chunk": 1, "merge_maps": 1}, out
    assert "results/E820/chunks/maps_001.nc" in out
    run_snakemake(workdir, "--cores", "2", "results/E820/maps.nc")
    assert not partial.exists()
    assert open_dataset(victim).sizes["alpha"] > 0
    assert {p: p.stat().st_mtime_ns for p in others} == stamps, "finished chunks were redone"
    again = run_snakemake(workdir, "--dry-run", "results/E820/maps.nc")
    assert "Nothing to be done" in again.stdout + again.stderr


def _interrupt_during_a_chunk(workdir, sig, snakemake_command):
    """Start the workflow, send ``sig`` once a chunk is running; the chunk's path (or None)."""
    proc = subprocess.Popen(
        snakemake_command(workdir, "--cores", "1", "results/E820/maps.nc"),
        cwd=workdir,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    running = None
    deadline = time.monotonic() + 300
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            finished = [p for p in CHUNK_FILES if (workdir / p).exists()]
            started = [
                p
                for p in _incomplete_outputs(workdir)
                if p in CHUNK_FILES and not (workdir / p).exists()
            ]
            if finished and started:
                running = started[0]
                break
            time.sleep(0.01)
    finally:
        os.killpg(proc.pid, sig)
        proc.wait(timeout=120)
    return running


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT], ids=["SIGKILL", "SIGINT"])
def test_restart_after_interrupting_a_chunk(tmp_path, sig, run_snakemake, snakemake_command):
    """Interrupt the workflow while a sweep chunk runs; restart; nothing truncated counts."""
    # The chunk caught running may still finish between the check and the signal; then
    # nothing was interrupted, so try again in a fresh folder (a few times at most).
    for attempt in range(3):
        workdir = tmp_path / f"run{attempt}"
        workdir.mkdir()
        running = _interrupt_during_a_chunk(workdir, sig, snakemake_command)
        if running is None:
            pytest.fail("the run ended before a chunk could be interrupted")
        if not (workdir / running).exists():
            break
        # it completed: then it is whole (written under a temporary name, then renamed)
        assert open_dataset(workdir / running).sizes["point"] == N_POINT
        if sig == signal.SIGKILL:
            run_snakemake(workdir, "--unlock")
    else:
        pytest.fail("every interrupted chunk finished before the signal arrived")
    if sig == signal.SIGKILL:
        # a hard kill leaves Snakemake's lock behind; the one documented step is --unlock
        run_snakemake(workdir, "--unlock")
    finished = [workdir / p for p in CHUNK_FILES if (workdir / p).exists() and p != running]
    assert finished
    stamps = {p: p.stat().st_mtime_ns for p in finished}
    target = workdir / running
    # outputs appear only by atomic rename: the interrupted chunk left no file
    assert not target.exists()
    if sig == signal.SIGKILL:
        # The job started and never finished: Snakemake's incomplete marker remains, so
        # even a truncated file at the final name (what a writer without atomic rename
        # would leave) is not taken as done:
        assert running in _incomplete_outputs(workdir)
        target.write_bytes(finished[0].read_bytes()[:512])
        # without --rerun-incomplete Snakemake refuses to go on ...
        _, out = _jobs_planned(
            run_snakemake, workdir, "--workflow-profile", "none", "results/E820/maps.nc"
        )
        assert "IncompleteFilesException" in out and running in out, out
    # ... and with the default profile (rerun-incomplete) it reruns the interrupted chunk
    # and the chunks that had not started, never a finished one
    planned, out = _jobs_planned(run_snakemake, workdir, "results/E820/maps.nc")
    assert running in out
    assert planned.get("sweep_chunk") == N_CHUNKS - len(finished), out
    assert "mesh" not in planned, out
    run_snakemake(workdir, "--cores", "2", "results/E820/maps.nc")
    assert open_dataset(target).sizes["point"] == N_POINT
    assert {p: p.stat().st_mtime_ns for p in finished} == stamps, "finished chunks were redone"
    maps = open_dataset(workdir / "results" / "E820" / "maps.nc")
    np.testing.assert_array_equal(maps["alpha"].values, ALPHAS)
    assert list(workdir.rglob("*.tmp")) == []
