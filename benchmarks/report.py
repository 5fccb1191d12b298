"""Figures and tables of the benchmark, drawn from its results only."""

from __future__ import annotations

import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # a script's choice: the benchmark writes files, it shows nothing
import matplotlib.pyplot as plt  # noqa: E402

#: Curves of the work-precision figure: key in results["work_precision"]["curves"], label.
CURVES = (
    ("slipgait_sweep", "slipgait sweep (first stance shared)", "C0", "o"),
    ("slipgait_elementwise", "slipgait step_arrays (one map at a time)", "C1", "s"),
    ("scipy_DOP853", "SciPy solve_ivp DOP853", "C2", "^"),
    ("scipy_RK45", "SciPy solve_ivp RK45", "C3", "v"),
    ("scipy_LSODA", "SciPy solve_ivp LSODA", "C4", "D"),
)


def work_precision_figure(results: dict, path: Path) -> None:
    """Max error in (r, vy) against time per map, log-log, one line per method."""
    wp = results["work_precision"]
    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    for key, label, color, marker in CURVES:
        rows = wp["curves"].get(key)
        if not rows:
            continue
        pts = [
            (row["error_max"], row["time_per_map_s"] * 1e6)
            for row in rows
            if row["error_max"] == row["error_max"] and row["error_max"] > 0
        ]
        ax.loglog(*zip(*pts, strict=True), marker=marker, ms=4, color=color, label=label)
    lo, hi = min(wp["targets"]), max(wp["targets"])
    ax.axvspan(lo, hi, color="0.92", zorder=0, label="accuracies compared")
    ax.set_xlabel("achieved error on S: max over maps of max(|Δr| [m], |Δvy| [m/s])")
    ax.set_ylabel("time per map, one core [µs]")
    ax.invert_xaxis()
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    m = results["machine_details"]
    wl = results["workload"]
    ax.set_title(
        f"Work-precision at {wl['energy_J']:.0f} J, {wl['pairs']} (point, angle) pairs × R, D; "
        f"1 thread\n{m['cpu']}, {m['cores']} cores, {m['date_utc']} UTC, "
        f"load {results['load_average']['during'][0]:.1f}",
        fontsize=8,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def cost_figure(results: dict, path: Path) -> None:
    """Measured time per map split into the modelled parts, against the RHS floor."""
    cm = results["cost_model"]
    kinds = [k for k in ("elementwise_R", "elementwise_D", "sweep_R", "sweep_D") if k in cm["maps"]]
    parts = (
        "rhs_floor",
        "rk_arithmetic",
        "dense_outputs",
        "event_location",
        "guards_at_step_ends",
        "overhead",
    )
    colors = ("C2", "C0", "C1", "C3", "C4", "0.6")
    fig, ax = plt.subplots(figsize=(7.0, 4.0))
    for i, kind in enumerate(kinds):
        split = cm["maps"][kind]["split_us"]
        bottom = 0.0
        for part, color in zip(parts, colors, strict=True):
            v = max(split.get(part, 0.0), 0.0)
            ax.bar(i, v, bottom=bottom, color=color, label=part if i == 0 else None)
            bottom += v
    ax.set_xticks(range(len(kinds)), kinds)
    ax.set_ylabel("time per map, one thread [µs]")
    ax.set_title(f"Where the time goes (rtol {cm['rtol']:.1e}); green: RHS calls alone", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def write_table(rows: list[dict], path: Path) -> None:
    """Rows of dicts as CSV, columns in the order of the first row."""
    with path.open("w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
