"""Check of the paper's quantitative statements against the computed regions.

:func:`evaluate_claims` returns one entry per statement of the paper's Results (and one of its
Discussion that the Results figures support). Each entry is a JSON-ready dict::

    {"id": ..., "section": ..., "statement": <the paper's words>, "criterion": <how it is judged>,
     "measured": {<numbers>}, "reproduced": bool, "sentence": <one sentence with the numbers>}

The criteria are fixed here, before looking at any data, and are stated in every entry; they are
never adjusted to a result. Fractions "of the disk" are fractions of mesh vertices: the mesh
(:mod:`slipgait.mesh`) spreads its vertices evenly over the disk, so a vertex fraction is an area
fraction in the hat coordinates to within the mesh resolution. ``steps = max_steps`` is the
stand-in for E_inf (the paper's 25-step cap).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr
from scipy.stats import spearmanr

from slipgait.mesh import triangulate

if TYPE_CHECKING:
    from slipgait import Params

__all__ = ["CLAIM_IDS", "evaluate_claims"]

#: Identifiers of the claims, in report order.
CLAIM_IDS = (
    "running_mean_steps",
    "plateau_W_GR",
    "running_hardest",
    "einf_disjoint",
    "running_basin_invisible",
    "viability_range",
    "stability_implies_viability",
    "one_step_extended_region",
    "one_step_almost_any_point",
    "transitions_exist",
    "viability_encloses_einf",
)

_PAPER_MEAN_R = 10.0
_MEAN_REL_TOL = 0.25  # "an average of 10 steps": reproduced within +-25 %
_PAPER_VIABILITY_MAX = 10.0  # [degree]
_VIABILITY_REL_TOL = 0.25
_EXTENDED_FRACTION = 0.10  # "an extense region": at least 10 % of the disk, for every gait
_ALMOST_ANY_FRACTION = 0.90  # "almost any point": at least 90 % of the stance domain r < r0
_ENCLOSE_FRACTION = 0.99


def _f(x: Any) -> float | None:
    x = float(x)
    return x if np.isfinite(x) else None


def _entry(
    cid: str,
    section: str,
    statement: str,
    criterion: str,
    measured: dict[str, Any],
    reproduced: bool,
    sentence: str,
) -> dict[str, Any]:
    return {
        "id": cid,
        "section": section,
        "statement": statement,
        "criterion": criterion,
        "measured": measured,
        "reproduced": bool(reproduced),
        "sentence": sentence,
    }


def _steps(regions: xr.Dataset, gait: str, name: str = "steps") -> np.ndarray:
    return np.asarray(regions[name].sel(gait=gait).values, dtype=np.int64)


def _mean_steps(steps: np.ndarray) -> float:
    reached = steps >= 1
    return float(steps[reached].mean()) if reached.any() else float("nan")


def evaluate_claims(maps: xr.Dataset, regions: xr.Dataset, params: Params) -> list[dict]:
    """Evaluate the paper's quantitative statements on one energy's results.

    Parameters
    ----------
    maps : xarray.Dataset
        One-step maps (for the angle grid).
    regions : xarray.Dataset
        Output of :func:`slipgait.analyses.regions.compute_regions` for the same mesh.
    params : slipgait.Params
        Model parameters of that energy.

    Returns
    -------
    list of dict
        One entry per claim, in the order of :data:`CLAIM_IDS`; keys ``id``, ``section``,
        ``statement``, ``criterion``, ``measured``, ``reproduced``, ``sentence``.

    Raises
    ------
    ValueError
        If the regions dataset lacks a gait, a pair or a variable the claims need.
    """
    for name in ("steps", "steps_interp", "viability", "alpha_to_stable", "transition_alpha"):
        if name not in regions:
            raise ValueError(f"regions dataset lacks variable {name!r}")
    gaits = [str(g) for g in regions["gait"].values]
    for g in ("R", "W", "GR"):
        if g not in gaits:
            raise ValueError(f"regions dataset lacks gait {g!r}")
    alphas = np.asarray(maps["alpha"].values, dtype=np.float64)
    d_alpha = float(np.mean(np.diff(alphas))) if alphas.size > 1 else float("nan")
    cap = int(regions.attrs.get("max_steps", int(regions["steps"].max())))
    n_point = int(regions.sizes["point"])
    grid = {
        "n_alpha": int(alphas.size),
        "alpha_min_deg": _f(alphas.min()),
        "alpha_max_deg": _f(alphas.max()),
        "d_alpha_deg": _f(d_alpha),
        "n_point": n_point,
        "max_steps": cap,
        "energy_J": float(params.energy),
    }
    steps = {g: _steps(regions, g) for g in ("R", "W", "GR")}
    steps_i = {g: _steps(regions, g, "steps_interp") for g in ("R", "W", "GR")}
    at_cap = {g: steps[g] >= cap for g in steps}
    viab = {g: np.asarray(regions["viability"].sel(gait=g).values, dtype=np.float64) for g in steps}
    out: list[dict] = []

    # 1. running mean
    mean_r, mean_r_i = _mean_steps(steps["R"]), _mean_steps(steps_i["R"])
    ok = bool(np.isfinite(mean_r) and abs(mean_r - _PAPER_MEAN_R) <= _MEAN_REL_TOL * _PAPER_MEAN_R)
    out.append(
        _entry(
            "running_mean_steps",
            "Results, finite stability",
            "In despite of the low resolution in the angles, the system can perform an average "
            "of 10 steps in R",
            "mean of the best constant-angle step count of R over the vertices with at least one "
            f"step (E_n, n >= 1), by direct simulation, within {_MEAN_REL_TOL:.0%} of 10",
            {
                **grid,
                "mean_steps_R": _f(mean_r),
                "mean_steps_R_interp": _f(mean_r_i),
                "n_points_with_steps": int(np.sum(steps["R"] >= 1)),
                "median_steps_R": _f(np.median(steps["R"][steps["R"] >= 1]))
                if np.any(steps["R"] >= 1)
                else None,
            },
            ok,
            f"Running takes on average {mean_r:.1f} steps (direct simulation; {mean_r_i:.1f} by "
            f"mesh interpolation) over the {int(np.sum(steps['R'] >= 1))} vertices where it takes "
            f"at least one, against the paper's 10.",
        )
    )

    # 2. plateau W and GR
    tri = triangulate(regions["r_hat"].values, regions["vy_hat"].values)
    plateau = {}
    for g in ("W", "GR"):
        full = np.all(at_cap[g][tri], axis=1)
        plateau[g] = {
            "n_points_at_cap": int(at_cap[g].sum()),
            "fraction_at_cap": _f(at_cap[g].mean()),
            "n_triangles_at_cap": int(full.sum()),
            "n_points_at_cap_interp": int(np.sum(steps_i[g] >= cap)),
        }
    ok = cap >= 25 and all(plateau[g]["n_triangles_at_cap"] > 0 for g in ("W", "GR"))
    out.append(
        _entry(
            "plateau_W_GR",
            "Results, finite stability",
            "at least 25 steps (maximum calculated) in GR and W ... Particularly for GR and W, we "
            "see that there is a plateau with the maximum number of steps",
            "max_steps >= 25 and, for both W and GR, at least one mesh triangle whose three "
            "vertices all reach the cap (an area, not isolated points)",
            {**grid, "W": plateau["W"], "GR": plateau["GR"]},
            ok,
            f"At the {cap}-step cap, W has {plateau['W']['n_points_at_cap']} vertices "
            f"({100 * plateau['W']['fraction_at_cap']:.1f}% of the disk, "
            f"{plateau['W']['n_triangles_at_cap']} full triangles) and GR has "
            f"{plateau['GR']['n_points_at_cap']} vertices "
            f"({plateau['GR']['n_triangles_at_cap']} full triangles).",
        )
    )

    # 3. running hardest
    means = {g: _mean_steps(steps[g]) for g in ("R", "W", "GR")}
    ok = bool(
        np.isfinite(means["R"])
        and all(np.isfinite(means[g]) and means["R"] < means[g] for g in ("W", "GR"))
    )
    out.append(
        _entry(
            "running_hardest",
            "Results, finite stability",
            "This means that running is more difficult at this energy level than the other two "
            "gaits",
            "mean step count (over vertices with >= 1 step) of R below those of W and of GR",
            {**grid, **{f"mean_steps_{g}": _f(means[g]) for g in means}},
            ok,
            f"Mean step counts are R {means['R']:.1f}, W {means['W']:.1f}, GR {means['GR']:.1f}.",
        )
    )

    # 4. E_inf disjoint
    inter = {
        f"{a}&{b}": int(np.sum(at_cap[a] & at_cap[b]))
        for a, b in (("R", "W"), ("R", "GR"), ("W", "GR"))
    }
    sizes = {f"n_at_cap_{g}": int(at_cap[g].sum()) for g in at_cap}
    ok = all(v == 0 for v in inter.values())
    out.append(
        _entry(
            "einf_disjoint",
            "Results, transition regions",
            "the only way of producing transitions between gaits is to put the system in a region "
            "with finite stability (due to the empty intersection of the E_inf regions)",
            "no vertex reaches the cap in two gaits (pairwise intersections of the cap sets empty)",
            {**grid, **sizes, "intersections": inter},
            ok,
            "The cap sets (stand-ins for E_inf) have "
            + ", ".join(f"{g} {sizes['n_at_cap_' + g]}" for g in ("R", "W", "GR"))
            + " vertices; their pairwise intersections have "
            + ", ".join(f"{k} {v}" for k, v in inter.items())
            + " vertices"
            + (
                " (an empty set intersects nothing, so this is weak where a cap set is empty)."
                if min(sizes.values()) == 0
                else "."
            ),
        )
    )

    # 5. running basin not visible
    max_r = int(steps["R"].max())
    ok = int(at_cap["R"].sum()) == 0
    out.append(
        _entry(
            "running_basin_invisible",
            "Results, finite stability",
            "The stable region of R ... is not visible. Although E_inf^R may have some area of "
            "attraction, due to the resolution we used for the angles of attack ... we do not see "
            "it in our results",
            "no vertex reaches the cap in R at this angle grid",
            {
                **grid,
                "n_at_cap_R": int(at_cap["R"].sum()),
                "max_steps_R": max_r,
                "n_at_cap_R_interp": int(np.sum(steps_i["R"] >= cap)),
            },
            ok,
            f"With {alphas.size} angles (d_alpha = {d_alpha:.4f} degree) no running vertex "
            f"reaches the {cap}-step cap: the best is {max_r} steps."
            if ok
            else f"With {alphas.size} angles (d_alpha = {d_alpha:.4f} degree) "
            f"{int(at_cap['R'].sum())} running vertices reach the {cap}-step cap, so a running "
            f"basin is visible at this resolution.",
        )
    )

    # 6. viability range
    vmax = {g: _f(np.nanmax(viab[g], initial=-np.inf)) for g in viab}
    overall = max((v for v in vmax.values() if v is not None), default=float("nan"))
    ok = bool(
        np.isfinite(overall)
        and abs(overall - _PAPER_VIABILITY_MAX) <= _VIABILITY_REL_TOL * _PAPER_VIABILITY_MAX
    )
    p99 = {
        g: _f(np.nanpercentile(viab[g], 99)) if np.isfinite(viab[g]).any() else None for g in viab
    }
    out.append(
        _entry(
            "viability_range",
            "Results, Fig. DARegion",
            "Colors indicate the size of the window, spanning from 0 to 10 degrees",
            f"the widest viable window over all gaits within {_VIABILITY_REL_TOL:.0%} of 10 degree",
            {
                **grid,
                **{f"max_window_deg_{g}": vmax[g] for g in vmax},
                **{f"p99_window_deg_{g}": p99[g] for g in p99},
            },
            ok,
            "The widest viable windows are "
            + ", ".join(
                f"{g} {vmax[g]:.1f}" if vmax[g] is not None else f"{g} none"
                for g in ("R", "W", "GR")
            )
            + " degree, against the paper's colour range of 0-10 degree.",
        )
    )

    # 7. stability implies viability
    rho = {}
    for g in ("R", "W", "GR"):
        sel = steps[g] >= 1
        if sel.sum() >= 3 and np.ptp(steps[g][sel]) > 0 and np.nanstd(viab[g][sel]) > 0:
            rho[g] = _f(spearmanr(steps[g][sel], viab[g][sel]).statistic)
        else:
            rho[g] = None
    ok = all(v is not None and v > 0 for v in rho.values())
    out.append(
        _entry(
            "stability_implies_viability",
            "Results, Fig. DARegion",
            "Comparing with Fig. NMSRegion, we see that in general long partial stability implies "
            "wider options for the angle of attack",
            "positive Spearman rank correlation between step count and viable window over the "
            "vertices with >= 1 step, for every gait",
            {**grid, **{f"spearman_{g}": rho[g] for g in rho}},
            ok,
            "Spearman correlation of step count with window width: "
            + ", ".join(
                f"{g} {rho[g]:.2f}" if rho[g] is not None else f"{g} undefined"
                for g in ("R", "W", "GR")
            )
            + ".",
        )
    )

    # 8./9. one step to the stable set
    reach = {
        g: np.isfinite(np.asarray(regions["alpha_to_stable"].sel(gait=g).values)) for g in steps
    }
    frac = {g: float(reach[g].mean()) for g in reach}
    ok = all(frac[g] >= _EXTENDED_FRACTION for g in frac)
    out.append(
        _entry(
            "one_step_extended_region",
            "Results, Fig. OneStepRegion",
            "For each gait i, there is at least one angle of attack that maps the current state "
            "of the system into E_inf^i, and this angle exists for an extense region of S",
            f"for every gait, at least {_EXTENDED_FRACTION:.0%} of the disk's vertices have an "
            "angle whose step lands in |vy| < 1e-3 m/s",
            {**grid, **{f"fraction_{g}": frac[g] for g in frac}},
            ok,
            "A one-step angle into |vy| < 1e-3 m/s exists on "
            + ", ".join(f"{100 * frac[g]:.1f}% ({g})" for g in ("R", "W", "GR"))
            + " of the disk.",
        )
    )
    r = np.asarray(regions["r"].values, dtype=np.float64)
    stance = r < params.r0
    union = reach["R"] | reach["W"] | reach["GR"]
    frac_union = float(union[stance].mean()) if stance.any() else float("nan")
    ok = bool(np.isfinite(frac_union) and frac_union >= _ALMOST_ANY_FRACTION)
    out.append(
        _entry(
            "one_step_almost_any_point",
            "Results, Fig. OneStepRegion",
            "This implies that if we consider control policies with variable angle of attack, "
            "almost any point in the section can be rendered stable",
            f"at least {_ALMOST_ANY_FRACTION:.0%} of the vertices of the stance domain r < r0 "
            "have, in some gait, a one-step angle into |vy| < 1e-3 m/s",
            {
                **grid,
                "fraction_union_stance_domain": _f(frac_union),
                "fraction_union_disk": _f(union.mean()),
                "n_stance_domain": int(stance.sum()),
            },
            ok,
            f"{100 * frac_union:.1f}% of the stance domain (r < r0) can be brought to |vy| < "
            "1e-3 m/s in one step by some gait.",
        )
    )

    # 10. transitions exist
    pairs = [str(p) for p in regions["pair"].values]
    counts = {
        p: int(np.isfinite(regions["transition_alpha"].sel(pair=p).values).sum()) for p in pairs
    }
    conf = regions["transition_alpha"].attrs.get("direct_check_confirmed")
    samp = regions["transition_alpha"].attrs.get("direct_check_sampled")
    checks = {}
    if conf is not None and samp is not None:
        for p, c, s in zip(pairs, np.atleast_1d(conf), np.atleast_1d(samp), strict=True):
            checks[p] = {"confirmed": int(c), "sampled": int(s)}
    ok = len(counts) == 4 and all(v > 0 for v in counts.values())
    out.append(
        _entry(
            "transitions_exist",
            "Results, transition regions",
            "In Fig. TransRegion we show transitions starting at E_n^i and arriving at V^j(2 deg) "
            "for (R->GR), (GR->W), (W->GR), (W->R)",
            "for each of the four pairs at least one vertex of E_n^i (n >= 1) has a grid angle "
            "whose step of gait j lands in V^j(2 degree) (interpolated viability)",
            {**grid, "n_start_points": counts, "direct_check": checks},
            ok,
            "Transition start points: "
            + ", ".join(f"{p} {counts[p]}" for p in pairs)
            + (
                "; direct re-simulation confirms the landing viability for "
                + ", ".join(f"{checks[p]['confirmed']}/{checks[p]['sampled']}" for p in checks)
                + " sampled transitions."
                if checks
                else "."
            ),
        )
    )

    # 11. viability encloses E_inf (Discussion)
    enc = {}
    for g in ("R", "W", "GR"):
        n_cap = int(at_cap[g].sum())
        enc[g] = _f(np.mean(np.nan_to_num(viab[g][at_cap[g]], nan=0.0) >= 2.0)) if n_cap else None
    present = [v for v in enc.values() if v is not None]
    ok = bool(present) and all(v >= _ENCLOSE_FRACTION for v in present)
    out.append(
        _entry(
            "viability_encloses_einf",
            "Discussion",
            "it is important to notice that V^i(Delta alpha) enclose the E_inf^i region",
            f"at least {_ENCLOSE_FRACTION:.0%} of the cap vertices of every gait with a non-empty "
            "cap set lie in V(2 degree) of that gait",
            {**grid, **{f"fraction_cap_in_V2_{g}": enc[g] for g in enc}},
            ok,
            "Share of cap vertices inside V(2 degree): "
            + ", ".join(
                f"{g} {100 * enc[g]:.1f}%" if enc[g] is not None else f"{g} no cap vertices"
                for g in ("R", "W", "GR")
            )
            + ".",
        )
    )
    return out
