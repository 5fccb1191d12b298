"""The whole analysis of the paper's example: the records of :func:`analyse`.

1. Direct simulation of the printed sequence from the vertices of a mesh with
   ``check_vertices`` vertices: the first step no branch passes and the shortest window of
   steps ending there that fails from every start point
   (:func:`~.printed.find_obstruction`).
2. The angle of the step before that one is scanned (55-90 degrees, 0.1-degree grid) from a
   pool of directly simulated branches of the preceding steps; the single-digit variants
   (:func:`~.sequence.single_digit_variants`) of the printed angle inside the hull of the
   feasible angles are the candidate misprints; the one closest to the printed value (else
   the feasible angle with most completions) is used.
3. The maps at the angles of both sequences on a mesh of ``n_vertices`` vertices; the
   paper's method on the printed and the corrected sequence, the chosen solution replayed
   by direct simulation, and every interpolated completion too
   (:func:`~.record.interpolated_record`).
4. A direct-simulation solution of the corrected sequence from the branch pool.
5. A constructed example (:func:`~.construction.construct_example`) with its windows and
   robustness.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from slipgait.analyses.transition_example.branches import Branches, gait_names
from slipgait.analyses.transition_example.construction import construct_example
from slipgait.analyses.transition_example.printed import find_obstruction, scan_step_angle
from slipgait.analyses.transition_example.record import (
    build_record,
    direct_details,
    interpolated_record,
    subsample,
)
from slipgait.analyses.transition_example.refine import medoid, refine_search
from slipgait.analyses.transition_example.replay import replay
from slipgait.analyses.transition_example.sequence import (
    ALPHA_RANGE,
    PAPER_ALPHAS,
    single_digit_variants,
)
from slipgait.analyses.transition_example.steps import (
    StepFn,
    direct_step_fn,
    interpolated_step_fn,
    section_maps,
)
from slipgait.mesh import disk_mesh
from slipgait.params import Params, Tolerances, check_alpha_deg

__all__ = ["analyse"]

_SCAN_STEP = 0.1  # grid of the scanned replacement angle [degree]
_POOL_LEVELS, _POOL_PER_SEED, _POOL_ENOUGH = 3, 40, 3000  # direct prefix search sizes [-]


@dataclass
class _Correction:
    """The scan of the step before the first dead one, and the corrected sequence."""

    step: int
    info: dict[str, Any]
    sequence: list[float] | None
    pool: Branches
    pool_r0: NDArray
    pool_vy0: NDArray


def _check_sizes(**sizes: int) -> None:
    for name, value in sizes.items():
        if int(value) != value or value < (2 if name in ("levels", "beam_width") else 12):
            raise ValueError(
                f"{name} must be an integer of at least 12 (2 for levels and "
                f"beam_width), got {value!r}"
            )


def _choose(seq: list[float], step: int, scan: dict[str, Any], info: dict[str, Any]):
    """The replacement angle: the single-digit variant of the printed angle closest to it
    inside the feasible hull, else the feasible angle with the most completions (or None)."""
    feas = scan["feasible_alphas"]
    variants = single_digit_variants(seq[step - 1])
    inside = [v for v in variants if feas and min(feas) <= v <= max(feas)]
    info["feasible_hull"] = [min(feas), max(feas)] if feas else None
    info["single_digit_variants_inside"] = inside
    if inside:
        return min(inside, key=lambda v: (abs(v - seq[step - 1]), v))
    if feas:
        return feas[int(np.argmax(scan["completions"]))]
    return None


def _correct(seq, dead, params, tol, n_transitions, pool_initial, scan_branches, say):
    """Scan the angle of step ``dead - 1`` from a pool of direct branches of the steps before."""
    step = dead - 1
    pre = refine_search(
        seq[: step - 1],
        direct_step_fn(params, tol),
        params,
        n_transitions,
        n_initial=pool_initial,
        levels=_POOL_LEVELS,
        keep=max(10, pool_initial // 170),
        per_seed=_POOL_PER_SEED,
        enough=_POOL_ENOUGH,
        exact=False,
    )
    pool = pre.completions
    say(f"prefix pool: {pool.size} branches after {step - 1} steps")
    cand = np.round(np.arange(ALPHA_RANGE[0], ALPHA_RANGE[1] + 1e-9, _SCAN_STEP), 3)
    scan = scan_step_angle(
        seq, step, cand, subsample(pool, scan_branches), params, tol, n_transitions
    )
    info = {k: v for k, v in scan.items() if k != "branches"}
    info["prefix_search"] = pre.summary()
    choice = _choose(seq, step, scan, info)
    info["chosen_alpha"] = choice
    say(
        f"scan of step {step}: feasible {scan['feasible_alphas']}, variants inside "
        f"{info['single_digit_variants_inside']}, chosen {choice}"
    )
    variant = None
    if choice is not None:
        variant = list(seq)
        variant[step - 1] = float(choice)
    return _Correction(step, info, variant, pool, pre.r0, pre.vy0)


def _direct_solution(corr: _Correction, params, tol, n_transitions, say):
    """The medoid of the pool branches that complete the corrected sequence, replayed."""
    seq = corr.sequence
    sol = scan_step_angle(
        seq, corr.step, np.array([seq[corr.step - 1]]), corr.pool, params, tol, n_transitions
    )["branches"]
    say(f"corrected sequence by simulation: {sol.size} completing branches from the pool")
    if not sol.size:
        return None
    rh, vh = params.to_hat(corr.pool_r0[sol.start], corr.pool_vy0[sol.start])
    pick = medoid(np.stack([rh, vh], 1))
    s0 = int(sol.start[pick])
    gaits = gait_names(sol.gaits[pick])
    r0, vy0 = corr.pool_r0[s0], corr.pool_vy0[s0]
    rep = replay(r0, vy0, seq, gaits, params, tol)
    rec = build_record(
        "paper_corrected_direct",
        "simulation",
        r0,
        vy0,
        seq,
        gaits,
        rep["states"][: rep["completed_steps"]],
        rep,
        params,
        search={
            "completing_branches": int(sol.size),
            "distinct_initial_conditions": int(np.unique(sol.start).size),
        },
    )
    direct_details(rec, params, tol)
    return rec


def _constructed(params, tol, n_steps, beam_width, field_vertices, say):
    ex = construct_example(
        params, tol, n_steps=n_steps, beam_width=beam_width, field_vertices=field_vertices
    )
    if ex is None:
        say("constructed example: no chain completed")
        return None
    rep = replay(ex.r0, ex.vy0, ex.alphas, ex.gaits, params, tol)
    rec = build_record(
        "constructed",
        "simulation",
        ex.r0,
        ex.vy0,
        ex.alphas,
        ex.gaits,
        rep["states"][: rep["completed_steps"]],
        rep,
        params,
        chain=list(ex.chain),
        chains_tried=ex.tried,
        grid_margins=ex.grid_margins,
    )
    direct_details(rec, params, tol)
    say(f"constructed example: chain {ex.chain}, completed {rep['completed_steps']}")
    return rec


def _by_interpolation(name, seq, interp: StepFn, params, tol, n_transitions, info, search, **extra):
    """Search ``seq`` by the paper's method and record its chosen solution."""
    res = refine_search(seq, interp, params, n_transitions, **search)
    rec = interpolated_record(name, seq, res, interp, params, tol, n_transitions, info, **extra)
    return rec, res.summary()


def _paper_records(seq, obstruction, corr, params, tol, n_transitions, n_vertices, search, say):
    """The paper's method on the printed and the corrected sequence; the direct solution."""
    variant = corr.sequence if corr is not None else None
    angles = set(seq) | (set(variant) if variant else set())
    maps = section_maps(sorted(angles), params, tol, n_vertices)
    interp = interpolated_step_fn(maps)
    say(f"maps on {maps.n_vertices} vertices at {len(angles)} angles")
    args = (interp, params, tol, n_transitions, maps.describe(), search)
    rec, summary = _by_interpolation("paper_printed", seq, *args, obstruction=obstruction)
    records = [rec]
    say(f"printed sequence by interpolation: {summary}")
    if variant is not None:
        rec, summary = _by_interpolation("paper_corrected", variant, *args, scan=corr.info)
        say(f"corrected sequence by interpolation: {summary}")
        records.append(rec)
        rec = _direct_solution(corr, params, tol, n_transitions, say)
        if rec is not None:
            records.append(rec)
    return records


def analyse(
    params: Params,
    tol: Tolerances,
    n_vertices: int = 300_000,
    check_vertices: int = 30_000,
    alphas_deg: Sequence[float] = PAPER_ALPHAS,
    n_transitions: int = 3,
    log: Callable[[str], None] | None = None,
    n_initial: int = 200_000,
    levels: int = 8,
    pool_initial: int = 50_000,
    scan_branches: int = 300,
    beam_width: int = 24,
    field_vertices: int = 2000,
) -> list[dict[str, Any]]:
    """The whole analysis of the paper's example; returns the JSON records (one per example).

    The steps are listed in the module notes.

    Parameters
    ----------
    params, tol : Params, Tolerances
        Model and integrator.
    n_vertices : int
        Vertices of the interpolation mesh [-].
    check_vertices : int
        Vertices of the mesh whose vertices are the start points of the direct checks [-].
    alphas_deg : sequence of float
        The printed sequence [degree].
    n_transitions : int
        Transitions of the example [-].
    log : callable, optional
        Receives progress messages.
    n_initial, levels : int
        Initial conditions of level 0 and number of levels of the interpolated searches [-].
    pool_initial : int
        Initial conditions of level 0 of the direct search for the branch pool [-].
    scan_branches : int
        Branches of the pool (evenly subsampled) from which the angle scan starts [-].
    beam_width, field_vertices : int
        Beam width and lookahead-field mesh of the constructed example [-].

    Returns
    -------
    list of dict
        The records (:mod:`~.record`), in the order: printed sequence (interpolation),
        corrected sequence (interpolation) and corrected sequence (simulation) if found,
        constructed example (simulation) if found.
    """
    say = log or (lambda msg: None)
    _check_sizes(
        n_vertices=n_vertices,
        check_vertices=check_vertices,
        n_initial=n_initial,
        levels=levels,
        pool_initial=pool_initial,
        scan_branches=scan_branches,
        beam_width=beam_width,
        field_vertices=field_vertices,
    )
    seq = [float(check_alpha_deg(a)) for a in alphas_deg]
    check = disk_mesh(params, check_vertices)
    cr, cv = np.asarray(check["r"].values), np.asarray(check["vy"].values)

    obstruction = find_obstruction(seq, cr, cv, params, tol, n_transitions)
    say(
        f"direct forward pass of the printed sequence: survivors {obstruction['forward_survivors']}"
    )
    say(f"obstruction window: {obstruction['window']}")
    dead = obstruction["first_dead_step"]
    corr = None
    if dead is not None and dead >= 2:
        corr = _correct(seq, dead, params, tol, n_transitions, pool_initial, scan_branches, say)
    search = {"n_initial": n_initial, "levels": levels}
    records = _paper_records(
        seq, obstruction, corr, params, tol, n_transitions, n_vertices, search, say
    )
    rec = _constructed(params, tol, len(seq), beam_width, field_vertices, say)
    if rec is not None:
        records.append(rec)
    return records
