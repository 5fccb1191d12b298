"""Check of the paper's quantitative statements against the computed regions.

:func:`evaluate_claims` returns one entry per statement of the paper's Results (and one of its
Discussion that the Results figures support). Each entry is a dict::

    {"id": ..., "section": ..., "statement": <the paper's words>, "criterion": <how it is judged>,
     "measured": {<numbers>}, "reproduced": bool, "sentence": <one sentence with the numbers>}

The criteria are fixed here, before looking at any data, and are stated in every entry; they are
never adjusted to a result. The terms are those of :mod:`slipgait.analyses.terms`: a fraction
"of the disk" (or of the stance domain r < r0) is area-weighted on the mesh
(:func:`~slipgait.analyses.terms.disk_fraction`), not a share of vertices; a vertex *at the
cap* (``steps >= max_steps``) is on the plateau, the stand-in for E_inf (the paper's 25-step
cap); the stable set is |vy| < 1e-3 m/s. Measured numbers are floats, NaN where undefined
(the data layer's JSON writer turns NaN into ``null``).
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations
from typing import Any

import numpy as np
import xarray as xr
from scipy.stats import spearmanr

from slipgait.analyses.terms import (
    PAPER_MAX_STEPS,
    STABLE_SET_TEXT,
    VIABILITY_THRESHOLD,
    at_cap,
    disk_fraction,
    is_viable,
    plateau_triangles,
    vertex_areas,
)
from slipgait.params import Params
from slipgait.vocabulary import GAITS, TRANSITION_PAIRS, Gait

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

_R, _W, _GR = Gait.R.name, Gait.W.name, Gait.GR.name
_V2 = f"V({VIABILITY_THRESHOLD:g} degree)"


@dataclass(frozen=True)
class _Inputs:
    """What every claim reads, computed once from the maps, the regions and the mesh."""

    regions: xr.Dataset
    params: Params
    alphas: np.ndarray
    d_alpha: float
    cap: int
    grid: dict[str, Any]
    steps: dict[str, np.ndarray]
    steps_i: dict[str, np.ndarray]
    on_cap: dict[str, np.ndarray]
    viab: dict[str, np.ndarray]
    weights: np.ndarray  # lumped vertex areas [m^2]
    triangles: np.ndarray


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
    """Mean step count over the vertices with at least one step (a vertex mean) [-]."""
    reached = steps >= 1
    return float(steps[reached].mean()) if reached.any() else float("nan")


def _running_mean_steps(d: _Inputs) -> dict[str, Any]:
    mean_r, mean_r_i = _mean_steps(d.steps[_R]), _mean_steps(d.steps_i[_R])
    ok = bool(np.isfinite(mean_r) and abs(mean_r - _PAPER_MEAN_R) <= _MEAN_REL_TOL * _PAPER_MEAN_R)
    reached = d.steps[_R] >= 1
    return _entry(
        "running_mean_steps",
        "Results, finite stability",
        "In despite of the low resolution in the angles, the system can perform an average "
        "of 10 steps in R",
        "mean of the best constant-angle step count of R over the vertices with at least one "
        f"step (E_n, n >= 1), by direct simulation, within {_MEAN_REL_TOL:.0%} of 10",
        {
            **d.grid,
            "mean_steps_R": mean_r,
            "mean_steps_R_interp": mean_r_i,
            "n_points_with_steps": int(np.sum(reached)),
            "median_steps_R": float(np.median(d.steps[_R][reached]))
            if np.any(reached)
            else float("nan"),
        },
        ok,
        f"Running takes on average {mean_r:.1f} steps (direct simulation; {mean_r_i:.1f} by "
        f"mesh interpolation) over the {int(np.sum(reached))} vertices where it takes "
        f"at least one, against the paper's 10.",
    )


def _plateau_w_gr(d: _Inputs) -> dict[str, Any]:
    plateau = {}
    for g in (_W, _GR):
        plateau[g] = {
            "n_points_at_cap": int(d.on_cap[g].sum()),
            "fraction_at_cap": disk_fraction(d.on_cap[g], d.weights),
            "n_triangles_at_cap": int(plateau_triangles(d.on_cap[g], d.triangles).sum()),
            "n_points_at_cap_interp": int(np.sum(at_cap(d.steps_i[g], d.cap))),
        }
    ok = d.cap >= PAPER_MAX_STEPS and all(plateau[g]["n_triangles_at_cap"] > 0 for g in (_W, _GR))
    w, gr = plateau[_W], plateau[_GR]
    return _entry(
        "plateau_W_GR",
        "Results, finite stability",
        "at least 25 steps (maximum calculated) in GR and W ... Particularly for GR and W, we "
        "see that there is a plateau with the maximum number of steps",
        f"max_steps >= {PAPER_MAX_STEPS} and, for both W and GR, at least one mesh triangle "
        "whose three vertices all reach the cap (an area, not isolated points)",
        {**d.grid, _W: w, _GR: gr},
        ok,
        f"At the {d.cap}-step cap, W has {w['n_points_at_cap']} vertices "
        f"({100 * w['fraction_at_cap']:.1f}% of the disk, "
        f"{w['n_triangles_at_cap']} full triangles) and GR has "
        f"{gr['n_points_at_cap']} vertices "
        f"({gr['n_triangles_at_cap']} full triangles).",
    )


def _running_hardest(d: _Inputs) -> dict[str, Any]:
    means = {g: _mean_steps(d.steps[g]) for g in GAITS}
    ok = bool(
        np.isfinite(means[_R])
        and all(np.isfinite(means[g]) and means[_R] < means[g] for g in (_W, _GR))
    )
    return _entry(
        "running_hardest",
        "Results, finite stability",
        "This means that running is more difficult at this energy level than the other two gaits",
        "mean step count (over vertices with >= 1 step) of R below those of W and of GR",
        {**d.grid, **{f"mean_steps_{g}": means[g] for g in means}},
        ok,
        f"Mean step counts are R {means[_R]:.1f}, W {means[_W]:.1f}, GR {means[_GR]:.1f}.",
    )


def _einf_disjoint(d: _Inputs) -> dict[str, Any]:
    inter = {f"{a}&{b}": int(np.sum(d.on_cap[a] & d.on_cap[b])) for a, b in combinations(GAITS, 2)}
    sizes = {f"n_at_cap_{g}": int(d.on_cap[g].sum()) for g in GAITS}
    ok = all(v == 0 for v in inter.values())
    return _entry(
        "einf_disjoint",
        "Results, transition regions",
        "the only way of producing transitions between gaits is to put the system in a region "
        "with finite stability (due to the empty intersection of the E_inf regions)",
        "no vertex reaches the cap in two gaits (pairwise intersections of the cap sets empty)",
        {**d.grid, **sizes, "intersections": inter},
        ok,
        "The cap sets (stand-ins for E_inf) have "
        + ", ".join(f"{g} {sizes['n_at_cap_' + g]}" for g in GAITS)
        + " vertices; their pairwise intersections have "
        + ", ".join(f"{k} {v}" for k, v in inter.items())
        + " vertices"
        + (
            " (an empty set intersects nothing, so this is weak where a cap set is empty)."
            if min(sizes.values()) == 0
            else "."
        ),
    )


def _running_basin_invisible(d: _Inputs) -> dict[str, Any]:
    max_r = int(d.steps[_R].max())
    n_cap = int(d.on_cap[_R].sum())
    ok = n_cap == 0
    grid_text = f"With {d.alphas.size} angles (d_alpha = {d.d_alpha:.4f} degree)"
    return _entry(
        "running_basin_invisible",
        "Results, finite stability",
        "The stable region of R ... is not visible. Although E_inf^R may have some area of "
        "attraction, due to the resolution we used for the angles of attack ... we do not see "
        "it in our results",
        "no vertex reaches the cap in R at this angle grid",
        {
            **d.grid,
            "n_at_cap_R": n_cap,
            "max_steps_R": max_r,
            "n_at_cap_R_interp": int(np.sum(at_cap(d.steps_i[_R], d.cap))),
        },
        ok,
        f"{grid_text} no running vertex reaches the {d.cap}-step cap: the best is {max_r} steps."
        if ok
        else f"{grid_text} {n_cap} running vertices reach the {d.cap}-step cap, so a running "
        f"basin is visible at this resolution.",
    )


def _viability_range(d: _Inputs) -> dict[str, Any]:
    vmax = {g: float(np.nanmax(d.viab[g], initial=-np.inf)) for g in GAITS}
    overall = max((v for v in vmax.values() if np.isfinite(v)), default=float("nan"))
    ok = bool(
        np.isfinite(overall)
        and abs(overall - _PAPER_VIABILITY_MAX) <= _VIABILITY_REL_TOL * _PAPER_VIABILITY_MAX
    )
    p99 = {
        g: float(np.nanpercentile(d.viab[g], 99)) if np.isfinite(d.viab[g]).any() else float("nan")
        for g in GAITS
    }
    return _entry(
        "viability_range",
        "Results, Fig. DARegion",
        "Colors indicate the size of the window, spanning from 0 to 10 degrees",
        f"the widest viable window over all gaits within {_VIABILITY_REL_TOL:.0%} of 10 degree",
        {
            **d.grid,
            **{f"max_window_deg_{g}": vmax[g] for g in vmax},
            **{f"p99_window_deg_{g}": p99[g] for g in p99},
        },
        ok,
        "The widest viable windows are "
        + ", ".join(f"{g} {vmax[g]:.1f}" if np.isfinite(vmax[g]) else f"{g} none" for g in GAITS)
        + " degree, against the paper's colour range of 0-10 degree.",
    )


def _stability_implies_viability(d: _Inputs) -> dict[str, Any]:
    rho = {}
    for g in GAITS:
        sel = d.steps[g] >= 1
        s, v = d.steps[g][sel], d.viab[g][sel]
        defined = sel.sum() >= 3 and np.ptp(s) > 0 and np.nanstd(v) > 0
        rho[g] = float(spearmanr(s, v).statistic) if defined else float("nan")
    ok = all(np.isfinite(v) and v > 0 for v in rho.values())
    return _entry(
        "stability_implies_viability",
        "Results, Fig. DARegion",
        "Comparing with Fig. NMSRegion, we see that in general long partial stability implies "
        "wider options for the angle of attack",
        "positive Spearman rank correlation between step count and viable window over the "
        "vertices with >= 1 step, for every gait",
        {**d.grid, **{f"spearman_{g}": rho[g] for g in rho}},
        ok,
        "Spearman correlation of step count with window width: "
        + ", ".join(f"{g} {rho[g]:.2f}" if np.isfinite(rho[g]) else f"{g} undefined" for g in GAITS)
        + ".",
    )


def _one_step_reach(d: _Inputs) -> dict[str, np.ndarray]:
    """Vertices with a one-step angle into the stable set, per gait."""
    return {
        g: np.isfinite(np.asarray(d.regions["alpha_to_stable"].sel(gait=g).values)) for g in GAITS
    }


def _one_step_extended_region(d: _Inputs) -> dict[str, Any]:
    reach = _one_step_reach(d)
    frac = {g: disk_fraction(reach[g], d.weights) for g in GAITS}
    ok = all(frac[g] >= _EXTENDED_FRACTION for g in frac)
    return _entry(
        "one_step_extended_region",
        "Results, Fig. OneStepRegion",
        "For each gait i, there is at least one angle of attack that maps the current state "
        "of the system into E_inf^i, and this angle exists for an extense region of S",
        f"for every gait, at least {_EXTENDED_FRACTION:.0%} of the disk (area-weighted on the "
        f"mesh) has an angle whose step lands in {STABLE_SET_TEXT}",
        {**d.grid, **{f"fraction_{g}": frac[g] for g in frac}},
        ok,
        f"A one-step angle into {STABLE_SET_TEXT} exists on "
        + ", ".join(f"{100 * frac[g]:.1f}% ({g})" for g in GAITS)
        + " of the disk.",
    )


def _one_step_almost_any_point(d: _Inputs) -> dict[str, Any]:
    reach = _one_step_reach(d)
    stance = np.asarray(d.regions["r"].values, dtype=np.float64) < d.params.r0
    union = np.logical_or.reduce([reach[g] for g in GAITS])
    # the stance domain's own area is the denominator: a fraction of that part of the disk
    frac_union = disk_fraction(union[stance], d.weights[stance]) if stance.any() else float("nan")
    ok = bool(np.isfinite(frac_union) and frac_union >= _ALMOST_ANY_FRACTION)
    return _entry(
        "one_step_almost_any_point",
        "Results, Fig. OneStepRegion",
        "This implies that if we consider control policies with variable angle of attack, "
        "almost any point in the section can be rendered stable",
        f"at least {_ALMOST_ANY_FRACTION:.0%} of the stance domain r < r0 (area-weighted on "
        f"the mesh) has, in some gait, a one-step angle into {STABLE_SET_TEXT}",
        {
            **d.grid,
            "fraction_union_stance_domain": frac_union,
            "fraction_union_disk": disk_fraction(union, d.weights),
            "n_stance_domain": int(stance.sum()),
        },
        ok,
        f"{100 * frac_union:.1f}% of the stance domain (r < r0) can be brought to "
        f"{STABLE_SET_TEXT} in one step by some gait.",
    )


def _transitions_exist(d: _Inputs) -> dict[str, Any]:
    regions = d.regions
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
    ok = len(counts) == len(TRANSITION_PAIRS) and all(v > 0 for v in counts.values())
    return _entry(
        "transitions_exist",
        "Results, transition regions",
        "In Fig. TransRegion we show transitions starting at E_n^i and arriving at V^j(2 deg) "
        "for " + ", ".join(f"({p.label})" for p in TRANSITION_PAIRS),
        "for each of the four pairs at least one vertex of E_n^i (n >= 1) has a grid angle "
        f"whose step of gait j lands in V^j({VIABILITY_THRESHOLD:g} degree) (interpolated "
        "viability)",
        {**d.grid, "n_start_points": counts, "direct_check": checks},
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


def _viability_encloses_einf(d: _Inputs) -> dict[str, Any]:
    enc = {}
    for g in GAITS:
        cap_set = d.on_cap[g]
        # a share of the cap vertices (the claim is about points of E_inf), not of the disk
        enc[g] = float(np.mean(is_viable(d.viab[g][cap_set]))) if cap_set.any() else float("nan")
    present = [v for v in enc.values() if np.isfinite(v)]
    ok = bool(present) and all(v >= _ENCLOSE_FRACTION for v in present)
    return _entry(
        "viability_encloses_einf",
        "Discussion",
        "it is important to notice that V^i(Delta alpha) enclose the E_inf^i region",
        f"at least {_ENCLOSE_FRACTION:.0%} of the cap vertices of every gait with a non-empty "
        f"cap set lie in {_V2} of that gait",
        {**d.grid, **{f"fraction_cap_in_V2_{g}": enc[g] for g in enc}},
        ok,
        f"Share of cap vertices inside {_V2}: "
        + ", ".join(
            f"{g} {100 * enc[g]:.1f}%" if np.isfinite(enc[g]) else f"{g} no cap vertices"
            for g in GAITS
        )
        + ".",
    )


_CLAIMS = (
    _running_mean_steps,
    _plateau_w_gr,
    _running_hardest,
    _einf_disjoint,
    _running_basin_invisible,
    _viability_range,
    _stability_implies_viability,
    _one_step_extended_region,
    _one_step_almost_any_point,
    _transitions_exist,
    _viability_encloses_einf,
)


def _check_inputs(regions: xr.Dataset, mesh: xr.Dataset) -> None:
    for name in ("steps", "steps_interp", "viability", "alpha_to_stable", "transition_alpha"):
        if name not in regions:
            raise ValueError(f"regions dataset lacks variable {name!r}")
    gaits = [str(g) for g in regions["gait"].values]
    for g in GAITS:
        if g not in gaits:
            raise ValueError(f"regions dataset lacks gait {g!r}")
    for name in ("triangles", "r_hat", "vy_hat"):
        if name not in mesh.variables:
            raise ValueError(f"mesh dataset lacks {name!r}")
    if mesh.sizes.get("point") != regions.sizes.get("point"):
        raise ValueError(
            f"regions has {regions.sizes.get('point')} points but the mesh has "
            f"{mesh.sizes.get('point')} vertices"
        )


def _inputs(maps: xr.Dataset, regions: xr.Dataset, params: Params, mesh: xr.Dataset) -> _Inputs:
    alphas = np.asarray(maps["alpha"].values, dtype=np.float64)
    d_alpha = float(np.mean(np.diff(alphas))) if alphas.size > 1 else float("nan")
    cap = int(regions.attrs.get("max_steps", int(regions["steps"].max())))
    grid = {
        "n_alpha": int(alphas.size),
        "alpha_min_deg": float(alphas.min()),
        "alpha_max_deg": float(alphas.max()),
        "d_alpha_deg": d_alpha,
        "n_point": int(regions.sizes["point"]),
        "max_steps": cap,
        "energy_J": float(params.energy),
    }
    steps = {g: _steps(regions, g) for g in GAITS}
    return _Inputs(
        regions=regions,
        params=params,
        alphas=alphas,
        d_alpha=d_alpha,
        cap=cap,
        grid=grid,
        steps=steps,
        steps_i={g: _steps(regions, g, "steps_interp") for g in GAITS},
        on_cap={g: at_cap(steps[g], cap) for g in GAITS},
        viab={
            g: np.asarray(regions["viability"].sel(gait=g).values, dtype=np.float64) for g in GAITS
        },
        weights=vertex_areas(mesh["r_hat"].values, mesh["vy_hat"].values, mesh["triangles"].values),
        triangles=np.asarray(mesh["triangles"].values, dtype=np.int64),
    )


def evaluate_claims(
    maps: xr.Dataset, regions: xr.Dataset, params: Params, mesh: xr.Dataset
) -> list[dict]:
    """Evaluate the paper's quantitative statements on one energy's results.

    Parameters
    ----------
    maps : xarray.Dataset
        One-step maps (for the angle grid).
    regions : xarray.Dataset
        Output of :func:`slipgait.analyses.regions.compute_regions` for the same mesh.
    params : slipgait.Params
        Model parameters of that energy.
    mesh : xarray.Dataset
        The mesh of the regions (``triangles``, ``r_hat``, ``vy_hat``): the area weights of
        the fractions of the disk and the triangles of the plateau.

    Returns
    -------
    list of dict
        One entry per claim, in the order of :data:`CLAIM_IDS`; keys ``id``, ``section``,
        ``statement``, ``criterion``, ``measured`` (numbers; NaN where undefined),
        ``reproduced``, ``sentence``.

    Raises
    ------
    ValueError
        If the regions dataset lacks a gait, a pair or a variable the claims need, or the mesh
        is not the regions' mesh.
    """
    _check_inputs(regions, mesh)
    d = _inputs(maps, regions, params, mesh)
    return [claim(d) for claim in _CLAIMS]
