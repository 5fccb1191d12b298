"""Work-precision: time per map against the accuracy achieved on the section, per method.

For every method (slipgait's sweep and its one-map-at-a-time ``step_arrays``,
SciPy ``solve_ivp`` with DOP853, RK45 and LSODA as the baseline of
``scipy_baseline.py`` uses it) the relative tolerance is scanned; at each
tolerance the images (r, vy) of the workload's pairs are compared with a tight
reference (``tests/reference.py``: Cartesian charts, DOP853 at rtol 1e-13), and
the time per map is measured on one core. :func:`at_accuracy` then reads, for
each target accuracy, the loosest scanned tolerance that reaches it.

The error of a map is max(|r - r_ref| [m], |vy - vy_ref| [m/s]); a tolerance
"reaches" an accuracy when the largest error over the compared maps is below it.
Maps are compared where the reference succeeds with a decision margin above
:data:`MARGIN` (no guard within it of zero at a decisive instant) and the method
succeeds too; outcome disagreements are counted apart.
"""

from __future__ import annotations

import math
import sys
import time

import numba
import numpy as np
from common import REPO, Workload, bootstrap_mean_ci, repeat_timing, spread
from scipy_baseline import ATOL_RATIO, baseline_step

import slipgait

sys.path.insert(0, str(REPO / "tests"))
from reference import reference_step  # noqa: E402

#: Tolerances of the reference (Cartesian DOP853 of ``tests/reference.py``).
REF_RTOL, REF_ATOL = 1e-13, 1e-15
#: Maps whose reference decision margin is below this are not compared [m or m/s].
MARGIN = 1e-6
#: Target accuracies in (r, vy) on the section.
TARGETS = (1e-6, 1e-7, 1e-8, 1e-9, 1e-10)
FAMILIES = ("R", "D")
SCIPY_METHODS = ("DOP853", "RK45", "LSODA")


def rtol_grid(loosest: float, tightest: float, per_decade: int) -> list[float]:
    """Relative tolerances from ``loosest`` down to ``tightest``, ``per_decade`` per decade."""
    k0, k1 = round(math.log10(loosest) * per_decade), round(math.log10(tightest) * per_decade)
    return [10.0 ** (k / per_decade) for k in range(k0, k1 - 1, -1)]


def tolerances(rtol: float) -> slipgait.Tolerances:
    """slipgait's tolerances for a scan point: atol in the same ratio as the baseline's."""
    return slipgait.Tolerances(rtol=rtol, atol=rtol * ATOL_RATIO)


# ---------------------------------------------------------------- results of one method


def empty_results(n: int) -> dict:
    """Per-family result arrays for ``n`` pairs: outcome name, label, r', vy'."""
    return {
        fam: {
            "outcome": np.full(n, "", dtype=object),
            "gait": np.full(n, "", dtype=object),
            "r": np.full(n, np.nan),
            "vy": np.full(n, np.nan),
        }
        for fam in FAMILIES
    }


def reference_results(wl: Workload, rtol: float = REF_RTOL, atol: float = REF_ATOL):
    """Reference results of the pairs; returns (arrays as :func:`empty_results`, margins, raw)."""
    r, vy, a = wl.pairs
    res = empty_results(r.size)
    margin = {fam: np.full(r.size, np.nan) for fam in FAMILIES}
    raw = {fam: [] for fam in FAMILIES}
    for fam in FAMILIES:
        for k in range(r.size):
            ref = reference_step(fam, float(r[k]), float(vy[k]), float(a[k]), rtol=rtol, atol=atol)
            raw[fam].append(ref)
            res[fam]["outcome"][k] = ref.outcome_name
            res[fam]["gait"][k] = ref.gait or ""
            res[fam]["r"][k], res[fam]["vy"][k] = ref.r, ref.vy
            margin[fam][k] = ref.margin
    return res, margin, raw


def _fill_from_arrays(dst: dict, out: dict) -> None:
    """Names from codes; the label only where the step succeeded (as the reference has it)."""
    dst["outcome"] = np.array([slipgait.OUTCOME_NAMES[int(c)] for c in out["outcome"]], object)
    labels = [slipgait.GAIT_NAMES[int(g)] for g in out["gait"]]
    dst["gait"] = np.array(
        [g if o == "success" else "" for g, o in zip(labels, dst["outcome"], strict=True)], object
    )
    dst["r"], dst["vy"] = np.asarray(out["r"], float), np.asarray(out["vy"], float)


def slipgait_elementwise_results(wl: Workload, tol: slipgait.Tolerances) -> dict:
    """Results of ``step_arrays`` on the pairs; D is W, or GR where W says wrong_gait."""
    r, vy, a = wl.pairs
    res = empty_results(r.size)
    _fill_from_arrays(res["R"], slipgait.step_arrays("R", r, vy, a, tol=tol))
    w = slipgait.step_arrays("W", r, vy, a, tol=tol)
    gr = slipgait.step_arrays("GR", r, vy, a, tol=tol)
    wrong = w["outcome"] == slipgait.Outcome.WRONG_GAIT
    d = {k: np.where(wrong, gr[k], w[k]) for k in ("outcome", "gait", "r", "vy")}
    _fill_from_arrays(res["D"], d)
    return res


def slipgait_sweep_results(wl: Workload, tol: slipgait.Tolerances) -> tuple[dict, dict]:
    """Results of ``sweep`` on the whole grid, read at the pairs; returns (pairs, grid)."""
    grid = slipgait.sweep(wl.r, wl.vy, wl.alphas, tol=tol)
    res = empty_results(wl.pair_point.size)
    at = (wl.pair_alpha, wl.pair_point)
    for fam in FAMILIES:
        gait = grid["D_gait"][at] if fam == "D" else np.ones(wl.pair_point.size, np.int8)
        out = {"outcome": grid[f"{fam}_outcome"][at], "gait": gait}
        out["r"], out["vy"] = grid[f"{fam}_r"][at], grid[f"{fam}_vy"][at]
        _fill_from_arrays(res[fam], out)
    return res, grid


def scipy_results(wl: Workload, method: str, rtol: float, repeats: int) -> tuple[dict, np.ndarray]:
    """Baseline results of the pairs and each map's time [s] (median over ``repeats``)."""
    r, vy, a = wl.pairs
    res = empty_results(r.size)
    times = np.empty((repeats, len(FAMILIES), r.size))
    for rep in range(repeats):
        for f, fam in enumerate(FAMILIES):
            for k in range(r.size):
                t = time.process_time()  # one core: CPU time (see common.repeat_timing)
                try:
                    name, r1, vy1, label = baseline_step(
                        fam, float(r[k]), float(vy[k]), float(a[k]), rtol=rtol, method=method
                    )
                except ValueError:
                    # LSODA's dense output can disagree with its step ends in sign, and
                    # solve_ivp's event root finder (brentq) then raises
                    name, r1, vy1, label = "solve_ivp_raised", np.nan, np.nan, None
                times[rep, f, k] = time.process_time() - t
                if rep == 0:
                    res[fam]["outcome"][k] = name
                    res[fam]["gait"][k] = (label or "") if name == "success" else ""
                    res[fam]["r"][k], res[fam]["vy"][k] = r1, vy1
    return res, times


# ---------------------------------------------------------------- accuracy


def errors(res: dict, ref: dict, margin: dict) -> dict:
    """Errors of ``res`` against the reference on the comparable maps, and disagreements."""
    errs, mismatched, compared, missing = [], 0, 0, 0
    for fam in FAMILIES:
        comfortable = margin[fam] >= MARGIN
        same = (res[fam]["outcome"] == ref[fam]["outcome"]) & (res[fam]["gait"] == ref[fam]["gait"])
        mismatched += int(np.sum(comfortable & ~same))
        ok = comfortable & same & (ref[fam]["outcome"] == "success")
        compared += int(ok.sum())
        e = np.maximum(
            np.abs(res[fam]["r"][ok] - ref[fam]["r"][ok]),
            np.abs(res[fam]["vy"][ok] - ref[fam]["vy"][ok]),
        )
        missing += int(np.sum(~np.isfinite(e)))
        errs.append(e[np.isfinite(e)])
    e = np.concatenate(errs)
    return {
        "max": float(e.max()) if e.size else float("nan"),
        "p99": float(np.percentile(e, 99)) if e.size else float("nan"),
        "median": float(np.median(e)) if e.size else float("nan"),
        "compared_maps": compared,
        "outcome_disagreements": mismatched,
    }


# ---------------------------------------------------------------- timing


def slipgait_times(wl: Workload, tol, repeats: int, threads: int, elementwise_maps: int) -> dict:
    """Time per map [s] of the sweep (whole grid) and of step_arrays (pairs, tiled).

    One thread: CPU time (the cost on one core); two: wall time, and the CPU time too.
    """
    old = numba.get_num_threads()
    numba.set_num_threads(threads)
    r, vy, a = wl.pairs
    reps = max(1, elementwise_maps // (2 * r.size))
    rt, vt, at = np.tile(r, reps), np.tile(vy, reps), np.tile(a, reps)
    n_sweep, n_elem = 2 * wl.r.size * wl.alphas.size, 2 * rt.size

    def sweep():
        slipgait.sweep(wl.r, wl.vy, wl.alphas, tol=tol)

    def elementwise():
        slipgait.step_arrays("R", rt, vt, at, tol=tol)
        slipgait.step_arrays("W", rt, vt, at, tol=tol)

    clocks = ("cpu",) if threads == 1 else ("wall", "cpu")
    out = {"sweep_maps": n_sweep, "elementwise_maps": n_elem, "threads": threads}
    try:
        for clock in clocks:
            suffix = "" if clock == clocks[0] else f"_{clock}"
            out[f"sweep{suffix}"] = spread(np.array(repeat_timing(sweep, repeats, clock)) / n_sweep)
            t = np.array(repeat_timing(elementwise, repeats, clock)) / n_elem
            out[f"elementwise{suffix}"] = spread(t)
    finally:
        numba.set_num_threads(old)
    out["clock"] = clocks[0]
    return out


def scan_slipgait(wl, ref, margin, rtols, repeats, elementwise_maps) -> list[dict]:
    """Accuracy and one-thread time per map of the sweep and step_arrays at each rtol."""
    rows = []
    for rtol in rtols:
        tol = tolerances(rtol)
        elem = slipgait_elementwise_results(wl, tol)
        swp, _ = slipgait_sweep_results(wl, tol)
        t = slipgait_times(wl, tol, repeats, 1, elementwise_maps)
        rows.append(
            {
                "rtol": rtol,
                "atol": tol.atol,
                "sweep": {"error": errors(swp, ref, margin), "time_per_map_s": t["sweep"]},
                "elementwise": {
                    "error": errors(elem, ref, margin),
                    "time_per_map_s": t["elementwise"],
                },
            }
        )
        print(f"  slipgait rtol {rtol:.1e}: sweep err {rows[-1]['sweep']['error']['max']:.2e}")
    return rows


def scan_scipy(wl, ref, margin, method, rtols, repeats) -> list[dict]:
    """Accuracy and time per map of the SciPy baseline with ``method`` at each rtol."""
    rows = []
    for rtol in rtols:
        res, times = scipy_results(wl, method, rtol, repeats)
        per_map = np.median(times, axis=0).ravel()
        totals = times.reshape(repeats, -1).sum(axis=1) / per_map.size
        rows.append(
            {
                "rtol": rtol,
                "atol": rtol * ATOL_RATIO,
                "error": errors(res, ref, margin),
                "time_per_map_s": spread(totals),
                "time_per_map_bootstrap_s": bootstrap_mean_ci(per_map),
                "solve_ivp_raised": int(
                    sum(np.sum(res[fam]["outcome"] == "solve_ivp_raised") for fam in FAMILIES)
                ),
                "_per_map": per_map,
                "_results": res,
            }
        )
        print(f"  {method} rtol {rtol:.1e}: err {rows[-1]['error']['max']:.2e}")
    return rows


# ---------------------------------------------------------------- reading the curves


def at_accuracy(rows: list[dict], target: float, key=None) -> dict | None:
    """Loosest scanned tolerance whose max error (and every tighter one's) is <= ``target``.

    ``rows`` run from loose to tight; ``key`` picks the (error, time) dicts of a
    row (default: the row itself). Also gives the time interpolated in log-log
    between that tolerance and the next looser one, which misses the target.
    """
    get = key or (lambda row: row)
    # the loosest tolerance from which on every tighter one reaches the target too, so
    # that a loose tolerance that happens to land below it does not count
    first = len(rows)
    while first > 0 and get(rows[first - 1])["error"]["max"] <= target:
        first -= 1
    for k, row in enumerate(rows):
        if k < first:
            continue
        entry = get(row)
        err = entry["error"]["max"]
        t = entry["time_per_map_s"]["median"]
        interp = t
        if k > 0:
            prev = get(rows[k - 1])
            e0, t0 = prev["error"]["max"], prev["time_per_map_s"]["median"]
            if np.isfinite(e0) and e0 > target > 0 and err > 0:
                w = (math.log(target) - math.log(e0)) / (math.log(err) - math.log(e0))
                interp = math.exp(math.log(t0) + w * (math.log(t) - math.log(t0)))
        return {
            "rtol": row["rtol"],
            "achieved_max_error": err,
            "time_per_map_s": t,
            "time_per_map_iqr_rel": entry["time_per_map_s"]["iqr_rel"],
            "time_per_map_interpolated_s": interp,
            "time_per_map_ci95_half_width_rel": entry.get("time_per_map_bootstrap_s", {}).get(
                "ci95_half_width_rel", float("nan")
            ),
            "outcome_disagreements": entry["error"]["outcome_disagreements"],
            "row": k,
        }
    return None
