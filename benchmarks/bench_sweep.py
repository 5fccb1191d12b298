"""Benchmark: maps per second of ``slipgait.sweep`` against a SciPy baseline, in one run.

Usage::

    python benchmarks/bench_sweep.py [--points 3000] [--alphas 100] [--baseline-maps 200]

Both methods get the same random workload: points uniform in the energy disk at
820 J and angles on a grid in [55, 90] degrees (the paper's kind of sweep). The
SciPy baseline (``scipy_baseline.py``: ``solve_ivp`` DOP853, rtol 1e-11, terminal
events) runs on a random subset of the same (point, angle) pairs. Results go to
``benchmarks/results.json`` and are printed; speed is a ratio measured in this
run, never an absolute claim.
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import os
import platform
import sys
import time
from pathlib import Path

import numba
import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from scipy_baseline import baseline_step  # noqa: E402

import slipgait  # noqa: E402

PAPER_MAPS = 65896 * 400 * 2


def workload(params, n_points, n_alphas, seed=0):
    rng = np.random.default_rng(seed)
    rho = params.L * np.sqrt(rng.uniform(0, 1, n_points))
    phi = rng.uniform(0, 2 * np.pi, n_points)
    r, vy = params.from_hat(rho * np.cos(phi), rho * np.sin(phi))
    return r, vy, np.linspace(55.0, 90.0, n_alphas)


def best_of(fn, repeats):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=3000)
    ap.add_argument("--alphas", type=int, default=100)
    ap.add_argument("--baseline-maps", type=int, default=200)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", default=str(Path(__file__).with_name("results.json")))
    args = ap.parse_args()

    params = slipgait.Params()
    r, vy, alphas = workload(params, args.points, args.alphas)
    n_maps = 2 * r.size * alphas.size
    slipgait.sweep(r[:10], vy[:10], alphas[:3], params)  # compile / load the cache

    threads = numba.config.NUMBA_NUM_THREADS
    t_sweep = best_of(lambda: slipgait.sweep(r, vy, alphas, params), args.repeats)
    numba.set_num_threads(1)
    t_sweep_1 = best_of(lambda: slipgait.sweep(r, vy, alphas, params), 1)
    numba.set_num_threads(threads)
    # elementwise maps (no sharing of the first stance between angles)
    rng = np.random.default_rng(1)
    idx_p = rng.integers(0, r.size, 200_000)
    idx_a = rng.integers(0, alphas.size, idx_p.size)
    slipgait.step_arrays("R", r[:4], vy[:4], alphas[:4], params)
    slipgait.step_arrays("W", r[:4], vy[:4], alphas[:4], params)

    def elementwise():
        slipgait.step_arrays("R", r[idx_p], vy[idx_p], alphas[idx_a], params)
        slipgait.step_arrays("W", r[idx_p], vy[idx_p], alphas[idx_a], params)

    t_elem = best_of(elementwise, args.repeats)

    # SciPy baseline on a subset of the same pairs; check the outcomes agree
    sel = rng.choice(r.size * alphas.size, args.baseline_maps // 2, replace=False)
    ref = slipgait.sweep(r, vy, alphas, params)
    agree = 0
    t0 = time.perf_counter()
    for flat in sel:
        i, j = divmod(int(flat), r.size)
        for fam in ("R", "D"):
            name, *_ = baseline_step(fam, r[j], vy[j], alphas[i])
            agree += name == slipgait.OUTCOME_NAMES[ref[f"{fam}_outcome"][i, j]]
    t_scipy = time.perf_counter() - t0
    n_scipy = 2 * sel.size

    rate_sweep = n_maps / t_sweep
    rate_scipy = n_scipy / t_scipy
    result = {
        "maps_per_second": {
            "slipgait": rate_sweep,
            "slipgait_one_thread": n_maps / t_sweep_1,
            "slipgait_elementwise": 2 * idx_p.size / t_elem,
            "scipy": rate_scipy,
        },
        "speedup": rate_sweep / rate_scipy,
        "speedup_one_thread": (n_maps / t_sweep_1) / rate_scipy,
        "speedup_elementwise": (2 * idx_p.size / t_elem) / rate_scipy,
        "paper_sweep_maps": PAPER_MAPS,
        "paper_sweep_seconds": PAPER_MAPS / rate_sweep,
        "outcome_agreement": agree / n_scipy,
        "workload": {
            "points": int(r.size),
            "alphas": int(alphas.size),
            "energy": 820.0,
            "scipy_maps": n_scipy,
            "scipy_rtol": 1e-11,
        },
        "threads": threads,
        "command": "python benchmarks/bench_sweep.py " + " ".join(sys.argv[1:]),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, Python "
        f"{platform.python_version()}, numba {numba.__version__}",
        "date": dt.datetime.now(dt.UTC).strftime("%Y-%m-%d"),
    }
    Path(args.out).write_text(json.dumps(result, indent=2) + "\n")
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
