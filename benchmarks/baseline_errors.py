"""Where the SciPy baseline is wrong: which maps, and why.

Every map of a sample is computed by slipgait (default tolerances) and by the
baseline of ``scipy_baseline.py``; where the outcome or the gait label differ,
the independent reference (``tests/reference.py``, Cartesian charts, rtol 1e-13,
guards searched on a fine sample of the dense output as well as at step ends)
decides who is right, and the reason is read from it:

- ``missed guard excursion``: the guard that decides the reference's outcome
  crosses zero and comes back inside one integrator step; ``solve_ivp`` compares
  guard signs at the ends of its steps only, so it does not see it (the
  reference's chart has ``recovered_event``: its own ``solve_ivp`` missed it too
  and the fine sample found it). Where slipgait's ``events="step_ends"`` rule
  is available, it confirms the cause: with it slipgait makes the same mistake.
- ``near an outcome boundary``: a decisive guard value of the reference is
  within :data:`work_precision.MARGIN` of zero; either answer is within the
  integration error.
- otherwise the reference's decision margin and its reason are given.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from common import Workload
from scipy_baseline import baseline_step
from work_precision import MARGIN, REF_ATOL, REF_RTOL, reference_step

import slipgait


def _slipgait_family(fam, r, vy, a, tol) -> tuple[str, str]:
    """(outcome name, gait label if success) of one map of family ``fam``."""
    if fam == "R":
        res = slipgait.step("R", r, vy, a, tol=tol)
    else:
        res = slipgait.step("W", r, vy, a, tol=tol)
        if res.outcome == slipgait.Outcome.WRONG_GAIT:
            res = slipgait.step("GR", r, vy, a, tol=tol)
    return res.outcome_name, (res.gait or "") if res.ok else ""


def step_ends_tolerances(tol: slipgait.Tolerances) -> slipgait.Tolerances | None:
    """``tol`` with slipgait's step-end event rule (as solve_ivp's), if the package has one."""
    names = {f.name for f in dataclasses.fields(slipgait.Tolerances)}
    if "events" not in names:
        return None
    return dataclasses.replace(tol, events="step_ends")


def _reason(ref, alpha_deg: float, sp: tuple, confirm: tuple | None) -> tuple[str, str]:
    """(class, explanation) of a disagreement, read from the reference result."""
    ref_out = (ref.outcome_name, ref.gait or "")
    if ref.margin < MARGIN:
        return "near an outcome boundary", f"{ref.margin_reason} ({ref.margin:.1e})"
    if sp != ref_out:
        h_td = np.sin(np.radians(alpha_deg))  # touchdown height [m] (r0 = 1 m)
        if sp[0] == "no_touchdown" and ref.ok and ref.liftoff_height < h_td:
            return "missed guard excursion", (
                f"the flight starts below the touchdown height (lift-off at y = "
                f"{ref.liftoff_height:.4f} m < r0 sin(alpha) = {h_td:.4f} m), rises above it and "
                "falls back through it; the flight is a parabola, which DOP853 integrates "
                "exactly in a few long steps, and solve_ivp checks the guard's sign at step "
                "ends only, so the downward crossing is missed"
            )
        missed = [c for c in ref.charts if c.recovered_event]
        if missed:
            c = missed[0]
            why = (
                f"guard '{c.ended_by}' of the {c.kind} chart crosses zero and comes back "
                "inside one integrator step; solve_ivp checks guard signs at step ends only"
            )
            if c.kind == "flight":
                why += " (flight is a parabola, which DOP853 integrates exactly in one long step)"
            if confirm is not None and c.kind != "flight":
                agree = "reproduces" if confirm == sp else "does not reproduce"
                why += f"; slipgait with events='step_ends' {agree} the baseline's outcome"
            return "missed guard excursion", why
        if confirm is not None and confirm == sp:
            return "missed guard excursion", "slipgait with events='step_ends' makes the same error"
        return "baseline wrong, other", f"reference margin {ref.margin:.1e} ({ref.margin_reason})"
    return "slipgait wrong", f"reference margin {ref.margin:.1e} ({ref.margin_reason})"


def disagreements(wl: Workload, scipy_rtol: float, tol: slipgait.Tolerances | None = None) -> dict:
    """Maps of the pairs where the baseline (DOP853 at ``scipy_rtol``) and slipgait differ."""
    tol = tol or slipgait.Tolerances()
    ends = step_ends_tolerances(dataclasses.replace(tol, rtol=scipy_rtol, atol=scipy_rtol * 1e-2))
    r, vy, a = wl.pairs
    rows = []
    n = 0
    for k in range(r.size):
        rk, vk, ak = float(r[k]), float(vy[k]), float(a[k])
        for fam in ("R", "D"):
            n += 1
            name, _, _, label = baseline_step(fam, rk, vk, ak, rtol=scipy_rtol)
            sp = (name, (label or "") if name == "success" else "")
            sg = _slipgait_family(fam, rk, vk, ak, tol)
            if sp == sg:
                continue
            ref = reference_step(fam, rk, vk, ak, rtol=REF_RTOL, atol=REF_ATOL)
            confirm = _slipgait_family(fam, rk, vk, ak, ends) if ends is not None else None
            kind, why = _reason(ref, ak, sp, confirm)
            rows.append(
                {
                    "family": fam,
                    "r": rk,
                    "vy": vk,
                    "alpha_deg": ak,
                    "slipgait": "/".join(x for x in sg if x),
                    "scipy": "/".join(x for x in sp if x),
                    "reference": "/".join(x for x in (ref.outcome_name, ref.gait or "") if x),
                    "wrong": "scipy"
                    if sp != (ref.outcome_name, ref.gait or "")
                    else ("slipgait" if sg != (ref.outcome_name, ref.gait or "") else "neither"),
                    "reference_margin": float(ref.margin),
                    "reason_class": kind,
                    "reason": why,
                }
            )
    kinds: dict[str, int] = {}
    for row in rows:
        kinds[row["reason_class"]] = kinds.get(row["reason_class"], 0) + 1
    return {
        "scipy_method": "DOP853",
        "scipy_rtol": scipy_rtol,
        "slipgait_tolerances": tol.as_dict(),
        "maps": n,
        "disagreements": len(rows),
        "scipy_wrong": sum(row["wrong"] == "scipy" for row in rows),
        "slipgait_wrong": sum(row["wrong"] == "slipgait" for row in rows),
        "by_reason": kinds,
        "maps_listed": rows,
        "step_ends_rule_available": ends is not None,
    }


def summary_table(result: dict) -> list[list]:
    """Rows (family, r, vy, alpha, slipgait, scipy, reference, reason) for the book."""
    return [
        [
            row["family"],
            f"{row['r']:.6f}",
            f"{row['vy']:.6f}",
            f"{row['alpha_deg']:.3f}",
            row["slipgait"],
            row["scipy"],
            row["reference"],
            f"{row['reason_class']}: {row['reason']}",
        ]
        for row in result["maps_listed"]
    ]


if __name__ == "__main__":
    from common import workload

    out = disagreements(workload(2000, 400, 2000), 1e-11)
    print({k: v for k, v in out.items() if k != "maps_listed"})
    for row in out["maps_listed"]:
        print(row)
