"""Fixed cost of a ``slipgait`` call: wall time of short commands and the slowest imports.

Each command runs ``repeats`` times in a fresh process after one warm-up run
(which loads, or on a fresh install writes, numba's cache); the median and
quartiles are reported. ``python -X importtime -c "import slipgait.cli"`` gives
the modules with the largest cumulative import time.
"""

from __future__ import annotations

import resource
import subprocess
import sys
import time
from pathlib import Path

from common import spread

BIN = Path(sys.executable).parent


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
    return {
        "python_startup": _wall([py, "-c", "pass"], repeats),
        "import_slipgait": _wall([py, "-c", "import slipgait"], repeats),
        "import_slipgait_cli": _wall([py, "-c", "import slipgait.cli"], repeats),
        "slipgait_help": _wall([exe, "--help"], repeats),
        "slipgait_step_warm": _wall(
            [exe, "step", "W", "--r", "0.98", "--vy", "0.2", "--alpha", "68"], repeats
        ),
        "importtime": import_offenders(),
        "commands": {
            "slipgait_help": "slipgait --help",
            "slipgait_step_warm": "slipgait step W --r 0.98 --vy 0.2 --alpha 68",
        },
        "method": f"fresh process each run, {repeats} runs after one warm-up; median and IQR of "
        "the wall time, and of the process's CPU time (user + system), which other work on "
        "the machine does not inflate",
    }


if __name__ == "__main__":
    import json

    print(json.dumps(measure(5), indent=1))
