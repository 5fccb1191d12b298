"""Shared test fixtures.

- ``tests/`` is on ``sys.path`` so that ``tests/reference.py`` (the independent SciPy
  reference) imports as ``reference``.
- ``tiny_run`` / ``tiny_workdir`` / ``tiny_results`` (session scope) run the whole
  Snakemake workflow once, end to end, on the tiny config ``config/test.yaml`` in a
  temporary working directory; every test needing workflow outputs (workflow, regions,
  book) shares that one run. ``run_snakemake`` / ``snakemake_command`` let tests run the
  workflow themselves.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

_TESTS = str(Path(__file__).resolve().parent)
if _TESTS not in sys.path:
    sys.path.insert(0, _TESTS)

REPO = Path(__file__).resolve().parents[1]
SNAKEFILE = REPO / "workflow" / "Snakefile"
TEST_CONFIG = REPO / "config" / "test.yaml"

#: Generous limit for one snakemake invocation on the tiny config [s].
SNAKEMAKE_TIMEOUT = 900


def _snakemake_command(
    workdir: Path, *args: str, configfile: Path | None = TEST_CONFIG
) -> list[str]:
    """Command line running this repository's workflow in ``workdir``.

    Uses the Python of the test run (``python -m snakemake``), so the jobs' scripts
    run in the same environment as the tests. ``configfile=None`` passes no
    ``--configfile`` (the workflow then reads ``config/config.yaml`` of ``workdir``).
    """
    command = [sys.executable, "-m", "snakemake", "--snakefile", str(SNAKEFILE)]
    command += ["--directory", str(workdir)]
    if configfile is not None:
        command += ["--configfile", str(configfile)]
    return command + list(args)


def _run_snakemake(
    workdir: Path,
    *args: str,
    configfile: Path | None = TEST_CONFIG,
    check: bool = True,
    timeout: float = SNAKEMAKE_TIMEOUT,
) -> subprocess.CompletedProcess:
    """Run snakemake to completion; with ``check`` fail the test showing its output."""
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.run(
        _snakemake_command(workdir, *args, configfile=configfile),
        cwd=workdir,
        capture_output=True,
        text=True,
        timeout=timeout,
        env=env,
    )
    if check and proc.returncode != 0:
        pytest.fail(
            f"snakemake {' '.join(args)} failed with status {proc.returncode}\n"
            f"--- stdout ---\n{proc.stdout[-5000:]}\n--- stderr ---\n{proc.stderr[-10000:]}"
        )
    return proc


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory) -> tuple[Path, subprocess.CompletedProcess]:
    """The whole workflow run once on config/test.yaml: (working directory, process).

    ``--keep-going`` makes every job that can run do so even if another fails, so
    each stage's outputs can be checked on their own; ``test_workflow_completes``
    checks that the run as a whole succeeded.
    """
    workdir = tmp_path_factory.mktemp("tiny_workflow")
    proc = _run_snakemake(workdir, "--cores", "2", "--keep-going", check=False)
    return workdir, proc


@pytest.fixture(scope="session")
def tiny_workdir(tiny_run) -> Path:
    """Working directory of the tiny end-to-end run."""
    return tiny_run[0]


@pytest.fixture(scope="session")
def tiny_results(tiny_workdir: Path) -> Path:
    """The ``results`` folder of the tiny end-to-end run (holds ``E820/``)."""
    return tiny_workdir / "results"


@pytest.fixture(scope="session")
def run_snakemake():
    """Function running the workflow in a folder to completion (see ``_run_snakemake``)."""
    return _run_snakemake


@pytest.fixture(scope="session")
def snakemake_command():
    """Function giving the workflow's command line (see ``_snakemake_command``)."""
    return _snakemake_command


@pytest.fixture
def mount_tmpfs(tmp_path):
    """Mount a tmpfs of the given size (``mount_tmpfs("16m")``) for the test; needs root, as
    in CI. Every mount is unmounted at teardown (lazily if a process still holds it)."""
    mounted = []

    def mount(size: str) -> Path:
        if os.geteuid() != 0 or shutil.which("mount") is None:
            pytest.skip("mounting a tmpfs needs root (CI runs as root)")
        mnt = tmp_path / f"tmpfs{len(mounted)}"
        mnt.mkdir()
        proc = subprocess.run(
            ["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(mnt)], capture_output=True
        )
        if proc.returncode != 0:
            pytest.skip(f"cannot mount a tmpfs here: {proc.stderr.decode().strip()}")
        mounted.append(mnt)
        return mnt

    yield mount
    for mnt in mounted:
        for _ in range(50):
            if subprocess.run(["umount", str(mnt)], capture_output=True).returncode == 0:
                break
            time.sleep(0.2)
        else:
            subprocess.run(["umount", "-l", str(mnt)], capture_output=True)
