"""The benchmark: slipgait against the SciPy baselines, like for like, in one run.

Usage (from the repository root)::

    python benchmarks/bench_sweep.py            # the full run (about 15 min on 2 cores)
    python benchmarks/bench_sweep.py --quick    # small sizes, to try it out

What it measures, all in this one run, on the same (point, angle) pairs
(points uniform in the energy disk at 820 J, angles in [55, 90] degrees):

1. Work-precision (``work_precision.py``): time per map on one core against the
   accuracy achieved in (r, vy) on the section, for slipgait's ``sweep`` and
   ``step_arrays`` and SciPy ``solve_ivp`` DOP853, RK45 and LSODA; for each target
   accuracy 1e-6 ... 1e-10 the loosest scanned tolerance that reaches it.
2. The headline at an accuracy of 1e-8: sweep and one map at a time, on one
   thread and on two, against SciPy DOP853 on one core (repeated: median, IQR;
   SciPy's mean over maps with a bootstrap interval).
3. Where the baseline is wrong (``baseline_errors.py``): the maps, and why.
4. The cost model (``cost_model.py``): counts per map and where the time goes.
5. The fixed cost of the command line (``cli_cost.py``).

Writes ``benchmarks/results.json``, ``work_precision.png``, ``work_precision.csv``,
``cost_model.png`` and ``baseline_errors.csv``. Speed is always a ratio measured in
this run, never an absolute claim.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import numba
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import baseline_errors  # noqa: E402
import cli_cost  # noqa: E402
import cost_model  # noqa: E402
import report  # noqa: E402
import work_precision as wp  # noqa: E402
from common import HERE, bootstrap_mean_ci, load_average, machine, spread, workload  # noqa: E402

import slipgait  # noqa: E402

PAPER_MAPS = 65896 * 400 * 2
HEADLINE_ACCURACY = 1e-8

FULL = dict(
    points=300,
    alphas=400,
    pairs=800,
    scan_repeats=1,
    sg_scan_repeats=2,
    repeats=5,
    elem_maps=100_000,
    headline_pairs=2500,
    scipy_repeats=2,
    count_pairs=300,
    count_points=16,
    cli_repeats=7,
)
QUICK = dict(
    points=60,
    alphas=100,
    pairs=60,
    scan_repeats=1,
    sg_scan_repeats=1,
    repeats=2,
    elem_maps=20_000,
    headline_pairs=200,
    scipy_repeats=1,
    count_pairs=30,
    count_points=3,
    cli_repeats=2,
)


def scans(wl, ref, margin, sizes) -> dict:
    """Tolerance scans of every method; rows from loose to tight."""
    out = {
        "slipgait": wp.scan_slipgait(
            wl,
            ref,
            margin,
            wp.rtol_grid(1e-4, 1e-13, 2),
            sizes["sg_scan_repeats"],
            sizes["elem_maps"] // 4,
        )
    }
    # down to where each reaches 1e-10 (the error of RK45 is ~7 rtol, of LSODA ~30 rtol)
    grids = {"DOP853": (1e-4, 1e-12), "RK45": (1e-4, 1e-11), "LSODA": (1e-4, 1e-12)}
    for method in wp.SCIPY_METHODS:
        print(f"scan SciPy {method}")
        out[method] = wp.scan_scipy(
            wl, ref, margin, method, wp.rtol_grid(*grids[method], 2), sizes["scan_repeats"]
        )
    return out


def curves_and_table(scan: dict) -> tuple[dict, list[dict], dict]:
    """Figure curves, the work-precision table and the picks per target."""
    getters = {
        "slipgait_sweep": (scan["slipgait"], lambda row: row["sweep"]),
        "slipgait_elementwise": (scan["slipgait"], lambda row: row["elementwise"]),
    }
    for method in wp.SCIPY_METHODS:
        getters[f"scipy_{method}"] = (scan[method], None)
    curves, picks, table = {}, {}, []
    for key, (rows, get) in getters.items():
        g = get or (lambda row: row)
        curves[key] = [
            {
                "rtol": row["rtol"],
                "error_max": g(row)["error"]["max"],
                "error_p99": g(row)["error"]["p99"],
                "outcome_disagreements": g(row)["error"]["outcome_disagreements"],
                "time_per_map_s": g(row)["time_per_map_s"]["median"],
                "time_iqr_rel": g(row)["time_per_map_s"]["iqr_rel"],
                "solve_ivp_raised": row.get("solve_ivp_raised", 0),
            }
            for row in rows
        ]
        picks[key] = {f"{t:.0e}": wp.at_accuracy(rows, t, get) for t in wp.TARGETS}
    for t in wp.TARGETS:
        ref_pick = picks["slipgait_sweep"][f"{t:.0e}"]
        for key, by_target in picks.items():
            pick = by_target[f"{t:.0e}"]
            if pick is None:
                continue
            table.append(
                {
                    "target_accuracy": t,
                    "method": key,
                    "rtol": pick["rtol"],
                    "achieved_max_error": pick["achieved_max_error"],
                    "time_per_map_us": pick["time_per_map_s"] * 1e6,
                    "time_iqr_rel": pick["time_per_map_iqr_rel"],
                    "time_ci95_half_width_rel": pick["time_per_map_ci95_half_width_rel"],
                    "time_per_map_interpolated_us": pick["time_per_map_interpolated_s"] * 1e6,
                    "outcome_disagreements": pick["outcome_disagreements"],
                    "ratio_to_sweep": pick["time_per_map_s"] / ref_pick["time_per_map_s"]
                    if ref_pick
                    else float("nan"),
                }
            )
    return curves, table, picks


def headline(wl, picks, sizes) -> dict:
    """Sweep and elementwise at the 1e-8 tolerance, 1 and 2 threads, against SciPy DOP853."""
    key = f"{HEADLINE_ACCURACY:.0e}"
    sg, sp = picks["slipgait_sweep"][key], picks["scipy_DOP853"][key]
    el = picks["slipgait_elementwise"][key]
    tol = wp.tolerances(sg["rtol"])
    tol_el = wp.tolerances(el["rtol"])
    rows = {}
    for threads in (1, 2):
        t = wp.slipgait_times(wl, tol, sizes["repeats"], threads, sizes["elem_maps"])
        t_el = t
        if tol_el != tol:
            t_el = wp.slipgait_times(wl, tol_el, sizes["repeats"], threads, sizes["elem_maps"])
        rows[f"{threads}_threads"] = {"sweep": t["sweep"], "elementwise": t_el["elementwise"]}
        if threads > 1:  # wall time above; the CPU time of the same runs too
            rows[f"{threads}_threads"]["cpu"] = {
                "sweep": t["sweep_cpu"],
                "elementwise": t_el["elementwise_cpu"],
            }
    # SciPy on every pair of the workload (more than the scan's) for a tight mean
    _, times = wp.scipy_results(wl, "DOP853", sp["rtol"], sizes["scipy_repeats"])
    scipy_boot = bootstrap_mean_ci(np.median(times, axis=0).ravel())
    scipy_t = spread(times.reshape(times.shape[0], -1).mean(axis=1))
    out = {
        "pairs": int(wl.pair_point.size),
        "scipy_maps": int(times[0].size),
        "accuracy": HEADLINE_ACCURACY,
        "slipgait_sweep_rtol": sg["rtol"],
        "slipgait_elementwise_rtol": el["rtol"],
        "scipy_dop853_rtol": sp["rtol"],
        "scipy_time_per_map_s": scipy_t,
        "scipy_time_per_map_bootstrap_s": scipy_boot,
        "slipgait": rows,
        "ratios": {},
        "target_ratio": 300.0,
    }
    for threads, row in rows.items():
        for kind, spr in ((k, v) for k, v in row.items() if k != "cpu"):
            ratio = scipy_t["median"] / spr["median"]
            lo = scipy_boot["ci95"][0] / spr["q3"]
            hi = scipy_boot["ci95"][1] / spr["q1"]
            out["ratios"][f"{kind}_{threads}"] = {"ratio": ratio, "range": [lo, hi]}
    r1 = out["ratios"]["sweep_1_threads"]["ratio"]
    out["target_met_per_core"] = bool(r1 >= 300.0)
    out["target_shortfall_factor"] = float(300.0 / r1) if r1 < 300.0 else 1.0
    return out


def default_rates(wl, sizes) -> dict:
    """Maps per second at the default tolerances (what the workflow runs), as before."""
    tol = slipgait.Tolerances()
    repeats = max(1, sizes["repeats"] // 2)
    two = wp.slipgait_times(wl, tol, repeats, 2, sizes["elem_maps"])
    one = wp.slipgait_times(wl, tol, repeats, 1, sizes["elem_maps"])
    return {
        "slipgait": 1.0 / two["sweep"]["median"],
        "slipgait_one_thread": 1.0 / one["sweep"]["median"],
        "slipgait_elementwise": 1.0 / two["elementwise"]["median"],
        "slipgait_elementwise_one_thread": 1.0 / one["elementwise"]["median"],
    }


def cost(wl, picks, sizes) -> dict:
    """Counts (no JIT) and unit costs (jitted) at the headline tolerance, on a subset."""
    rtol = picks["slipgait_sweep"][f"{HEADLINE_ACCURACY:.0e}"]["rtol"]
    tol = wp.tolerances(rtol)
    n, npts = sizes["count_pairs"], sizes["count_points"]
    r, vy, a = (x[:n] for x in wl.pairs)
    gr, gv, ga = wl.r[:npts], wl.vy[:npts], wl.alphas
    counts = cost_model.count_in_subprocess(r, vy, a, gr, gv, ga, tol.rtol, tol.atol)
    units = cost_model.unit_costs()
    reps = max(1, sizes["elem_maps"] // (4 * n))
    old = numba.get_num_threads()
    numba.set_num_threads(1)
    measured = {}
    try:
        for fam, gait in (("R", "R"), ("D", "W")):
            rt, vt, at = np.tile(r, reps), np.tile(vy, reps), np.tile(a, reps)

            def elementwise(g=gait, rt=rt, vt=vt, at=at):
                slipgait.step_arrays(g, rt, vt, at, tol=tol)

            def sweep(f=fam):
                slipgait.sweep(gr, gv, ga, tol=tol, families=(f,))

            t = spread(wp.repeat_timing(elementwise, sizes["repeats"]))
            measured[f"elementwise_{fam}"] = t["median"] / rt.size
            t = spread(wp.repeat_timing(sweep, sizes["repeats"]))
            measured[f"sweep_{fam}"] = t["median"] / (gr.size * ga.size)
    finally:
        numba.set_num_threads(old)
    maps = {k: cost_model.model_time(counts[k]["per_map"], units, measured[k]) for k in measured}
    for k in maps:
        maps[k]["counted_maps"] = counts[k]["maps"]
    return {
        "rtol": rtol,
        "atol": tol.atol,
        "unit_costs_s": units,
        "maps": maps,
        "method": cost_model.__doc__.strip().split("\n\n")[0].replace("\n", " "),
        "pairs_counted": int(r.size),
        "sweep_grid_counted": [int(gr.size), int(ga.size)],
    }


def guarded(fn):
    """``fn()``, or a record of its failure: one part failing keeps the others' results."""
    try:
        return fn()
    except Exception as exc:  # reported in the results, not hidden
        print(f"failed: {exc!r}", file=sys.stderr)
        return {"failed": repr(exc)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small sizes, to try it out")
    ap.add_argument("--skip-cli", action="store_true", help="do not time the command line")
    ap.add_argument("--out", default=str(HERE / "results.json"))
    args = ap.parse_args()
    sizes = QUICK if args.quick else FULL
    out_dir = Path(args.out).parent
    wl = workload(sizes["points"], sizes["alphas"], sizes["headline_pairs"])
    # the scans use the first pairs of the headline's
    n = sizes["pairs"]
    wl_scan = dataclasses.replace(wl, pair_point=wl.pair_point[:n], pair_alpha=wl.pair_alpha[:n])
    slipgait.sweep(wl.r[:4], wl.vy[:4], wl.alphas[:3])  # compile / load the cache
    loads = [load_average()]
    print("reference")
    ref, margin, _ = wp.reference_results(wl_scan)
    scan = scans(wl_scan, ref, margin, sizes)
    loads.append(load_average())
    curves, table, picks = curves_and_table(scan)
    print("headline")
    head = headline(wl, picks, sizes)
    rates = default_rates(wl, sizes)
    loads.append(load_average())
    print("baseline errors")
    errors = guarded(
        lambda: {
            "scipy_rtol_1e-11": baseline_errors.disagreements(wl, 1e-11),
            "scipy_rtol_at_1e-8": baseline_errors.disagreements(wl, head["scipy_dop853_rtol"]),
        }
    )
    print("cost model")
    costs = guarded(lambda: cost(wl_scan, picks, sizes))
    loads.append(load_average())
    cli = None if args.skip_cli else guarded(lambda: cli_cost.measure(sizes["cli_repeats"]))
    loads.append(load_average())
    result = assemble(
        wl_scan, sizes, scan, curves, table, picks, head, rates, errors, costs, cli, loads
    )
    write_outputs(result, table, errors, out_dir, Path(args.out))
    print(
        json.dumps(
            {k: result[k] for k in ("speedup", "speedup_elementwise", "maps_per_second")}, indent=2
        )
    )
    return 0


def assemble(wl, sizes, scan, curves, table, picks, head, rates, errors, costs, cli, loads):
    """The results record: new sections, and the keys older readers of the file use."""
    m = machine()
    scipy_rate = 1.0 / head["scipy_time_per_map_s"]["median"]
    rates = dict(rates, scipy=scipy_rate)
    floor = {
        "slipgait_rtol_1e-13_vs_reference": scan["slipgait"][-1]["sweep"]["error"]["max"],
        "note": "agreement of slipgait at rtol 1e-13 with the reference: an upper bound of "
        "the reference's own error, far below the accuracies compared",
    }
    return {
        "maps_per_second": rates,
        "speedup": head["ratios"]["sweep_1_threads"]["ratio"],
        "speedup_elementwise": head["ratios"]["elementwise_1_threads"]["ratio"],
        "speedup_two_threads": head["ratios"]["sweep_2_threads"]["ratio"],
        "speedup_definition": "SciPy solve_ivp DOP853 time per map / slipgait sweep time per "
        "map on one thread, each at the loosest scanned rtol reaching a max error of 1e-8 in "
        "(r, vy) on the same (point, angle) pairs",
        "paper_sweep_maps": PAPER_MAPS,
        "paper_sweep_seconds": PAPER_MAPS / rates["slipgait"],
        "paper_sweep_note": "default tolerances, 2 threads, the benchmark's sweep rate "
        "(wall time, so it includes whatever else ran on the machine)",
        "paper_sweep_cpu_seconds_one_core": PAPER_MAPS / rates["slipgait_one_thread"],
        "clock": "one thread and SciPy: process CPU time (time.process_time); two threads: "
        "wall time (time.perf_counter), with the CPU time recorded beside it",
        "headline": head,
        "work_precision": {
            "targets": list(wp.TARGETS),
            "curves": curves,
            "table": table,
            "reference": {
                "rtol": wp.REF_RTOL,
                "atol": wp.REF_ATOL,
                "margin": wp.MARGIN,
                "floor": floor,
            },
            "picks": picks,
        },
        "baseline_errors": errors,
        "cost_model": costs,
        "cli": cli,
        "workload": dict(wl.as_dict(), sizes=sizes),
        "load_average": {"samples": loads, "during": [max(x[0] for x in loads)]},
        "threads": numba.config.NUMBA_NUM_THREADS,
        "command": "python benchmarks/bench_sweep.py " + " ".join(sys.argv[1:]),
        "machine": f"{m['cpu']}, {m['cores']} cores, Python {m['python']}, numba {m['numba']}, "
        f"SciPy {m['scipy']}",
        "machine_details": m,
        "date": m["date_utc"][:10],
    }


def write_outputs(result, table, errors, out_dir: Path, out: Path) -> None:
    """results.json, the CSV tables and the figures."""
    out.write_text(json.dumps(result, indent=1, default=float) + "\n")
    report.write_table(table, out_dir / "work_precision.csv")
    if "failed" not in errors:
        rows = [
            dict(r, scipy_rtol=e["scipy_rtol"]) for e in errors.values() for r in e["maps_listed"]
        ]
        if rows:
            report.write_table(rows, out_dir / "baseline_errors.csv")
    report.work_precision_figure(result, out_dir / "work_precision.png")
    if "failed" not in result["cost_model"]:
        report.cost_figure(result, out_dir / "cost_model.png")


if __name__ == "__main__":
    sys.exit(main())
