"""Shared pieces of the benchmarks: the workload, timing statistics and the machine record.

Every benchmark draws its (point, angle) pairs from :func:`workload`, so that
slipgait and the SciPy baselines are timed and checked on the same maps, and
states its spread with :func:`spread` (median and interquartile range over
repeats) and :func:`bootstrap_mean_ci` (the sampling error of a mean over maps).
"""

from __future__ import annotations

import datetime as dt
import os
import platform
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numba
import numpy as np

import slipgait

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
#: The book's energy [J]; every benchmark runs at it.
ENERGY = 820.0
#: Angles of attack of the workload [degree], the paper's range of interest.
ALPHA_RANGE = (55.0, 90.0)


@dataclass(frozen=True)
class Workload:
    """A sweep grid and a random subset of its (point, angle) pairs.

    Attributes
    ----------
    r, vy : ndarray (n_point,)
        Section points [m, m/s], uniform in the energy disk.
    alphas : ndarray (n_alpha,)
        Angles of attack of the grid [degree].
    pair_point, pair_alpha : ndarray (n_pair,)
        Indices into the grid of the pairs every method is timed and checked on.
    """

    r: np.ndarray
    vy: np.ndarray
    alphas: np.ndarray
    pair_point: np.ndarray
    pair_alpha: np.ndarray

    @property
    def pairs(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(r [m], vy [m/s], alpha [degree]) of the pairs."""
        return self.r[self.pair_point], self.vy[self.pair_point], self.alphas[self.pair_alpha]

    def as_dict(self) -> dict:
        return {
            "energy_J": ENERGY,
            "grid_points": int(self.r.size),
            "grid_alphas": int(self.alphas.size),
            "alpha_range_deg": list(ALPHA_RANGE),
            "pairs": int(self.pair_point.size),
            "points": "uniform in the energy disk (area), numpy default_rng",
        }


def workload(n_points: int, n_alphas: int, n_pairs: int, seed: int = 0) -> Workload:
    """Points uniform in the energy disk at :data:`ENERGY`, angles on a grid, random pairs."""
    params = slipgait.Params(energy=ENERGY)
    rng = np.random.default_rng(seed)
    rho = params.L * np.sqrt(rng.uniform(0.0, 1.0, n_points))
    phi = rng.uniform(0.0, 2.0 * np.pi, n_points)
    r, vy = params.from_hat(rho * np.cos(phi), rho * np.sin(phi))
    alphas = np.linspace(*ALPHA_RANGE, n_alphas)
    flat = rng.choice(n_points * n_alphas, size=min(n_pairs, n_points * n_alphas), replace=False)
    pair_alpha, pair_point = np.divmod(flat, n_points)
    return Workload(np.asarray(r), np.asarray(vy), alphas, pair_point, pair_alpha)


def spread(values) -> dict:
    """Median, quartiles and relative IQR of repeated measurements."""
    v = np.asarray(values, dtype=float)
    q1, med, q3 = np.percentile(v, [25, 50, 75])
    return {
        "median": float(med),
        "q1": float(q1),
        "q3": float(q3),
        "iqr_rel": float((q3 - q1) / med) if med > 0 else float("nan"),
        "repeats": int(v.size),
        "values": [float(x) for x in v],
    }


def bootstrap_mean_ci(per_item, n_boot: int = 2000, seed: int = 1) -> dict:
    """Mean of ``per_item`` with a 95 % bootstrap interval (resampling the items)."""
    x = np.asarray(per_item, dtype=float)
    rng = np.random.default_rng(seed)
    means = x[rng.integers(0, x.size, (n_boot, x.size))].mean(axis=1)
    lo, hi = np.percentile(means, [2.5, 97.5])
    mean = float(x.mean())
    return {
        "mean": mean,
        "ci95": [float(lo), float(hi)],
        "ci95_half_width_rel": float((hi - lo) / 2 / mean) if mean > 0 else float("nan"),
        "n": int(x.size),
    }


def repeat_timing(fn: Callable[[], object], repeats: int, clock: str = "cpu") -> list[float]:
    """Times [s] of ``repeats`` calls of ``fn``: process CPU time, or wall time.

    On one thread the CPU time is the cost on one core, and it does not grow when
    other processes share the cores (the wall time does, by whatever they take);
    with two threads only the wall time says how long it took.
    """
    read = time.process_time if clock == "cpu" else time.perf_counter
    times = []
    for _ in range(repeats):
        t = read()
        fn()
        times.append(read() - t)
    return times


def load_average() -> list[float]:
    """The 1, 5 and 15 minute load averages (what else ran on the machine)."""
    return [float(x) for x in os.getloadavg()]


def machine() -> dict:
    """What the numbers were measured on."""
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import scipy

    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "numba": numba.__version__,
        "scipy": scipy.__version__,
        "slipgait": slipgait.__version__,
        "numba_threads_available": numba.config.NUMBA_NUM_THREADS,
        "date_utc": dt.datetime.now(dt.UTC).strftime("%Y-%m-%d %H:%M"),
    }
