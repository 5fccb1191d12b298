"""Fixed cost of a ``slipgait`` call: wall time of short commands and the slowest imports.

Each command runs ``repeats`` times in a fresh process after one warm-up run
(which loads, or on a fresh install writes, numba's cache); the median and
quartiles are reported. ``python -X importtime -c "import slipgait.cli"`` gives
the modules with the largest cumulative import time.

The target (issue 9): a warm ``slipgait step`` within about :data:`STEP_TARGET_S`. It is
judged against ``python -c pass`` timed in the same run, so that a loaded machine, which
slows both, shows as such: ``step_warm_minus_startup`` is what slipgait itself costs.

Run alone, ``python benchmarks/cli_cost.py [--repeats N] [--out results.json]`` writes its
record under the key ``cli`` of ``benchmarks/results.json`` and leaves the other keys (the
sweep benchmarks of ``bench_sweep.py``) as they are.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from common import HERE, load_average, spread

BIN = Path(sys.executable).parent
#: Key of this benchmark's record in results.json.
KEY = "cli"
#: The wall time a warm ``slipgait step`` should stay within [s] (issue 9, item 4).
STEP_TARGET_S = 1.0
#: The command whose fixed cost is the target.
STEP_ARGS = ["step", "W", "--r", "0.98", "--vy", "0.2", "--alpha", "68"]


def _cpu_children() -> float:
    """User + system CPU time [s] of the waited-for child processes so far."""
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def _wall(cmd: list[str], repeats: int) -> dict:
    """Wall time of ``cmd`` (what a user waits), with its CPU time (what load does not inflate)."""
    subprocess.run(cmd, capture_output=True, check=True)  # warm-up: caches, page cache
    times, cpu = [], []
    for _ in range(repeats):
        c = _cpu_children()
        t = time.perf_counter()
        subprocess.run(cmd, capture_output=True, check=True)
        times.append(time.perf_counter() - t)
        cpu.append(_cpu_children() - c)
    return dict(spread(times), cpu=spread(cpu))


def import_offenders(module: str = "slipgait.cli", top: int = 12) -> dict:
    """Largest cumulative import times [s] from ``-X importtime`` (a warm run)."""
    cmd = [sys.executable, "-X", "importtime", "-c", f"import {module}"]
    subprocess.run(cmd, capture_output=True, check=True)
    err = subprocess.run(cmd, capture_output=True, text=True, check=True).stderr
    rows = []
    for line in err.splitlines():
        if not line.startswith("import time:") or "cumulative" in line:
            continue
        self_us, cum_us, name = (x.strip() for x in line.split(":", 1)[1].split("|"))
        rows.append((int(cum_us) * 1e-6, int(self_us) * 1e-6, name))
    total = max((c for c, _, n in rows if n == module), default=float("nan"))
    by_cum = sorted(rows, reverse=True)[:top]
    by_self = sorted(rows, key=lambda row: row[1], reverse=True)[:top]
    return {
        "module": module,
        "total_s": total,
        "top_cumulative": [{"module": n, "cumulative_s": c, "self_s": s} for c, s, n in by_cum],
        "top_self": [{"module": n, "self_s": s, "cumulative_s": c} for c, s, n in by_self],
    }


def measure(repeats: int = 10) -> dict:
    """Wall times of the commands whose fixed cost item 4 is about."""
    exe = str(BIN / "slipgait")
    py = sys.executable
    load_before = load_average()
    record = {
        "python_startup": _wall([py, "-c", "pass"], repeats),
        "import_slipgait": _wall([py, "-c", "import slipgait"], repeats),
        "import_slipgait_cli": _wall([py, "-c", "import slipgait.cli"], repeats),
        "slipgait_help": _wall([exe, "--help"], repeats),
        "slipgait_step_warm": _wall([exe, *STEP_ARGS], repeats),
    }
    step, startup = record["slipgait_step_warm"], record["python_startup"]
    record.update(
        {
            "step_warm_minus_startup": step["median"] - startup["median"],
            "step_target_s": STEP_TARGET_S,
            "step_within_target": bool(step["median"] <= STEP_TARGET_S),
            # CPU time: what the call costs when the machine is not shared
            "step_within_target_cpu": bool(step["cpu"]["median"] <= STEP_TARGET_S),
            "importtime": import_offenders(),
            "importtime_step": import_offenders("slipgait.cli.step"),
            "commands": {
                "python_startup": "python -c pass",
                "slipgait_help": "slipgait --help",
                "slipgait_step_warm": "slipgait " + " ".join(STEP_ARGS),
            },
            "load_average": {"before": load_before, "after": load_average()},
            "method": f"fresh process each run, {repeats} runs after one warm-up; median and "
            "IQR of the wall time, and of the process's CPU time (user + system), which other "
            "work on the machine does not inflate; python -c pass timed in the same run as "
            "the baseline",
        }
    )
    return record


def write_record(record: dict, out: Path, key: str = KEY) -> Path:
    """Put ``record`` under ``key`` of the JSON file ``out``, keeping its other keys.

    Read, modify, write: the file is replaced atomically (a temporary file in its folder,
    then :func:`os.replace`), so a reader never sees half of it.
    """
    data = json.loads(out.read_text()) if out.is_file() else {}
    if not isinstance(data, dict):
        raise ValueError(f"{out} does not hold a JSON object")
    data[key] = record
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(json.dumps(data, indent=1, default=float) + "\n")
        os.replace(tmp, out)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7, help="runs per command (default 7)")
    ap.add_argument("--out", default=str(HERE / "results.json"), help="results file")
    args = ap.parse_args()
    if args.repeats < 1:
        ap.error(f"--repeats must be at least 1, got {args.repeats}")
    record = measure(args.repeats)
    write_record(record, Path(args.out))
    step = record["slipgait_step_warm"]
    print(
        f"warm slipgait step: {step['median']:.2f} s wall, {step['cpu']['median']:.2f} s CPU "
        f"(python -c pass {record['python_startup']['median']:.2f} s; slipgait's own "
        f"{record['step_warm_minus_startup']:.2f} s); target {STEP_TARGET_S:.1f} s wall: "
        f"{'met' if record['step_within_target'] else 'missed'} at load average "
        f"{record['load_average']['before'][0]:.1f}; written to {args.out} [{KEY}]"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
