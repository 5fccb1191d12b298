"""Cost model of a map: where the time goes, against the cost of its RHS evaluations alone.

The kernels keep no counters, so they are counted by running the *same code* with
numba's JIT switched off (``NUMBA_DISABLE_JIT=1``, in a subprocess: the kernels
are then plain Python functions) and wrapping the functions that matter in
counting wrappers: ``chart_rhs`` as each integrator module calls it (stages,
starting step, dense output, event location), ``error_norm`` (accepted and
rejected steps), ``dense_coefficients`` (dense outputs built) and
``guard_on_dense`` (root-finder evaluations of a guard on the dense output).
The counts are exact for the compiled kernels too, since the code is the same.

The unit costs come from jitted loops over the package's own kernels
(:func:`unit_costs`): one RHS call, one step attempt (12 stages, the error norm),
one dense output (3 stages, the coefficients) and one guard evaluation on the
dense output. The floor of this integrator is the number of RHS calls per map
times the cost of one.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent

# ---------------------------------------------------------------- counting (no JIT)


def _install_counters(counts: Counter) -> None:
    """Wrap the integrator's functions where they are called (JIT must be off).

    Robust to how the core is split: every module of ``slipgait.core`` that holds
    a name below gets it wrapped, whichever of the alternative names it uses.
    """
    import importlib
    import pkgutil

    import slipgait.core as core

    names = [m.name for m in pkgutil.iter_modules(core.__path__)]
    modules = [importlib.import_module(f"slipgait.core.{name}") for name in names]

    def counted_rhs(where, original):
        def f(chart, *args):
            counts[f"rhs.{where}.chart{chart}"] += 1
            return original(chart, *args)

        return f

    def counted(name, original):
        def f(*args):
            counts[name] += 1
            return original(*args)

        return f

    def counted_error_norm(original):
        def f(*args):
            err = original(*args)
            counts["steps.accepted" if err < 1.0 else "steps.rejected"] += 1
            return err

        return f

    for mod in modules:
        where = mod.__name__.rsplit(".", 1)[1]
        if where == "charts":
            continue
        if hasattr(mod, "chart_rhs"):
            mod.chart_rhs = counted_rhs(where, mod.chart_rhs)
        if where in ("rk", "events"):
            for name in ("dense_coefficients", "method_dense_coefficients"):
                if hasattr(mod, name):
                    setattr(mod, name, counted("dense_outputs", getattr(mod, name)))
        if where == "rk":
            for name in ("error_norm", "method_error_norm"):
                if hasattr(mod, name):
                    setattr(mod, name, counted_error_norm(getattr(mod, name)))
            for name in ("initial_step", "method_initial_step"):
                if hasattr(mod, name):
                    setattr(mod, name, counted("charts_integrated", getattr(mod, name)))
        if where == "events":
            mod.guard_on_dense = counted("event_guard_evaluations", mod.guard_on_dense)


def count_in_subprocess(r, vy, alphas, grid_r, grid_vy, grid_alphas, rtol, atol) -> dict:
    """Counts per map of step_arrays (pairs) and sweep (a small grid), without JIT."""
    job = {
        "pairs": [list(map(float, r)), list(map(float, vy)), list(map(float, alphas))],
        "grid": [
            list(map(float, grid_r)),
            list(map(float, grid_vy)),
            list(map(float, grid_alphas)),
        ],
        "rtol": rtol,
        "atol": atol,
    }
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    proc = subprocess.run(
        [sys.executable, str(Path(__file__).resolve()), "--count"],
        input=json.dumps(job),
        capture_output=True,
        text=True,
        env=env,
        check=True,
    )
    return json.loads(proc.stdout)


def _count_main() -> None:
    """Subprocess side of :func:`count_in_subprocess` (reads the job on stdin)."""
    import slipgait

    job = json.loads(sys.stdin.read())
    tol = slipgait.Tolerances(rtol=job["rtol"], atol=job["atol"])
    result = {}
    counts: Counter = Counter()
    _install_counters(counts)
    r, vy, a = (np.array(x) for x in job["pairs"])
    for fam, gait in (("R", "R"), ("D", "W")):
        counts.clear()
        t = time.perf_counter()
        slipgait.step_arrays(gait, r, vy, a, tol=tol)
        result[f"elementwise_{fam}"] = {
            "maps": int(r.size),
            "per_map": {k: v / r.size for k, v in sorted(counts.items())},
            "python_seconds": time.perf_counter() - t,
        }
    gr, gv, ga = (np.array(x) for x in job["grid"])
    for fam in ("R", "D"):
        counts.clear()
        slipgait.sweep(gr, gv, ga, tol=tol, families=(fam,))
        n = gr.size * ga.size
        result[f"sweep_{fam}"] = {
            "maps": int(n),
            "grid": [int(gr.size), int(ga.size)],
            "per_map": {k: v / n for k, v in sorted(counts.items())},
        }
    print(json.dumps(result))


# ---------------------------------------------------------------- unit costs (jitted)


def unit_costs(n_calls: int = 200_000, repeats: int = 5) -> dict:
    """Seconds per call of the integrator's parts, by chart, from jitted loops (1 thread)."""
    import numba
    from numba import njit

    import slipgait
    from slipgait.core import charts, dense, dop853, events, layout, outcomes, section

    @njit(cache=False)
    def loop_rhs(chart, u0, p, n):
        out = np.empty(4)
        u = u0.copy()
        acc = 0.0
        for _ in range(n):
            charts.chart_rhs(chart, u, p, out)
            u[2] = u0[2] + 1e-12 * out[2]  # keep each call dependent on the last
            acc += out[3]
        return acc

    @njit(cache=False)
    def loop_step(chart, u0, p, n, rtol, atol):
        K = np.empty((dop853.N_STAGES_EXTENDED, 4))
        y_new, f_new, ytmp, scale = np.empty(4), np.empty(4), np.empty(4), np.empty(4)
        y = u0.copy()
        charts.chart_rhs(chart, y, p, K[0])
        acc = 0.0
        for _ in range(n):
            dop853.rk_step(chart, 1e-3, y, p, K, y_new, f_new, ytmp)
            acc += dop853.error_norm(1e-3, y, y_new, K, rtol, atol, scale)
            y[2] = u0[2] + 1e-12 * y_new[2]
        return acc

    @njit(cache=False)
    def loop_guards(chart, u0, p, n):
        f = np.empty(4)
        g = np.empty(8)
        rate = np.empty(8)
        u = u0.copy()
        charts.chart_rhs(chart, u, p, f)
        acc = 0.0
        for _ in range(n):
            charts.chart_guards(chart, u, p, g)
            charts.chart_guard_rates(chart, u, f, p, rate)
            u[2] = u0[2] + 1e-12 * rate[0]
            acc += g[0]
        return acc

    @njit(cache=False)
    def loop_dense(chart, u0, p, n, k_guard):
        K = np.empty((dop853.N_STAGES_EXTENDED, 4))
        y_new, f_new, ytmp = np.empty(4), np.empty(4), np.empty(4)
        F = np.empty((dense.N_DENSE, 4))
        y = u0.copy()
        charts.chart_rhs(chart, y, p, K[0])
        dop853.rk_step(chart, 1e-3, y, p, K, y_new, f_new, ytmp)
        dense.dense_coefficients(chart, 1e-3, y, y_new, f_new, K, p, F, ytmp)
        gtmp = np.empty(8)
        acc = 0.0
        for i in range(n):
            if k_guard < 0:
                dense.dense_coefficients(chart, 1e-3, y, y_new, f_new, K, p, F, ytmp)
                acc += F[3, 0]
            else:
                acc += events.guard_on_dense(
                    chart, k_guard, events.GUARD_VALUE, (i % 97) / 97.0, y, F, p, ytmp, gtmp
                )
        return acc

    old = numba.get_num_threads()
    numba.set_num_threads(1)
    params = slipgait.Params()
    model = params.model_array()
    p = np.empty(layout.N_CHART)
    section.chart_parameters(model, np.radians(70.0), p)
    p[layout.P_FEET_DISTANCE] = 0.3
    u = np.empty(4)
    section.section_state(0.96, 0.1, model, u)
    costs = {}
    n_step = n_calls // 13
    try:
        for chart, name in (
            (outcomes.CHART_SINGLE_STANCE, "chart1"),
            (outcomes.CHART_DOUBLE_STANCE, "chart2"),
        ):
            uc = u.copy()
            if chart == outcomes.CHART_DOUBLE_STANCE:
                uc[1] = np.radians(80.0)
            timers = {
                "rhs": lambda c=chart, v=uc: loop_rhs(c, v, p, n_calls),
                "step_attempt": lambda c=chart, v=uc: loop_step(c, v, p, n_step, 1e-8, 1e-10),
                "dense_output": lambda c=chart, v=uc: loop_dense(c, v, p, n_calls // 4, -1),
                "guard_on_dense": lambda c=chart, v=uc: loop_dense(c, v, p, n_calls // 2, 0),
                "guards_at_step_end": lambda c=chart, v=uc: loop_guards(c, v, p, n_calls // 2),
            }
            calls = {
                "rhs": n_calls,
                "step_attempt": n_calls // 13,
                "dense_output": n_calls // 4,
                "guard_on_dense": n_calls // 2,
                "guards_at_step_end": n_calls // 2,
            }
            for key, fn in timers.items():
                fn()  # compile
                best = []
                for _ in range(repeats):
                    t = time.process_time()  # one thread: CPU time, as everywhere
                    fn()
                    best.append(time.process_time() - t)
                costs[f"{key}.{name}"] = float(np.median(best)) / calls[key]
    finally:
        numba.set_num_threads(old)
    return costs


# ---------------------------------------------------------------- the model


def model_time(per_map: dict, costs: dict, measured_s: float) -> dict:
    """Split a measured time per map [s] into parts, from the counts and the unit costs.

    Step attempts (12 new RHS stages each for DOP853, the 13th is reused) are split
    between the charts like the stage RHS calls, dense outputs are the dense RHS calls / 3;
    root-finder evaluations are split between the charts like the step attempts.
    Parts [µs]: ``rhs_floor`` (every RHS call at the cost of one in a tight loop),
    ``rk_arithmetic`` (the rest of a step attempt: stage sums, error norm),
    ``dense_outputs`` (the rest of building a dense output), ``event_location``
    (guards on the dense output in the root finder), ``guards_at_step_ends`` (the
    guards and their rates after every accepted step) and ``overhead`` (what the
    model does not explain: allocation, dispatch, the closed-form flight, the
    section, the Python call and its output arrays).
    """
    charts = ("chart1", "chart2")
    rhs = {
        c: sum(v for k, v in per_map.items() if k.startswith("rhs.") and k.endswith(c))
        for c in charts
    }
    # attempts are counted exactly (error norms); split between charts like the stage calls
    stage = {c: per_map.get(f"rhs.dop853.{c}", 0.0) for c in charts}
    n_attempts = per_map.get("steps.accepted", 0.0) + per_map.get("steps.rejected", 0.0)
    attempts = {c: n_attempts * stage[c] / (sum(stage.values()) or 1.0) for c in charts}
    dense_out = {c: per_map.get(f"rhs.dense.{c}", 0.0) / 3.0 for c in charts}
    share = {c: attempts[c] / (sum(attempts.values()) or 1.0) for c in charts}
    guard_evals = per_map.get("event_guard_evaluations", 0.0)
    floor = sum(rhs[c] * costs[f"rhs.{c}"] for c in charts)
    split = {
        "rhs_floor": floor,
        "rk_arithmetic": sum(
            attempts[c] * (costs[f"step_attempt.{c}"] - 12 * costs[f"rhs.{c}"]) for c in charts
        ),
        "dense_outputs": sum(
            dense_out[c] * (costs[f"dense_output.{c}"] - 3 * costs[f"rhs.{c}"]) for c in charts
        ),
        "event_location": sum(
            guard_evals * share[c] * costs[f"guard_on_dense.{c}"] for c in charts
        ),
        # guards and their rates at the end of every accepted step, and at each chart's start
        "guards_at_step_ends": sum(
            (per_map.get("steps.accepted", 0.0) + per_map.get("charts_integrated", 0.0))
            * share[c]
            * costs[f"guards_at_step_end.{c}"]
            for c in charts
        ),
    }
    split["overhead"] = measured_s - sum(split.values())
    return {
        "measured_s": measured_s,
        "rhs_calls_per_map": sum(rhs.values()),
        "rhs_calls_per_map_by_chart": {
            "single_stance": rhs["chart1"],
            "double_stance": rhs["chart2"],
        },
        "step_attempts_per_map": sum(attempts.values()),
        "steps_accepted_per_map": per_map.get("steps.accepted", 0.0),
        "steps_rejected_per_map": per_map.get("steps.rejected", 0.0),
        "dense_outputs_per_map": per_map.get("dense_outputs", 0.0),
        "event_guard_evaluations_per_map": guard_evals,
        "charts_integrated_per_map": per_map.get("charts_integrated", 0.0),
        "rhs_floor_s": floor,
        "measured_over_floor": measured_s / floor if floor > 0 else float("nan"),
        "split_us": {k: v * 1e6 for k, v in split.items()},
    }


if __name__ == "__main__":
    if "--count" in sys.argv:
        _count_main()
