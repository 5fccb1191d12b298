"""End-to-end time of a workflow run from a fresh clone, and its per-rule table.

    python benchmarks/workflow_times.py measure --configfile config/paper.yaml --name paper
    python benchmarks/workflow_times.py summarise results/paper
    python benchmarks/workflow_times.py readme

``measure`` clones the repository's committed HEAD into a temporary folder, creates a
virtual environment and installs the package there (timed apart), then runs
``snakemake -j2 [--configfile ...]`` in the clone (timed: the end-to-end figure) while it
samples the load average of the machine every 10 s. Every rule writes a Snakemake
``benchmark:`` file (wall time, CPU time, peak memory); these are gathered into one table,
written with the run's facts to ``benchmarks/workflow_<name>.json``. The book's performance
page and the README's block between the ``workflow-times`` markers are rendered from those
files only (``readme`` rewrites the block; a test checks that it matches).

``summarise`` prints the table of any results folder whose rules wrote benchmark files.
"""

from __future__ import annotations

import argparse
import csv
import datetime as dt
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import yaml

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
README = REPO / "README.md"
#: Runs shown in the README, in order: (name, what the run computes).
README_RUNS = (
    ("default", "`snakemake -j2` (config/config.yaml)"),
    ("paper", "`snakemake -j2 --configfile config/paper.yaml`"),
)
BEGIN, END = "<!-- workflow-times:start -->", "<!-- workflow-times:end -->"
#: The sweep chunk jobs are many: one row for all of them.
CHUNK_JOB = re.compile(r"^sweep_\d+$")


def results_file(name: str) -> Path:
    """The measured run ``name``: ``benchmarks/workflow_<name>.json``."""
    return HERE / f"workflow_{name}.json"


def kept_results_dir(name: str) -> Path:
    """Results of the run ``name`` kept beside its times (``--copy``): ``benchmarks/<name>_run``."""
    return HERE / f"{name}_run"


def read_benchmarks(results_dir: Path) -> list[dict]:
    """One row per job from the Snakemake benchmark files under ``results_dir``.

    Rows: ``job`` (the file's stem), ``folder`` (its parameter-set folder, or ``""``),
    ``wall_s``, ``cpu_s`` and ``max_rss_mb``.
    """
    rows = []
    for path in sorted(Path(results_dir).rglob("benchmarks/*.tsv")):
        with path.open(newline="") as handle:
            records = list(csv.DictReader(handle, delimiter="\t"))
        if not records:
            continue
        rec = records[-1]  # a repeated benchmark: the last run
        folder = path.parent.parent.relative_to(results_dir)
        rows.append(
            {
                "job": path.stem,
                "folder": "" if str(folder) == "." else str(folder),
                "wall_s": float(rec["s"]),
                "cpu_s": float(rec["cpu_time"]),
                "max_rss_mb": float(rec["max_rss"]) if rec["max_rss"] != "NA" else None,
            }
        )
    return rows


def rule_table(rows: list[dict]) -> list[dict]:
    """Rows grouped by rule: the sweep chunks of a folder become one row.

    Each row: ``rule``, ``folder``, ``jobs``, ``wall_s`` (sum over the jobs), ``wall_max_s``,
    ``cpu_s`` (sum) and ``max_rss_mb`` (max), sorted by decreasing CPU time.
    """
    groups: dict[tuple[str, str], list[dict]] = {}
    for row in rows:
        rule = "sweep_chunk" if CHUNK_JOB.match(row["job"]) else row["job"]
        groups.setdefault((rule, row["folder"]), []).append(row)
    table = []
    for (rule, folder), jobs in groups.items():
        rss = [j["max_rss_mb"] for j in jobs if j["max_rss_mb"] is not None]
        table.append(
            {
                "rule": rule,
                "folder": folder,
                "jobs": len(jobs),
                "wall_s": sum(j["wall_s"] for j in jobs),
                "wall_max_s": max(j["wall_s"] for j in jobs),
                "cpu_s": sum(j["cpu_s"] for j in jobs),
                "max_rss_mb": max(rss) if rss else None,
            }
        )
    return sorted(table, key=lambda row: -row["cpu_s"])


def markdown_table(table: list[dict]) -> str:
    """The per-rule table as Markdown (times in s, memory in MB)."""
    lines = [
        "| rule | folder | jobs | wall time [s] | CPU time [s] | peak memory [MB] |",
        "|---|---|---:|---:|---:|---:|",
    ]
    for row in table:
        rss = f"{row['max_rss_mb']:.0f}" if row["max_rss_mb"] is not None else "–"
        lines.append(
            f"| {row['rule']} | {row['folder'] or '–'} | {row['jobs']} | {row['wall_s']:.1f} "
            f"| {row['cpu_s']:.1f} | {rss} |"
        )
    return "\n".join(lines)


_DATE = re.compile(r"^\[(\w{3} \w{3} +\d+ \d\d:\d\d:\d\d \d{4})\]$")
_RULE = re.compile(r"^(?:local)?rule (\w+):$")
_JOBID = re.compile(r"^\s+jobid: (\d+)$")
_WILDCARDS = re.compile(r"^\s+wildcards: (.*)$")
_FINISHED = re.compile(r"^Finished jobid: (\d+) \(Rule: (\w+)\)$")


def job_timeline(log_text: str) -> list[dict]:
    """When each job ran, from a Snakemake log: its start and end [s after the first job].

    Snakemake prints a ``[date]`` line before each job it starts and before each
    ``Finished jobid: N`` line; the times have a resolution of 1 s. Rows (in start order):
    ``rule``, ``jobid``, ``wildcards``, ``start_s``, ``end_s`` (None if the job never
    finished); the ``all`` target is left out.
    """
    now, pending, jobs = None, None, {}
    for line in log_text.splitlines():
        if m := _DATE.match(line):
            # a new block: a job's start, or the end of one
            now, pending = dt.datetime.strptime(m.group(1), "%a %b %d %H:%M:%S %Y"), None
        elif (m := _RULE.match(line)) and now is not None:
            pending = {"rule": m.group(1), "start": now, "wildcards": ""}
        elif pending is not None and (m := _WILDCARDS.match(line)):
            pending["wildcards"] = m.group(1)
        elif pending is not None and (m := _JOBID.match(line)):
            jobs[int(m.group(1))] = pending
        elif (m := _FINISHED.match(line)) and int(m.group(1)) in jobs:
            jobs[int(m.group(1))]["end"] = now
    if not jobs:
        return []
    origin = min(job["start"] for job in jobs.values())
    rows = [
        {
            "rule": job["rule"],
            "jobid": jobid,
            "wildcards": job["wildcards"],
            "start_s": (job["start"] - origin).total_seconds(),
            "end_s": (job["end"] - origin).total_seconds() if "end" in job else None,
        }
        for jobid, job in jobs.items()
        if job["rule"] != "all"
    ]
    return sorted(rows, key=lambda row: (row["start_s"], row["jobid"]))


def run_settings(clone: Path, configfile: str | None) -> dict:
    """What a run computes, from its configs: energies, book energy, mesh and angle grid."""
    config = yaml.safe_load((clone / "config/config.yaml").read_text())
    if configfile:
        for key, value in (yaml.safe_load((clone / configfile).read_text()) or {}).items():
            if isinstance(value, dict) and isinstance(config.get(key), dict):
                config[key] = {**config[key], **value}
            else:
                config[key] = value
    return {
        "energies": [float(e) for e in config["energies"]],
        "book_energy": float(config["book_energy"]),
        "n_vertices": int(config["mesh"]["n_vertices"]),
        "alpha_count": int(config["alpha"]["count"]),
        "study": config.get("study"),
    }


class LoadSampler:
    """The 1-minute load average, sampled every ``every`` seconds in a thread."""

    def __init__(self, every: float = 10.0):
        self.every, self.samples = every, []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self) -> None:
        while not self._stop.is_set():
            self.samples.append(os.getloadavg()[0])
            self._stop.wait(self.every)

    def __enter__(self) -> LoadSampler:
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()


def _timed(cmd: list[str], cwd: Path, log: Path, env: dict | None = None) -> float:
    """Run ``cmd`` (output to ``log``); its wall time [s]; a failed command stops the script."""
    start = time.perf_counter()
    with log.open("w") as out:
        proc = subprocess.run(cmd, cwd=cwd, stdout=out, stderr=subprocess.STDOUT, env=env)
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed (exit {proc.returncode}); see {log}")
    return time.perf_counter() - start


def _git(*args: str) -> str:
    return subprocess.run(
        ["git", *args], cwd=REPO, check=True, capture_output=True, text=True
    ).stdout.strip()


def measure(configfile: str | None, name: str, cores: int, keep: bool, copy: list[str]) -> dict:
    """Clone HEAD, install, run the workflow, and gather its benchmark files."""
    work = Path(tempfile.mkdtemp(prefix=f"slipgait-{name}-"))
    clone = work / "clone"
    subprocess.run(["git", "clone", "-q", str(REPO), str(clone)], check=True)
    install = _timed([sys.executable, "-m", "venv", ".venv"], clone, work / "venv.log") + _timed(
        [str(clone / ".venv/bin/pip"), "install", "-q", "-e", "."], clone, work / "pip.log"
    )
    cmd = ["snakemake", f"-j{cores}"] + (["--configfile", configfile] if configfile else [])
    env = dict(os.environ, PATH=f"{clone / '.venv/bin'}{os.pathsep}{os.environ['PATH']}")
    with LoadSampler() as load:
        wall = _timed(cmd, clone, work / "snakemake.log", env)
    results = clone / _results_dir(clone, configfile)
    table = rule_table(read_benchmarks(results))
    timeline = job_timeline((work / "snakemake.log").read_text(errors="replace"))
    record = {
        "name": name,
        "command": " ".join(cmd),
        "commit": _git("rev-parse", "HEAD"),
        "date_utc": dt.datetime.now(dt.UTC).strftime("%Y-%m-%d %H:%M"),
        "cores": os.cpu_count(),
        "jobs": cores,
        "install_s": install,
        "wall_s": wall,
        "cpu_s": sum(row["cpu_s"] for row in table),
        "load_average": {"samples": load.samples, "mean": _mean(load.samples)},
        "computes": run_settings(clone, configfile),
        "rules": table,
        "timeline": timeline,
        "method": (
            "fresh git clone of the committed HEAD, new venv and pip install (install_s), then "
            "the command in the clone (wall_s, from start to exit, numba compiling its cache "
            "included); per-rule wall and CPU times from the rules' Snakemake benchmark files"
        ),
    }
    results_file(name).write_text(json.dumps(record, indent=1) + "\n")
    if copy:
        # results of this run that the book shows beside the default run's (e.g. the claims
        # at the paper's resolution), with the run's provenance inside them
        kept = kept_results_dir(name)
        shutil.rmtree(kept, ignore_errors=True)
        for rel in copy:
            (kept / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(results / rel, kept / rel)
    if not keep:
        shutil.rmtree(work, ignore_errors=True)
    return record


def _mean(values: list[float]) -> float | None:
    return sum(values) / len(values) if values else None


def _results_dir(clone: Path, configfile: str | None) -> str:
    """The results folder a config names (the default config's if it names none)."""
    folder = yaml.safe_load((clone / "config/config.yaml").read_text())["results_dir"]
    if configfile:
        folder = yaml.safe_load((clone / configfile).read_text()).get("results_dir", folder)
    return folder


def readme_block() -> str:
    """The README's block of measured run times, from ``benchmarks/workflow_*.json``."""
    lines = [BEGIN, ""]
    for name, what in README_RUNS:
        path = results_file(name)
        if not path.exists():
            continue
        rec = json.loads(path.read_text())
        several = len({row["folder"] for row in rec["rules"] if row["folder"]}) > 1

        def where(row: dict, several: bool = several) -> str:
            return f" ({row['folder']})" if several and row["folder"] else ""

        top = ", ".join(
            f"{row['rule']}{where(row)} {row['cpu_s']:.0f} s"
            + (f" ({row['jobs']} jobs)" if row["jobs"] > 1 else "")
            for row in rec["rules"][:3]
        )
        computes = rec.get("computes")
        if computes:
            energies = ", ".join(f"{e:g}" for e in computes["energies"])
            what += (
                f" — {energies} J at {computes['n_vertices']:,} mesh vertices × "
                f"{computes['alpha_count']} angles"
            )
        lines.append(
            f"- {what}: **{rec['wall_s'] / 60:.1f} min** end to end from a fresh clone "
            f"({rec['install_s']:.0f} s install before it), {rec['cpu_s'] / 60:.1f} min of CPU "
            f"time on {rec['cores']} cores, mean load {rec['load_average']['mean']:.1f}, "
            f"{rec['date_utc']} UTC, commit {rec['commit'][:7]}; most CPU time: {top}."
        )
    lines += ["", END]
    return "\n".join(lines)


def write_readme() -> None:
    """Rewrite the README's block between the workflow-times markers."""
    text = README.read_text()
    start, stop = text.index(BEGIN), text.index(END) + len(END)
    README.write_text(text[:start] + readme_block() + text[stop:])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("measure", help="time a fresh clone's run of the workflow")
    run.add_argument("--configfile", default=None, help="config file, relative to the clone")
    run.add_argument("--name", required=True, help="name of the run: workflow_<name>.json")
    run.add_argument("--cores", type=int, default=2, help="snakemake -j (default 2)")
    run.add_argument("--keep", action="store_true", help="keep the clone and its results")
    run.add_argument(
        "--copy",
        action="append",
        default=[],
        help="a result file (relative to the results folder) to keep in benchmarks/<name>_run/",
    )
    show = sub.add_parser("summarise", help="print the per-rule table of a results folder")
    show.add_argument("results_dir", type=Path)
    sub.add_parser("readme", help="rewrite README.md's block of measured run times")
    args = parser.parse_args(argv)
    if args.command == "measure":
        rec = measure(args.configfile, args.name, args.cores, args.keep, args.copy)
        print(f"{rec['command']}: {rec['wall_s']:.0f} s end to end")
        print(markdown_table(rec["rules"]))
    elif args.command == "summarise":
        if not args.results_dir.is_dir():
            raise SystemExit(f"no results folder {str(args.results_dir)!r}")
        print(markdown_table(rule_table(read_benchmarks(args.results_dir))))
    else:
        write_readme()
    return 0


if __name__ == "__main__":
    sys.exit(main())
