"""Model, numerics and reading variants of the claims check: why the claims differ.

A *variant* is a named, documented switch of what the claims are computed from, never a copy
of the claims' code: the paper's numerics (a :class:`~slipgait.Tolerances`), another step
count (the paper's mesh interpolation instead of direct simulation), or another reading of a
sentence of the paper's Methods (how a mean runs, which failures count). Each variant is
evaluated on every claim with :func:`slipgait.analyses.claims.evaluate_claims`; a variant
changes only its inputs (a regions dataset with another step count or window, a reading of
the mean), so every criterion and threshold stays the claims' own.

Variants (:data:`VARIANTS`)
---------------------------
``default``
    The claims as ``claims.json`` computes them (the reference column).
``paper_numerics``
    Maps swept and regions computed with :meth:`slipgait.Tolerances.paper_numerics`
    (Dormand-Prince 5(4) at rtol 1e-6, atol 1e-8, events only at step ends, as MATLAB ode45).
    It needs a sweep of its own, which the caller runs (the workflow's ``claim_variants``
    rule, at a coarser resolution than the default run); the fixed points are those of the
    default numerics.
``interpolated``
    Every step after the first by the paper's linear interpolation in the mesh triangles:
    the regions' ``steps_interp`` replaces ``steps`` (the transitions' start sets are those of
    the direct count).
``mean_all_vertices``, ``mean_area_weighted``, ``mean_over_pairs``
    Readings of "an average of 10 steps" (:data:`~.common.MEAN_READINGS`): over every vertex
    (E_0 counts 0), area-weighted over the vertices with >= 1 step, and over the (vertex,
    angle) pairs with >= 1 step (the constant-angle count of every angle, not the best one).
``paper_failure_rules``, ``paper_failure_rules_one_more``
    The paper fails a step only for y <= 0, a forbidden switch or vx < 0
    (:data:`PAPER_FAILURE_RULES` maps our outcomes to these rules). A step that ends in one
    of our failures the paper's rules do not catch would have gone on in the paper's
    simulation, to an end we cannot know without simulating it. The two variants bracket
    it: ``paper_failure_rules`` (the *upper bound*) counts a constant-angle chain that ends
    in such a failure as reaching the cap; ``paper_failure_rules_one_more`` (the smallest
    change) counts that step as one more successful step and stops the chain there. In both,
    such a first step counts as a success in the viable windows.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import xarray as xr

from slipgait.analyses.claims import CLAIM_IDS, evaluate_claims
from slipgait.analyses.claims.common import MEAN_READINGS
from slipgait.analyses.table import OneStepTable
from slipgait.analyses.terms import Verdict
from slipgait.analyses.windows import viability_windows
from slipgait.maps import numba_threads, step_arrays
from slipgait.params import Params, Tolerances
from slipgait.vocabulary import GAITS, Family, Gait, Outcome, is_success

__all__ = [
    "PAPER_FAILURE_RULES",
    "VARIANTS",
    "ChainCounts",
    "Variant",
    "chain_counts",
    "describe",
    "evaluate_resolution",
    "evaluate_variant",
    "failure_rule_regions",
    "headline",
    "summary_sentences",
    "uncaught",
    "variant_names",
]


@dataclass(frozen=True)
class Variant:
    """One named switch of what the claims are computed from.

    Attributes
    ----------
    name : str
        Identifier (a column of the chapter's table, a key of ``claim_variants.json``).
    kind : str
        "reference", "numerics", "step count", "reading" or "bound" (an upper bound).
    summary : str
        What changes, in one sentence.
    paper : str
        The paper's sentence the variant reads (differently from the claims' reading).
    tolerances : str or None
        Name of a :class:`~slipgait.Tolerances` constructor ("paper_numerics") for a variant
        that needs its own sweep; None otherwise.
    steps : str
        The regions' step count the claims read ("steps" or "steps_interp").
    mean_reading : str
        A key of :data:`~.common.MEAN_READINGS`.
    failure_rules : str
        "ours" (every failure of the kernels), "paper" (the upper bound of the module text) or
        "paper_one_more" (an uncaught failure is one more step, then the chain stops).
    """

    name: str
    kind: str
    summary: str
    paper: str
    tolerances: str | None = None
    steps: str = "steps"
    mean_reading: str = "reached"
    failure_rules: str = "ours"

    def make_tolerances(self, base: Tolerances) -> Tolerances | None:
        """The sweep's tolerances of a numerics variant (``base``'s time limit), else None."""
        if self.tolerances is None:
            return None
        return getattr(Tolerances, self.tolerances)(t_max=base.t_max)

    @property
    def needs_chains(self) -> bool:
        """Whether the variant reads the constant-angle chains (:func:`chain_counts`)."""
        return self.mean_reading == "pairs" or self.failure_rules != "ours"


_AVERAGE = (
    "In despite of the low resolution in the angles, the system can perform an average of "
    "10 steps in R"
)
_FAILS = (
    "If the system falls to the ground (y <= 0), attempts a forbidden transition (e.g. "
    "d-chart to ff-chart), or renders v_x < 0 (motion to the left, 'backwards'), we consider "
    "that the system fails."
)

#: The variants, in the chapter's column order.
VARIANTS: tuple[Variant, ...] = (
    Variant("default", "reference", "the claims as claims.json computes them", ""),
    Variant(
        "paper_numerics",
        "numerics",
        "maps and step counts with Dormand-Prince 5(4) at rtol 1e-6, atol 1e-8, events only "
        "at step ends (Tolerances.paper_numerics())",
        "Simulations were run for constant energy, using the step variable integrator ode45 "
        "(relative tolerance: 1e-6 and absolute tolerance: 1e-8).",
        tolerances="paper_numerics",
    ),
    Variant(
        "interpolated",
        "step count",
        "every step after the first by linear interpolation of the one-step map in the mesh "
        "triangles (steps_interp)",
        "To compute the evolution of an arbitrary initial condition, we used bilinear "
        "interpolation in the triangles of the mesh.",
        steps="steps_interp",
    ),
    Variant(
        "mean_all_vertices",
        "reading",
        "the mean step counts over every vertex of the disk, E_0 included",
        _AVERAGE,
        mean_reading="all",
    ),
    Variant(
        "mean_area_weighted",
        "reading",
        "the mean step counts area-weighted over the vertices with >= 1 step",
        _AVERAGE,
        mean_reading="reached_area",
    ),
    Variant(
        "mean_over_pairs",
        "reading",
        "the mean of the constant-angle counts over the (vertex, angle) pairs with >= 1 step",
        _AVERAGE,
        mean_reading="pairs",
    ),
    Variant(
        "paper_failure_rules",
        "bound",
        "upper bound: a chain ending in a failure the paper's three rules do not catch counts "
        "as reaching the cap, and such a first step counts in the viable windows",
        _FAILS,
        failure_rules="paper",
    ),
    Variant(
        "paper_failure_rules_one_more",
        "bound",
        "smallest change: a step ending in a failure the paper's three rules do not catch "
        "counts as one more step and the chain stops; such a first step counts in the viable "
        "windows",
        _FAILS,
        failure_rules="paper_one_more",
    ),
)


def variant_names() -> tuple[str, ...]:
    """The names of :data:`VARIANTS`, in order."""
    return tuple(v.name for v in VARIANTS)


#: Our failure outcomes against the paper's three rules: ("caught", rule) where a rule of the
#: paper fails the step too; ("uncaught", fate) where none does and the paper's simulation
#: would have gone on; ("not a step", why) where no model step exists to judge.
PAPER_FAILURE_RULES: dict[Outcome, tuple[str, str]] = {
    Outcome.FELL: ("caught", "y <= 0"),
    Outcome.MOVED_BACKWARDS: ("caught", "vx < 0"),
    Outcome.NO_TOUCHDOWN: ("caught", "y <= 0 (the mass falls without touching down)"),
    Outcome.LIFTOFF_BEFORE_TOUCHDOWN: (
        "caught",
        "forbidden switch (a flight phase in a walking step: not the map W_alpha or GR_alpha)",
    ),
    Outcome.WRONG_GAIT: ("caught", "the other gait's map (the sign of rdot at touchdown)"),
    Outcome.LIFTOFF_BEFORE_SECTION: (
        "uncaught",
        "s -> ff is an allowed switch: the paper's simulation flies again, touches down again "
        "under the same angle and goes on to the section or to a caught failure",
    ),
    Outcome.FRONT_LIFTOFF_IN_DOUBLE_STANCE: (
        "uncaught",
        "the d-chart has an event for the back leg only: the front spring goes into tension "
        "and the step goes on",
    ),
    Outcome.SECTION_IN_DOUBLE_STANCE: (
        "uncaught",
        "the section is observed in the s-chart only: the step goes on past it",
    ),
    Outcome.OUTSIDE_STANCE_DOMAIN: (
        "not a step",
        "a start with r >= r0 puts the spring in tension: no model step to judge",
    ),
    Outcome.TIME_LIMIT: ("not a step", "numerical: a chart timed out"),
    Outcome.INVALID_STATE: ("not a step", "numerical: the state left the energy disk"),
    Outcome.INTEGRATOR_FAILURE: ("not a step", "numerical: the integrator gave up"),
}


def uncaught(outcome: np.ndarray, label: np.ndarray | None = None, gait: str = "R") -> np.ndarray:
    """True where an outcome code is a failure of ``gait`` the paper's rules do not catch.

    A double-support failure after touchdown belongs to the gait of its touchdown ``label``
    (the sign of rdot): for W and GR, only the failures with that gait's label count.
    """
    codes = [int(o) for o, (state, _) in PAPER_FAILURE_RULES.items() if state == "uncaught"]
    hit = np.isin(np.asarray(outcome), codes)
    if Gait.parse(gait).family is Family.D and label is not None:
        hit &= np.asarray(label) == Gait.parse(gait).code
    return hit


@dataclass(frozen=True)
class ChainCounts:
    """Constant-angle chains of one gait: their lengths and the outcome that ended them.

    ``steps`` (int16), ``end`` (int8 outcome code; SUCCESS where the chain reached the cap)
    and ``end_gait`` (int8 touchdown label of the last step, the kernels' gait code) have
    shape (n_alpha, n_point).
    """

    steps: np.ndarray
    end: np.ndarray
    end_gait: np.ndarray


def chain_counts(
    maps: xr.Dataset,
    gait: str,
    params: Params,
    tol: Tolerances,
    max_steps: int,
    threads: int | None = None,
) -> ChainCounts:
    """Every constant-angle chain of a gait on the maps' points and angles, by direct simulation.

    The first step is the table's (as :func:`slipgait.constant_alpha_steps`, which counts the
    same steps); each further step is one :func:`slipgait.step_arrays` call over the chains
    still going, so the outcome that ends each chain is known.

    Parameters
    ----------
    maps : xarray.Dataset
        One-step maps (dims ``alpha`` [degree], ``point``).
    gait : str
        "R", "W" or "GR".
    params, tol : slipgait.Params, slipgait.Tolerances
        Model and integrator settings of the maps.
    max_steps : int
        Cap [-].
    threads : int, optional
        Numba threads.

    Returns
    -------
    ChainCounts
    """
    table = OneStepTable.from_maps(maps, gait)
    steps = table.success.astype(np.int16)
    end = np.where(table.success, Outcome.SUCCESS, table.outcome).astype(np.int8)
    code = Gait.parse(gait).code
    label = np.asarray(maps["D_gait"].values) if code != Gait.R.code else np.full(steps.shape, code)
    label = label.astype(np.int8)
    alive = table.success.copy()
    r, vy = table.r.copy(), table.vy.copy()
    alpha = np.broadcast_to(table.alphas[:, None], steps.shape)
    with numba_threads(threads):
        for _ in range(1, int(max_steps)):
            idx = np.nonzero(alive)
            if idx[0].size == 0:
                break
            out = step_arrays(gait, r[idx], vy[idx], alpha[idx], params, tol)
            ok = is_success(out["outcome"])
            steps[idx] += ok.astype(np.int16)
            end[idx] = np.where(ok, Outcome.SUCCESS, out["outcome"]).astype(np.int8)
            label[idx] = out["gait"] if code != Gait.R.code else code
            r[idx], vy[idx] = out["r"], out["vy"]
            alive[idx] = ok
    return ChainCounts(steps=steps, end=end, end_gait=label)


def _labels(maps: xr.Dataset, gait: str) -> np.ndarray | None:
    """Touchdown labels of the maps' first steps of a double-support gait (None for R)."""
    return None if Gait.parse(gait).family is Family.R else np.asarray(maps["D_gait"].values)


def failure_rule_regions(
    regions: xr.Dataset,
    maps: xr.Dataset,
    chains: dict[str, ChainCounts],
    mode: str = "paper",
) -> tuple[xr.Dataset, dict[str, Any]]:
    """The regions under the paper's failure rules (the bounds of the module text).

    Returns the regions with ``steps`` (a chain ending in an uncaught failure reaches the
    cap for ``mode="paper"``, or takes one more step for ``"paper_one_more"``) and
    ``viability`` (such a first step succeeds) replaced, and the shares of uncaught endings
    per gait.
    """
    if mode not in ("paper", "paper_one_more"):
        raise ValueError(f"mode must be 'paper' or 'paper_one_more', got {mode!r}")
    cap = int(regions.attrs["max_steps"])
    out = regions.copy()
    steps = np.asarray(regions["steps"].values).copy()
    width = np.asarray(regions["viability"].values).copy()
    shares: dict[str, Any] = {}
    alphas = np.asarray(maps["alpha"].values, dtype=np.float64)
    for k, g in enumerate(GAITS):
        c = chains[g]
        open_end = uncaught(c.end, c.end_gait, g)
        longer = cap if mode == "paper" else np.minimum(c.steps.astype(np.int32) + 1, cap)
        bound = np.where(open_end, longer, c.steps).max(axis=0)
        steps[k] = np.maximum(steps[k], bound)
        first = OneStepTable.from_maps(maps, g)
        first_open = uncaught(first.outcome, _labels(maps, g), g)
        width[k] = viability_windows(alphas, first.success | first_open)[0]
        failed = c.end != Outcome.SUCCESS
        shares[g] = {
            "share_first_steps_uncaught": float(np.mean(first_open)),
            "share_chain_ends_uncaught": float(open_end.sum() / max(int(failed.sum()), 1)),
            "n_points_raised": int(np.sum(steps[k] > regions["steps"].values[k])),
        }
    out["steps"] = (("gait", "point"), steps.astype(regions["steps"].dtype))
    out["viability"] = (("gait", "point"), width)
    return out, shares


def evaluate_variant(
    variant: Variant,
    maps: xr.Dataset,
    regions: xr.Dataset,
    params: Params,
    mesh: xr.Dataset,
    fixed_points: xr.Dataset | None = None,
    orbits: dict | None = None,
    chains: dict[str, ChainCounts] | None = None,
) -> tuple[list[dict], dict[str, Any]]:
    """The claims under one variant, and the variant's own numbers.

    ``maps`` and ``regions`` are those the variant reads: for a numerics variant, the maps
    and regions computed with its tolerances (:meth:`Variant.make_tolerances`); ``chains``
    (:func:`chain_counts` per gait) is needed where :attr:`Variant.needs_chains`.

    Returns
    -------
    tuple
        The claim records (as :func:`evaluate_claims`) and a dict of extra numbers.
    """
    if variant.needs_chains and chains is None:
        raise ValueError(f"variant {variant.name!r} needs the constant-angle chains")
    extra: dict[str, Any] = {}
    if variant.steps != "steps":
        regions = regions.assign(steps=regions[variant.steps])
    if variant.failure_rules != "ours":
        regions, extra["failure_rules"] = failure_rule_regions(
            regions, maps, chains, variant.failure_rules
        )
    per_alpha = None
    if variant.mean_reading == "pairs":
        per_alpha = {g: chains[g].steps for g in GAITS}
    records = evaluate_claims(
        maps, regions, params, mesh, fixed_points, orbits, variant.mean_reading, per_alpha
    )
    return records, extra


def evaluate_resolution(
    maps: xr.Dataset,
    regions: xr.Dataset,
    params: Params,
    mesh: xr.Dataset,
    tol: Tolerances,
    fixed_points: xr.Dataset | None = None,
    orbits: dict | None = None,
    numerics: dict[str, tuple[xr.Dataset, xr.Dataset]] | None = None,
    with_chains: bool = True,
    threads: int | None = None,
) -> tuple[dict[str, dict[str, dict] | None], dict[str, Any]]:
    """Every variant on one resolution's maps and regions.

    Parameters
    ----------
    maps, regions, mesh : xarray.Dataset
        The resolution's maps, regions (default numerics) and mesh.
    params, tol : slipgait.Params, slipgait.Tolerances
        The model and the default numerics of ``maps``.
    fixed_points, orbits : optional
        The fixed-point evidence of the running basin (default numerics, every variant).
    numerics : dict, optional
        Numerics variant name -> (maps, regions) computed with its tolerances; a numerics
        variant not given is not computed at this resolution (None).
    with_chains : bool, optional
        Compute the constant-angle chains (the "pairs" reading and the failure-rule bound);
        without them those variants are None.
    threads : int, optional
        Numba threads of the chains.

    Returns
    -------
    tuple
        ``variant -> claim id -> {"measured", "verdict", "reason", "headline"}`` (None for a
        variant not computed here) and ``variant -> extra numbers``.
    """
    numerics = numerics or {}
    cap = int(regions.attrs["max_steps"])
    chains = (
        {g: chain_counts(maps, g, params, tol, cap, threads) for g in GAITS}
        if with_chains and any(v.needs_chains for v in VARIANTS)
        else None
    )
    results: dict[str, dict[str, dict] | None] = {}
    extras: dict[str, Any] = {}
    for v in VARIANTS:
        if v.tolerances is not None:
            if v.name not in numerics:
                results[v.name] = None
                continue
            v_maps, v_regions = numerics[v.name]
            # the numerics variant reads its own maps in the claims' own reading
            records, extra = evaluate_variant(
                VARIANTS[0], v_maps, v_regions, params, mesh, fixed_points, orbits
            )
        elif v.needs_chains and chains is None:
            results[v.name] = None
            continue
        else:
            records, extra = evaluate_variant(
                v, maps, regions, params, mesh, fixed_points, orbits, chains
            )
        results[v.name] = {
            r["id"]: {
                "measured": r["measured"],
                "verdict": r["verdict"],
                "reason": r["reason"],
                "headline": headline(r),
            }
            for r in records
        }
        extras[v.name] = extra
    return results, extras


def _fmt(x: Any) -> str:
    if isinstance(x, float):
        return "n/a" if not np.isfinite(x) else f"{x:.3g}"
    return str(x)


def _tri(m: dict) -> str:
    return f"W {m['W']['n_triangles_at_cap']}, GR {m['GR']['n_triangles_at_cap']} triangles"


_HEADLINES = {
    "running_mean_steps": lambda m: f"mean R {_fmt(m['mean_steps_R'])}",
    "plateau_W_GR": _tri,
    "running_hardest": lambda m: "R/W/GR " + "/".join(_fmt(m[f"mean_steps_{g}"]) for g in GAITS),
    "einf_disjoint": lambda m: (
        "caps "
        + "/".join(str(m[f"n_at_cap_{g}"]) for g in GAITS)
        + ", overlaps "
        + "/".join(str(v) for v in m["intersections"].values())
    ),
    "running_basin_invisible": lambda m: f"R at cap {m['n_at_cap_R']} (best {m['max_steps_R']})",
    "running_basin_explained": lambda m: (
        "stable R orbits "
        + str(m["continuation"].get("n_stable_R", 0) + m["search"].get("n_stable_R", 0))
    ),
    "viability_range": lambda m: (
        "widest " + _fmt(max(m[f"max_window_deg_{g}"] for g in GAITS)) + " deg"
    ),
    "stability_implies_viability": lambda m: (
        "rho " + "/".join(_fmt(m[f"spearman_{g}"]) for g in GAITS)
    ),
    "one_step_extended_region": lambda m: (
        "min " + _fmt(min(m[f"fraction_{g}"] for g in GAITS)) + " of disk"
    ),
    "one_step_almost_any_point": lambda m: _fmt(m["fraction_union_stance_domain"]) + " of r < r0",
    "transitions_exist": lambda m: (
        "confirmed "
        + ", ".join(f"{v['confirmed']}/{v['sampled']}" for v in m["direct_check"].values())
    ),
    "viability_encloses_einf": lambda m: (
        "in V2 " + "/".join(_fmt(m[f"fraction_cap_in_V2_{g}"]) for g in GAITS)
    ),
}


def headline(record: dict) -> str:
    """The one measured value of a claim record the chapter's table shows."""
    return _HEADLINES[record["id"]](record["measured"])


_BOUND_NOTES = {"paper": ", an upper bound", "paper_one_more": ", the smallest change"}


def summary_sentences(results: dict[str, dict[str, dict[str, dict]]]) -> dict[str, str]:
    """One sentence per claim not reproduced by the default variant at the default resolution.

    Parameters
    ----------
    results : dict
        ``variant -> claim -> resolution -> {"verdict", ...}`` (``claim_variants.json``).

    Returns
    -------
    dict of str to str
        Claim id -> "reproduced under variant X (resolution)" (the bound variants named as
        such) or "not reproduced under any variant tried".
    """
    notes = {v.name: _BOUND_NOTES.get(v.failure_rules, "") for v in VARIANTS}
    out = {}
    for cid in CLAIM_IDS:
        base = results["default"][cid]["default"]["verdict"]
        if base == Verdict.REPRODUCED:
            continue
        hits = [
            f"{name} ({res}{notes.get(name, '')})"
            for name, claims in results.items()
            for res, rec in claims[cid].items()
            if rec is not None and rec["verdict"] == Verdict.REPRODUCED
        ]
        out[cid] = (
            f"{cid} ({base} at default): reproduced under " + ", ".join(hits) + "."
            if hits
            else f"{cid} ({base} at default): not reproduced under any variant tried."
        )
    return out


def describe() -> dict[str, dict[str, Any]]:
    """Every variant's definition as JSON-ready dicts (name -> fields, reading in words)."""
    return {
        v.name: {**asdict(v), "mean_reading_text": MEAN_READINGS[v.mean_reading]} for v in VARIANTS
    }
