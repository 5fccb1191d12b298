"""The claims of the paper's viability, one-step and transition results, and its Discussion.

An intersection of cap sets (the stand-ins for E_inf) is testable only where both sets are
non-empty and the cap is the paper's; a transition pair exists only where direct
re-simulation confirms at least one of its sampled transitions (the regions record the check
per pair), and the confirmed fraction is reported per pair.
"""

from __future__ import annotations

from itertools import combinations
from typing import Any

import numpy as np
from scipy.stats import spearmanr

from slipgait.analyses.claims.common import Inputs, entry, short
from slipgait.analyses.terms import (
    PAPER_MAX_STEPS,
    STABLE_SET_TEXT,
    VIABILITY_THRESHOLD,
    Verdict,
    disk_fraction,
    is_viable,
)
from slipgait.vocabulary import GAITS, TRANSITION_PAIRS

__all__ = [
    "einf_disjoint",
    "one_step_almost_any_point",
    "one_step_extended_region",
    "stability_implies_viability",
    "transitions_exist",
    "viability_encloses_einf",
    "viability_range",
]

PAPER_VIABILITY_MAX = 10.0  # [degree]
VIABILITY_REL_TOL = 0.25
EXTENDED_FRACTION = 0.10  # "an extense region": at least 10 % of the disk, for every gait
ALMOST_ANY_FRACTION = 0.90  # "almost any point": at least 90 % of the stance domain r < r0
ENCLOSE_FRACTION = 0.99

_V2 = f"V({VIABILITY_THRESHOLD:g} degree)"


def _einf_verdict(d: Inputs, sizes: dict, inter: dict) -> tuple[Verdict, str]:
    text = ", ".join(f"{k} {v}" for k, v in inter.items())
    hit = [k for k, v in inter.items() if v > 0]
    if d.cap < PAPER_MAX_STEPS:
        return Verdict.NOT_TESTABLE, f"max_steps = {d.cap} < the paper's {PAPER_MAX_STEPS}"
    if hit:
        return Verdict.NOT_REPRODUCED, f"intersections {text}: non-empty for {', '.join(hit)}"
    empty = [g for g in GAITS if sizes[f"n_at_cap_{g}"] == 0]
    if empty:
        return Verdict.NOT_TESTABLE, (
            f"cap sets of {', '.join(empty)} are empty: "
            f"{sum(a not in empty and b not in empty for a, b in combinations(GAITS, 2))} of 3 "
            "pairs can intersect"
        )
    return Verdict.REPRODUCED, f"intersections {text}, all three cap sets non-empty"


def einf_disjoint(d: Inputs) -> dict[str, Any]:
    """The record of the empty pairwise intersections of the cap sets (E_inf)."""
    inter = {f"{a}&{b}": int(np.sum(d.on_cap[a] & d.on_cap[b])) for a, b in combinations(GAITS, 2)}
    sizes = {f"n_at_cap_{g}": int(d.on_cap[g].sum()) for g in GAITS}
    verdict, reason = _einf_verdict(d, sizes, inter)
    return entry(
        "einf_disjoint",
        "Results, transition regions",
        "the only way of producing transitions between gaits is to put the system in a region "
        "with finite stability (due to the empty intersection of the E_inf regions)",
        "no vertex reaches the cap in two gaits (pairwise intersections of the cap sets "
        "empty); testable only if every cap set is non-empty (an empty set intersects "
        f"nothing) and max_steps >= {PAPER_MAX_STEPS}",
        {**d.grid, **sizes, "intersections": inter},
        verdict,
        reason,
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


def viability_range(d: Inputs) -> dict[str, Any]:
    """The record of the 0-10 degree range of the viable windows."""
    vmax = {g: float(np.nanmax(d.viab[g], initial=-np.inf)) for g in GAITS}
    overall = max((v for v in vmax.values() if np.isfinite(v)), default=float("nan"))
    if not np.isfinite(overall):
        verdict, reason = Verdict.NOT_TESTABLE, "no viable window in any gait"
    else:
        ok = abs(overall - PAPER_VIABILITY_MAX) <= VIABILITY_REL_TOL * PAPER_VIABILITY_MAX
        verdict = Verdict.REPRODUCED if ok else Verdict.NOT_REPRODUCED
        reason = (
            f"widest window {short(overall)} deg; reproduced iff within "
            f"{VIABILITY_REL_TOL * PAPER_VIABILITY_MAX:g} of {PAPER_VIABILITY_MAX:g}"
        )
    p99 = {
        g: float(np.nanpercentile(d.viab[g], 99)) if np.isfinite(d.viab[g]).any() else float("nan")
        for g in GAITS
    }
    return entry(
        "viability_range",
        "Results, Fig. DARegion",
        "Colors indicate the size of the window, spanning from 0 to 10 degrees",
        f"the widest viable window over all gaits within {VIABILITY_REL_TOL:.0%} of 10 degree",
        {
            **d.grid,
            **{f"max_window_deg_{g}": vmax[g] for g in vmax},
            **{f"p99_window_deg_{g}": p99[g] for g in p99},
        },
        verdict,
        reason,
        "The widest viable windows are "
        + ", ".join(f"{g} {vmax[g]:.1f}" if np.isfinite(vmax[g]) else f"{g} none" for g in GAITS)
        + " degree, against the paper's colour range of 0-10 degree.",
    )


def stability_implies_viability(d: Inputs) -> dict[str, Any]:
    """The record of the rank correlation of step count and window width."""
    rho = {}
    for g in GAITS:
        sel = d.steps[g] >= 1
        s, v = d.steps[g][sel], d.viab[g][sel]
        defined = sel.sum() >= 3 and np.ptp(s) > 0 and np.nanstd(v) > 0
        rho[g] = float(spearmanr(s, v).statistic) if defined else float("nan")
    text = ", ".join(f"spearman_{g} = {short(rho[g])}" for g in GAITS)
    if any(np.isfinite(v) and v <= 0 for v in rho.values()):
        verdict = Verdict.NOT_REPRODUCED
    elif all(np.isfinite(v) for v in rho.values()):
        verdict = Verdict.REPRODUCED
    else:
        verdict = Verdict.NOT_TESTABLE
    return entry(
        "stability_implies_viability",
        "Results, Fig. DARegion",
        "Comparing with Fig. NMSRegion, we see that in general long partial stability implies "
        "wider options for the angle of attack",
        "positive Spearman rank correlation between step count and viable window over the "
        "vertices with >= 1 step, for every gait (undefined where a gait has fewer than 3 "
        "such vertices or constant values)",
        {**d.grid, **{f"spearman_{g}": rho[g] for g in rho}},
        verdict,
        text + "; reproduced iff all > 0",
        "Spearman correlation of step count with window width: "
        + ", ".join(f"{g} {rho[g]:.2f}" if np.isfinite(rho[g]) else f"{g} undefined" for g in GAITS)
        + ".",
    )


def _one_step_reach(d: Inputs) -> dict[str, np.ndarray]:
    """Vertices with a one-step angle into the stable set, per gait."""
    return {
        g: np.isfinite(np.asarray(d.regions["alpha_to_stable"].sel(gait=g).values)) for g in GAITS
    }


def one_step_extended_region(d: Inputs) -> dict[str, Any]:
    """The record of the one-step region into the stable set, per gait."""
    reach = _one_step_reach(d)
    frac = {g: disk_fraction(reach[g], d.weights) for g in GAITS}
    ok = all(frac[g] >= EXTENDED_FRACTION for g in frac)
    return entry(
        "one_step_extended_region",
        "Results, Fig. OneStepRegion",
        "For each gait i, there is at least one angle of attack that maps the current state "
        "of the system into E_inf^i, and this angle exists for an extense region of S",
        f"for every gait, at least {EXTENDED_FRACTION:.0%} of the disk (area-weighted on the "
        f"mesh) has an angle whose step lands in {STABLE_SET_TEXT}",
        {**d.grid, **{f"fraction_{g}": frac[g] for g in frac}},
        Verdict.REPRODUCED if ok else Verdict.NOT_REPRODUCED,
        ", ".join(f"fraction_{g} = {short(frac[g])}" for g in GAITS)
        + f"; reproduced iff all >= {EXTENDED_FRACTION:g}",
        f"A one-step angle into {STABLE_SET_TEXT} exists on "
        + ", ".join(f"{100 * frac[g]:.1f}% ({g})" for g in GAITS)
        + " of the disk.",
    )


def one_step_almost_any_point(d: Inputs) -> dict[str, Any]:
    """The record of the one-step union over the stance domain r < r0."""
    reach = _one_step_reach(d)
    stance = np.asarray(d.regions["r"].values, dtype=np.float64) < d.params.r0
    union = np.logical_or.reduce([reach[g] for g in GAITS])
    # the stance domain's own area is the denominator: a fraction of that part of the disk
    frac_union = disk_fraction(union[stance], d.weights[stance]) if stance.any() else float("nan")
    if not np.isfinite(frac_union):
        verdict, reason = Verdict.NOT_TESTABLE, "no mesh vertex in the stance domain r < r0"
    else:
        ok = frac_union >= ALMOST_ANY_FRACTION
        verdict = Verdict.REPRODUCED if ok else Verdict.NOT_REPRODUCED
        reason = f"fraction = {short(frac_union)}; reproduced iff >= {ALMOST_ANY_FRACTION:g}"
    return entry(
        "one_step_almost_any_point",
        "Results, Fig. OneStepRegion",
        "This implies that if we consider control policies with variable angle of attack, "
        "almost any point in the section can be rendered stable",
        f"at least {ALMOST_ANY_FRACTION:.0%} of the stance domain r < r0 (area-weighted on "
        f"the mesh) has, in some gait, a one-step angle into {STABLE_SET_TEXT}",
        {
            **d.grid,
            "fraction_union_stance_domain": frac_union,
            "fraction_union_disk": disk_fraction(union, d.weights),
            "n_stance_domain": int(stance.sum()),
        },
        verdict,
        reason,
        f"{100 * frac_union:.1f}% of the stance domain (r < r0) can be brought to "
        f"{STABLE_SET_TEXT} in one step by some gait.",
    )


def _direct_checks(d: Inputs, pairs: list[str]) -> dict[str, dict[str, int]]:
    attrs = d.regions["transition_alpha"].attrs
    conf, samp = attrs.get("direct_check_confirmed"), attrs.get("direct_check_sampled")
    if conf is None or samp is None:
        return {}
    return {
        p: {"confirmed": int(c), "sampled": int(s)}
        for p, c, s in zip(pairs, np.atleast_1d(conf), np.atleast_1d(samp), strict=True)
    }


def _pair_state(n_start: int, check: dict | None) -> Verdict:
    """A pair exists iff it has start points and direct simulation confirms one of them."""
    if n_start == 0:
        return Verdict.NOT_REPRODUCED
    if check is None or check["sampled"] == 0:
        return Verdict.NOT_TESTABLE
    return Verdict.REPRODUCED if check["confirmed"] > 0 else Verdict.NOT_REPRODUCED


def transitions_exist(d: Inputs) -> dict[str, Any]:
    """The record of the four transition pairs, confirmed by direct simulation."""
    pairs = [str(p) for p in d.regions["pair"].values]
    counts = {
        p: int(np.isfinite(d.regions["transition_alpha"].sel(pair=p).values).sum()) for p in pairs
    }
    checks = _direct_checks(d, pairs)
    fraction = {
        p: checks[p]["confirmed"] / checks[p]["sampled"]
        if p in checks and checks[p]["sampled"] > 0
        else float("nan")
        for p in pairs
    }
    state = {p: _pair_state(counts[p], checks.get(p)) for p in pairs}
    missing = [x.label for x in TRANSITION_PAIRS if x.label not in pairs]
    if missing or any(s is Verdict.NOT_REPRODUCED for s in state.values()):
        verdict = Verdict.NOT_REPRODUCED
    elif any(s is Verdict.NOT_TESTABLE for s in state.values()):
        verdict = Verdict.NOT_TESTABLE
    else:
        verdict = Verdict.REPRODUCED
    reason = "; ".join(
        f"{p}: {counts[p]} start points, "
        + (
            f"{checks[p]['confirmed']}/{checks[p]['sampled']} confirmed"
            if p in checks
            else "no direct check"
        )
        for p in pairs
    ) + ("; pairs missing: " + ", ".join(missing) if missing else "")
    return entry(
        "transitions_exist",
        "Results, transition regions",
        "In Fig. TransRegion we show transitions starting at E_n^i and arriving at V^j(2 deg) "
        "for " + ", ".join(f"({p.label})" for p in TRANSITION_PAIRS),
        "for each of the four pairs at least one vertex of E_n^i (n >= 1) has a grid angle "
        f"whose step of gait j lands in V^j({VIABILITY_THRESHOLD:g} degree) (interpolated "
        "viability), and direct re-simulation of the sampled transitions confirms at least one "
        "(not testable where a pair has start points but no direct check)",
        {
            **d.grid,
            "n_start_points": counts,
            "direct_check": checks,
            "confirmed_fraction": fraction,
            "n_start_points_confirmed_estimate": {
                p: counts[p] * fraction[p] if np.isfinite(fraction[p]) else float("nan")
                for p in pairs
            },
            "pair_verdict": {p: state[p].value for p in pairs},
        },
        verdict,
        reason,
        "Transition start points: "
        + ", ".join(f"{p} {counts[p]}" for p in pairs)
        + (
            "; direct re-simulation confirms the landing viability for "
            + ", ".join(f"{checks[p]['confirmed']}/{checks[p]['sampled']} ({p})" for p in checks)
            + " sampled transitions."
            if checks
            else "."
        ),
    )


def viability_encloses_einf(d: Inputs) -> dict[str, Any]:
    """The record of V(2 degree) enclosing the cap set of every gait."""
    enc = {}
    for g in GAITS:
        cap_set = d.on_cap[g]
        # a share of the cap vertices (the claim is about points of E_inf), not of the disk
        enc[g] = float(np.mean(is_viable(d.viab[g][cap_set]))) if cap_set.any() else float("nan")
    present = {g: v for g, v in enc.items() if np.isfinite(v)}
    text = ", ".join(f"{g} {short(v)}" for g, v in enc.items())
    if d.cap < PAPER_MAX_STEPS:
        verdict = Verdict.NOT_TESTABLE
        reason = f"max_steps = {d.cap} < the paper's {PAPER_MAX_STEPS}"
    elif not present:
        verdict, reason = Verdict.NOT_TESTABLE, "every cap set is empty"
    else:
        ok = all(v >= ENCLOSE_FRACTION for v in present.values())
        verdict = Verdict.REPRODUCED if ok else Verdict.NOT_REPRODUCED
        empty = [g for g in GAITS if g not in present]
        reason = (
            f"share of cap vertices in {_V2}: {text}; reproduced iff >= {ENCLOSE_FRACTION:g} "
            "for every non-empty cap set"
            + (f" (empty, not tested: {', '.join(empty)})" if empty else "")
        )
    return entry(
        "viability_encloses_einf",
        "Discussion",
        "it is important to notice that V^i(Delta alpha) enclose the E_inf^i region",
        f"at least {ENCLOSE_FRACTION:.0%} of the cap vertices of every gait with a non-empty "
        f"cap set lie in {_V2} of that gait",
        {**d.grid, **{f"fraction_cap_in_V2_{g}": enc[g] for g in enc}},
        verdict,
        reason,
        f"Share of cap vertices inside {_V2}: "
        + ", ".join(
            f"{g} {100 * enc[g]:.1f}%" if np.isfinite(enc[g]) else f"{g} no cap vertices"
            for g in GAITS
        )
        + ".",
    )
