"""The regions dataset: every region of :mod:`slipgait.analyses.regions` on the mesh."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from slipgait.analyses.interpolation import TriangleLocator, build_locator, iterate_table
from slipgait.analyses.regions.finite_stability import agreement, max_consecutive_steps_direct
from slipgait.analyses.regions.stable_step import one_step_to_stable
from slipgait.analyses.regions.transitions import (
    TRANSITION_MIN_STEPS,
    check_transitions_directly,
    transition_angles,
)
from slipgait.analyses.table import OneStepTable, same_points
from slipgait.analyses.terms import STABLE_VY_TOL, VIABILITY_THRESHOLD
from slipgait.analyses.windows import check_grid, viability_windows
from slipgait.maps import numba_threads
from slipgait.params import Params, Tolerances
from slipgait.vocabulary import GAITS, TRANSITION_PAIRS

__all__ = ["compute_regions"]

_AGREEMENT_KEYS = ("equal_fraction", "within_one_fraction", "mean_difference")
#: Seed of the sample of transitions re-checked by direct simulation.
_CHECK_SEED = 20110101


@dataclass
class _GaitRegions:
    """Per-gait results on the mesh (one row of every (gait, point) variable)."""

    table: OneStepTable
    image_hat: tuple[np.ndarray, np.ndarray]
    steps: np.ndarray
    steps_interp: np.ndarray
    width: np.ndarray
    alpha_min: np.ndarray
    alpha_max: np.ndarray
    alpha_stable: np.ndarray
    vy_stable: np.ndarray
    agreement: dict[str, float]


def _check_inputs(maps: xr.Dataset, mesh: xr.Dataset, max_steps: int) -> tuple:
    """Validated (r, vy, alphas) of the mesh and maps."""
    if not 1 <= max_steps <= np.iinfo(np.int16).max:
        raise ValueError(f"max_steps must be in [1, 32767], got {max_steps}")
    r, vy = same_points(maps, mesh, "maps", "mesh")
    alphas = np.asarray(maps["alpha"].values, dtype=np.float64)
    check_grid(alphas)
    return r, vy, alphas


def _gait_regions(
    maps: xr.Dataset,
    gait: str,
    locator: TriangleLocator,
    r: np.ndarray,
    vy: np.ndarray,
    alphas: np.ndarray,
    params: Params,
    tol: Tolerances,
    max_steps: int,
) -> _GaitRegions:
    """Viability, finite stability (direct and interpolated) and the stable step of one gait."""
    table = OneStepTable.from_maps(maps, gait)
    success = table.success
    width, wmin, wmax = viability_windows(alphas, success)
    # the chains start from the tabulated first step (the same simulation, done once)
    steps = max_consecutive_steps_direct(
        gait, r, vy, alphas, success, max_steps, params, tol, first_image=(table.r, table.vy)
    )
    rh_img, vyh_img = table.hat_images(params)
    per_alpha = iterate_table(locator, table, params, max_steps)
    steps_interp = per_alpha.max(axis=0) if per_alpha.size else np.zeros_like(steps)
    a_stable, vy_stable = one_step_to_stable(gait, r, vy, alphas, success, table.vy, params, tol)
    return _GaitRegions(
        table=table,
        image_hat=(rh_img, vyh_img),
        steps=steps,
        steps_interp=steps_interp,
        width=width,
        alpha_min=wmin,
        alpha_max=wmax,
        alpha_stable=a_stable,
        vy_stable=vy_stable,
        agreement=agreement(steps, steps_interp),
    )


def _transitions(
    per_gait: dict[str, _GaitRegions],
    locator: TriangleLocator,
    r: np.ndarray,
    vy: np.ndarray,
    alphas: np.ndarray,
    params: Params,
    tol: Tolerances,
) -> tuple[np.ndarray, dict[str, tuple[int, int]]]:
    """Transition angles of every pair and the direct checks of a sample of them."""
    trans = np.full((len(TRANSITION_PAIRS), r.size), np.nan)
    rng = np.random.default_rng(_CHECK_SEED)
    checks = {}
    for k, pair in enumerate(TRANSITION_PAIRS):
        start, target = per_gait[pair.start.name], per_gait[pair.target.name]
        start_ok = start.steps >= TRANSITION_MIN_STEPS
        trans[k], _, _ = transition_angles(
            locator, start_ok, alphas, target.table.success, *target.image_hat, target.width
        )
        checks[pair.label] = check_transitions_directly(
            pair.target.name, r, vy, trans[k], alphas, params, tol, rng
        )
    return trans, checks


def _dataset(
    per_gait: dict[str, _GaitRegions],
    trans: np.ndarray,
    checks: dict[str, tuple[int, int]],
    mesh: xr.Dataset,
    alphas: np.ndarray,
    max_steps: int,
) -> xr.Dataset:
    """The regions dataset (no CF attributes: the data layer adds them when writing)."""

    def rows(name: str) -> np.ndarray:
        return np.stack([getattr(per_gait[g], name) for g in GAITS])

    gp = ("gait", "point")
    ds = xr.Dataset(
        data_vars={
            "steps": (gp, rows("steps").astype(np.int16)),
            "steps_interp": (gp, rows("steps_interp").astype(np.int16)),
            "viability": (gp, rows("width")),
            "viability_alpha_min": (gp, rows("alpha_min")),
            "viability_alpha_max": (gp, rows("alpha_max")),
            "alpha_to_stable": (gp, rows("alpha_stable")),
            "vy_after_stable_step": (gp, rows("vy_stable")),
            "transition_alpha": (("pair", "point"), trans),
        },
        coords={
            "gait": ("gait", list(GAITS)),
            "pair": ("pair", [p.label for p in TRANSITION_PAIRS]),
            **{
                name: ("point", np.asarray(mesh[name].values, dtype=np.float64))
                for name in ("r", "vy", "r_hat", "vy_hat")
            },
        },
        attrs={
            "title": "Region analyses of the section S (finite stability, viability, transitions)",
            "max_steps": np.int32(max_steps),
            "stable_vy_tol": STABLE_VY_TOL,
            "transition_viability": VIABILITY_THRESHOLD,
            "transition_min_steps": np.int32(TRANSITION_MIN_STEPS),
            "alpha_min": float(alphas[0]),
            "alpha_max": float(alphas[-1]),
            "n_alpha": np.int32(alphas.size),
        },
    )
    for key in _AGREEMENT_KEYS:
        ds["steps_interp"].attrs[f"agreement_{key}"] = np.array(
            [per_gait[g].agreement[key] for g in GAITS], dtype=np.float64
        )
    for i, what in enumerate(("confirmed", "sampled")):
        ds["transition_alpha"].attrs[f"direct_check_{what}"] = np.array(
            [checks[p.label][i] for p in TRANSITION_PAIRS], dtype=np.int32
        )
    return ds


def compute_regions(
    maps: xr.Dataset,
    mesh: xr.Dataset,
    params: Params,
    tol: Tolerances,
    max_steps: int,
    threads: int,
) -> xr.Dataset:
    """Finite stability, viability, one step to the stable set and transitions on the mesh.

    See :mod:`slipgait.analyses.regions` for the exact definitions.

    Parameters
    ----------
    maps : xarray.Dataset
        One-step maps on the mesh vertices, dims ``alpha`` [degree] and ``point``.
    mesh : xarray.Dataset
        The mesh (:func:`slipgait.mesh.disk_mesh`): ``triangles`` (triangle, corner) and point
        coordinates ``r``, ``vy``, ``r_hat``, ``vy_hat``.
    params : slipgait.Params
        Model parameters (the maps' energy).
    tol : slipgait.Tolerances
        Integrator tolerances of the maps, used for the direct simulations too (the
        finite-stability chains start from the tabulated first step).
    max_steps : int
        Cap of the finite-stability count (the paper: 25) [-].
    threads : int
        Number of numba threads to use [-].

    Returns
    -------
    xarray.Dataset
        Dims ``gait`` (R, W, GR), ``pair`` (R->GR, GR->W, W->GR, W->R) and ``point``; variables
        ``steps``, ``steps_interp``, ``viability``, ``viability_alpha_min``,
        ``viability_alpha_max``, ``alpha_to_stable``, ``vy_after_stable_step``,
        ``transition_alpha``. No CF attributes: the data layer
        (:func:`slipgait.data.attrs.apply_cf_attrs`) adds them when the dataset is written.

    Raises
    ------
    ValueError
        If ``max_steps`` or ``threads`` is out of range, or maps and mesh do not match.
    """
    max_steps = int(max_steps)
    r, vy, alphas = _check_inputs(maps, mesh, max_steps)
    locator = build_locator(mesh["r_hat"].values, mesh["vy_hat"].values, mesh["triangles"].values)
    with numba_threads(threads):
        per_gait = {
            g: _gait_regions(maps, g, locator, r, vy, alphas, params, tol, max_steps) for g in GAITS
        }
        trans, checks = _transitions(per_gait, locator, r, vy, alphas, params, tol)
    return _dataset(per_gait, trans, checks, mesh, alphas, max_steps)
