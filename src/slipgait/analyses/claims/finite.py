"""The claims of the paper's "finite stability" results: step counts, plateaus, running.

The running basin claim is compound and is split in its two parts: the *observation* (no
running vertex reaches the cap at this angle resolution) and the *explanation* (a basin
exists that a finer angle grid would show). The explanation is judged on the fixed points:
the continuation of the symmetric ones (``fixed_points.nc``) and the 2-D orbit search
(``orbits.json``: every fixed point, symmetric or not, and every period-2 orbit); a basin
needs a stable running orbit at some angle.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from slipgait.analyses.claims.common import Inputs, entry, mean_steps, short, stable_ranges
from slipgait.analyses.terms import (
    PAPER_MAX_STEPS,
    Verdict,
    at_cap,
    disk_fraction,
    plateau_triangles,
)
from slipgait.vocabulary import GAITS, Gait

__all__ = [
    "plateau_w_gr",
    "running_basin_explained",
    "running_basin_invisible",
    "running_hardest",
    "running_mean_steps",
]

PAPER_MEAN_R = 10.0
MEAN_REL_TOL = 0.25  # "an average of 10 steps": reproduced within +-25 %

_R, _W, _GR = Gait.R.name, Gait.W.name, Gait.GR.name
_BASIN_STATEMENT = (
    "The stable region of R ... is not visible. Although E_inf^R may have some area of "
    "attraction, due to the resolution we used for the angles of attack ... we do not see "
    "it in our results"
)


def running_mean_steps(d: Inputs) -> dict[str, Any]:
    """The record of "an average of 10 steps in R" (mean over vertices with >= 1 step)."""
    mean_r, mean_r_i = d.mean(_R), mean_steps(d.steps_i[_R])
    reached = d.steps[_R] >= 1
    if not np.isfinite(mean_r):
        verdict, reason = Verdict.NOT_TESTABLE, "no running vertex takes a step"
    else:
        ok = abs(mean_r - PAPER_MEAN_R) <= MEAN_REL_TOL * PAPER_MEAN_R
        verdict = Verdict.REPRODUCED if ok else Verdict.NOT_REPRODUCED
        reason = (
            f"mean_steps_R = {short(mean_r)} over {int(reached.sum())} vertices; "
            f"reproduced iff |mean - {PAPER_MEAN_R:g}| <= {MEAN_REL_TOL * PAPER_MEAN_R:g}"
        )
    return entry(
        "running_mean_steps",
        "Results, finite stability",
        "In despite of the low resolution in the angles, the system can perform an average "
        "of 10 steps in R",
        "mean of the best constant-angle step count of R over the vertices with at least one "
        f"step (E_n, n >= 1), by direct simulation, within {MEAN_REL_TOL:.0%} of 10"
        + d.reading_note(),
        {
            **d.grid,
            "mean_steps_R": mean_r,
            "mean_steps_R_interp": mean_r_i,
            "n_points_with_steps": int(np.sum(reached)),
            "median_steps_R": float(np.median(d.steps[_R][reached]))
            if np.any(reached)
            else float("nan"),
        },
        verdict,
        reason,
        f"Running takes on average {mean_r:.1f} steps (direct simulation; {mean_r_i:.1f} by "
        f"mesh interpolation) over the {int(np.sum(reached))} vertices where it takes "
        f"at least one, against the paper's 10.",
    )


def plateau_w_gr(d: Inputs) -> dict[str, Any]:
    """The record of the W and GR plateaus at the cap (an area: a full mesh triangle)."""
    plateau = {}
    for g in (_W, _GR):
        plateau[g] = {
            "n_points_at_cap": int(d.on_cap[g].sum()),
            "fraction_at_cap": disk_fraction(d.on_cap[g], d.weights),
            "n_triangles_at_cap": int(plateau_triangles(d.on_cap[g], d.triangles).sum()),
            "n_points_at_cap_interp": int(np.sum(at_cap(d.steps_i[g], d.cap))),
        }
    w, gr = plateau[_W], plateau[_GR]
    if d.cap < PAPER_MAX_STEPS:
        verdict = Verdict.NOT_TESTABLE
        reason = f"max_steps = {d.cap} < the paper's {PAPER_MAX_STEPS}"
    else:
        ok = all(plateau[g]["n_triangles_at_cap"] > 0 for g in (_W, _GR))
        verdict = Verdict.REPRODUCED if ok else Verdict.NOT_REPRODUCED
        reason = (
            f"full triangles at the cap: W {w['n_triangles_at_cap']}, GR "
            f"{gr['n_triangles_at_cap']}; reproduced iff both > 0"
        )
    return entry(
        "plateau_W_GR",
        "Results, finite stability",
        "at least 25 steps (maximum calculated) in GR and W ... Particularly for GR and W, we "
        "see that there is a plateau with the maximum number of steps",
        f"max_steps >= {PAPER_MAX_STEPS} and, for both W and GR, at least one mesh triangle "
        "whose three vertices all reach the cap (an area, not isolated points)",
        {**d.grid, _W: w, _GR: gr},
        verdict,
        reason,
        f"At the {d.cap}-step cap, W has {w['n_points_at_cap']} vertices "
        f"({100 * w['fraction_at_cap']:.1f}% of the disk, "
        f"{w['n_triangles_at_cap']} full triangles) and GR has "
        f"{gr['n_points_at_cap']} vertices "
        f"({gr['n_triangles_at_cap']} full triangles).",
    )


def running_hardest(d: Inputs) -> dict[str, Any]:
    """The record of "running is more difficult" (mean step counts of the gaits)."""
    means = {g: d.mean(g) for g in GAITS}
    missing = [g for g in GAITS if not np.isfinite(means[g])]
    if missing:
        verdict = Verdict.NOT_TESTABLE
        reason = "no vertex takes a step in " + ", ".join(missing)
    else:
        ok = all(means[_R] < means[g] for g in (_W, _GR))
        verdict = Verdict.REPRODUCED if ok else Verdict.NOT_REPRODUCED
        reason = (
            ", ".join(f"mean_steps_{g} = {short(means[g])}" for g in GAITS)
            + "; reproduced iff R is below W and GR"
        )
    return entry(
        "running_hardest",
        "Results, finite stability",
        "This means that running is more difficult at this energy level than the other two gaits",
        "mean step count (over vertices with >= 1 step) of R below those of W and of GR"
        + d.reading_note(),
        {**d.grid, **{f"mean_steps_{g}": means[g] for g in means}},
        verdict,
        reason,
        f"Mean step counts are R {means[_R]:.1f}, W {means[_W]:.1f}, GR {means[_GR]:.1f}.",
    )


def running_basin_invisible(d: Inputs) -> dict[str, Any]:
    """The observation: no running vertex reaches the cap at this angle resolution."""
    max_r = int(d.steps[_R].max())
    n_cap = int(d.on_cap[_R].sum())
    grid_text = f"With {d.alphas.size} angles (d_alpha = {d.d_alpha:.4f} degree)"
    if n_cap == 0:
        # none at this cap is none at a higher one: testable at any cap
        verdict = Verdict.REPRODUCED
        reason = f"n_at_cap_R = 0 (best {max_r} of {d.cap} steps)"
    elif d.cap < PAPER_MAX_STEPS:
        verdict = Verdict.NOT_TESTABLE
        reason = (
            f"n_at_cap_R = {n_cap} at max_steps = {d.cap} < the paper's {PAPER_MAX_STEPS}: "
            "cannot tell whether they would reach it"
        )
    else:
        verdict = Verdict.NOT_REPRODUCED
        reason = f"n_at_cap_R = {n_cap} > 0"
    return entry(
        "running_basin_invisible",
        "Results, finite stability",
        _BASIN_STATEMENT,
        "no vertex reaches the cap in R at this angle grid",
        {
            **d.grid,
            "n_at_cap_R": n_cap,
            "max_steps_R": max_r,
            "n_at_cap_R_interp": int(np.sum(at_cap(d.steps_i[_R], d.cap))),
        },
        verdict,
        reason,
        f"{grid_text} no running vertex reaches the {d.cap}-step cap: the best is {max_r} steps."
        if n_cap == 0
        else f"{grid_text} {n_cap} running vertices reach the {d.cap}-step cap, so a running "
        f"basin is visible at this resolution.",
        part="observation",
    )


def _continuation_evidence(d: Inputs) -> dict[str, Any]:
    """The symmetric fixed points of R from the continuation (NaN/None where not given)."""
    fp = d.fixed_points
    if fp is None:
        return {"given": False}
    stable = np.asarray(fp["stable"].sel(gait=_R).values) > 0
    ranges = stable_ranges(fp, _R)
    alphas = np.asarray(fp["alpha"].values, dtype=np.float64)
    have = (
        np.asarray(fp["n_fixed_points"].sel(gait=_R).values) > 0 if "n_fixed_points" in fp else []
    )
    return {
        "given": True,
        "n_alpha": int(alphas.size),
        "d_alpha_deg": float(np.mean(np.diff(alphas))) if alphas.size > 1 else float("nan"),
        "n_alpha_with_fixed_points_R": int(np.sum(have)),
        "n_stable_R": int(stable.sum()),
        "stable_width_deg_R": float(sum(b - a for a, b in ranges)),
        "min_spectral_radius_R": float(fp.attrs.get("min_spectral_radius_R", float("nan"))),
        "min_spectral_radius_alpha_R": float(
            fp.attrs.get("min_spectral_radius_alpha_R", float("nan"))
        ),
    }


def _search_evidence(d: Inputs) -> dict[str, Any]:
    """The R orbits of the 2-D search (period 1 and 2, any symmetry)."""
    o = d.orbits
    if o is None:
        return {"given": False}
    summary = o["summary"].get(_R, {})
    return {
        "given": True,
        "n_alpha": int(o["n_alpha"]),
        "d_alpha_deg": float(o.get("d_alpha_deg", float("nan"))),
        "periods": list(o.get("settings", {}).get("periods", [])),
        "n_orbits_R": int(summary.get("n_orbits", 0)),
        "n_orbits_R_by_kind": dict(summary.get("n_orbits_by_kind", {})),
        "n_stable_R": int(summary.get("n_stable", 0)),
        "min_spectral_radius_R": float(
            np.nan if summary.get("min_spectral_radius") is None else summary["min_spectral_radius"]
        ),
        "min_spectral_radius_alpha_R": float(
            np.nan
            if summary.get("min_spectral_radius_alpha") is None
            else summary["min_spectral_radius_alpha"]
        ),
    }


def _explained_verdict(cont: dict, search: dict) -> tuple[Verdict, str]:
    if not cont["given"] and not search["given"]:
        return Verdict.NOT_TESTABLE, "neither the fixed points nor the orbit search were given"
    stable = (cont.get("n_stable_R", 0) + search.get("n_stable_R", 0)) > 0 or cont.get(
        "stable_width_deg_R", 0.0
    ) > 0.0
    parts = []
    if cont["given"]:
        parts.append(
            f"continuation ({cont['n_alpha']} angles, symmetric): {cont['n_stable_R']} stable, "
            f"stable width {short(cont['stable_width_deg_R'])} deg, min rho "
            f"{short(cont['min_spectral_radius_R'])}"
        )
    if search["given"]:
        kinds = ", ".join(f"{k} {v}" for k, v in search["n_orbits_R_by_kind"].items())
        parts.append(
            f"2-D search ({search['n_alpha']} angles, periods {search['periods']}): "
            f"{search['n_orbits_R']} orbits ({kinds}), {search['n_stable_R']} stable, min rho "
            f"{short(search['min_spectral_radius_R'])}"
        )
    reason = "; ".join(parts) + "; reproduced iff a stable R orbit exists"
    return (Verdict.REPRODUCED if stable else Verdict.NOT_REPRODUCED), reason


def running_basin_explained(d: Inputs) -> dict[str, Any]:
    """The explanation: a running basin exists that a finer angle grid would show."""
    cont, search = _continuation_evidence(d), _search_evidence(d)
    verdict, reason = _explained_verdict(cont, search)
    if verdict is Verdict.NOT_TESTABLE:
        sentence = "Without the fixed points the existence of a running basin is not checked."
    elif verdict is Verdict.REPRODUCED:
        sentence = (
            "A stable running orbit exists, so a running basin can exist between the grid angles."
        )
    else:
        rho = min(
            (x for x in (cont.get("min_spectral_radius_R"), search.get("min_spectral_radius_R"))
             if x is not None and np.isfinite(x)),
            default=float("nan"),
        )  # fmt: skip
        sentence = (
            "No stable running orbit of period 1 or 2 exists at any searched angle (smallest "
            f"spectral radius {rho:.2f}), so no finer angle grid would show a running basin."
            if search["given"]
            else "No stable symmetric running fixed point exists at any grid angle (smallest "
            f"spectral radius {rho:.2f}); asymmetric and period-2 orbits were not searched."
        )
    return entry(
        "running_basin_explained",
        "Results, finite stability",
        _BASIN_STATEMENT,
        "a stable orbit of R (period 1 or 2, symmetric or not) exists at some angle of the "
        "range: the continuation of the symmetric fixed points (stable on the grid or in a "
        "refined range) or the 2-D orbit search",
        {**d.grid, "continuation": cont, "search": search},
        verdict,
        reason,
        sentence,
        part="explanation",
    )
