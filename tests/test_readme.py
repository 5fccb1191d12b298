"""The README's examples run as written, and it needs nothing outside the repository."""

import importlib.util
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def _blocks(language: str) -> list[str]:
    return re.findall(rf"```{language}\n(.*?)```", README, flags=re.S)


def test_python_example_runs(tmp_path):
    (code,) = _blocks("python")
    proc = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=900
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "StepResult(" in proc.stdout


def _console_commands() -> list[tuple[str, str]]:
    """(command, the output line the README shows for it, or '') of the console block."""
    (block,) = _blocks("console")
    lines = block.strip().splitlines()
    pairs = []
    for i, line in enumerate(lines):
        if line.startswith("$ "):
            shown = lines[i + 1] if i + 1 < len(lines) and not lines[i + 1].startswith("$") else ""
            pairs.append((line[2:], shown))
    return pairs


@pytest.mark.parametrize("command,shown", _console_commands(), ids=lambda c: str(c)[:40])
def test_console_examples_run_and_print_what_the_readme_shows(tmp_path, command, shown):
    exe = str(Path(sys.executable).with_name("slipgait"))
    argv = [exe, *command.split()[1:]]
    proc = subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr[-2000:]
    if shown.startswith("{"):
        printed = json.loads(proc.stdout)
        expected = json.loads(shown.replace(", ...}", "}"))
        for key, value in expected.items():
            if isinstance(value, float):
                assert printed[key] == pytest.approx(value, rel=1e-9, abs=1e-12), key
            else:
                assert printed[key] == value, key


def test_readme_needs_nothing_outside_the_repository():
    assert "../" not in README.replace("../.venv", "")


def _workflow_times():
    """benchmarks/workflow_times.py, imported from its path (benchmarks/ is no package)."""
    path = ROOT / "benchmarks" / "workflow_times.py"
    spec = importlib.util.spec_from_file_location("workflow_times", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_readme_run_times_are_the_measured_ones():
    # the block is written by `python benchmarks/workflow_times.py readme` from the measured
    # runs (benchmarks/workflow_*.json): a hand edit or a stale block fails here
    times = _workflow_times()
    text = README
    assert text.count(times.BEGIN) == 1 and text.count(times.END) == 1
    block = text[text.index(times.BEGIN) : text.index(times.END) + len(times.END)]
    assert block == times.readme_block()
    for name, _ in times.README_RUNS:
        assert times.results_file(name).exists(), f"no measured run {name!r}"


SNAKEMAKE_LOG = """\
[Tue Dec 15 11:59:09 2026]
localrule mesh:
    output: results/E820/mesh.nc
    jobid: 3
    wildcards: pset=E820
    priority: 100
Select jobs to execute...
[Tue Dec 15 11:59:09 2026]
localrule transition_example:
    jobid: 18
[Tue Dec 15 11:59:11 2026]
Finished jobid: 3 (Rule: mesh)
1 of 3 steps (33%) done
[Tue Dec 15 11:59:11 2026]
localrule sweep_chunk:
    jobid: 2
    wildcards: pset=E820, chunk=000
[Tue Dec 15 12:00:05 2026]
Finished jobid: 2 (Rule: sweep_chunk)
[Tue Dec 15 12:02:55 2026]
Finished jobid: 18 (Rule: transition_example)
[Tue Dec 15 12:02:55 2026]
localrule all:
    jobid: 0
[Tue Dec 15 12:02:55 2026]
Finished jobid: 0 (Rule: all)
"""


def test_job_timeline_from_a_snakemake_log():
    rows = _workflow_times().job_timeline(SNAKEMAKE_LOG)
    assert [(r["rule"], r["wildcards"], r["start_s"], r["end_s"]) for r in rows] == [
        ("mesh", "pset=E820", 0.0, 2.0),
        ("transition_example", "", 0.0, 226.0),
        ("sweep_chunk", "pset=E820, chunk=000", 2.0, 56.0),
    ]
    # a job still running when the log ends has no end
    cut = SNAKEMAKE_LOG[: SNAKEMAKE_LOG.index("[Tue Dec 15 12:02:55")]
    assert _workflow_times().job_timeline(cut)[1]["end_s"] is None


def test_run_settings_merge_the_configs():
    settings = _workflow_times().run_settings(ROOT, "config/paper.yaml")
    assert settings["energies"] == [820.0] and settings["alpha_count"] == 400
    assert settings["n_vertices"] == 65896
    default = _workflow_times().run_settings(ROOT, None)
    assert default["energies"] != settings["energies"] and default["n_vertices"] < 65896
