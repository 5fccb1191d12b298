"""The atlas of self-stable gaits: fixed points of R, W and GR over two parameter planes.

The atlas repeats the fixed-point continuation
(:func:`~slipgait.analyses.fixed_points.fixed_point_curves`) along one model parameter, one
row of angles per parameter value:

- the *k plane*: angle of attack alpha against leg stiffness k, at one energy (Geyer et al.
  2006 mapped walking at E = 816 J);
- the *energy plane*: alpha against the energy E, at one stiffness.

Each row gives, per gait and grid angle, one fixed point r* on the section, its spectral
radius and whether it is stable, and the bisection-refined self-stable angle ranges of the
row. Where a gait has more than one fixed point at an angle (two branches near a fold), the
atlas keeps the stable one if there is one, else the one with the smallest spectral radius:
the atlas asks "is there a self-stable gait here", and that fixed point answers it.

The result is a bare :class:`xarray.Dataset` (CF attributes and provenance come from the
data layer when it is written); :func:`coexistence` reads from it where two gaits are
self-stable at the same parameters.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from slipgait.analyses.fixed_points import JACOBIAN_STEP, JACOBIAN_TOL, fixed_point_curves
from slipgait.params import Params, Tolerances
from slipgait.vocabulary import GAITS, Gait

__all__ = [
    "ATLAS_AXES",
    "AtlasRow",
    "atlas_dataset",
    "atlas_row",
    "atlas_slice",
    "coexistence",
    "slice_variables",
]

#: The two parameters the atlas varies, each the name of its dimension and of its
#: :class:`~slipgait.params.Params` field: leg stiffness k [N/m] and energy [J].
ATLAS_AXES: tuple[str, ...] = ("k", "energy")

_TITLE = "atlas of the self-stable symmetric fixed points of R, W and GR"


def slice_variables(axis: str) -> dict[str, str]:
    """Names of the variables of one plane of the atlas, by quantity.

    Parameters
    ----------
    axis : {"k", "energy"}
        The parameter of the plane.

    Returns
    -------
    dict
        ``{"r_star": "r_star_k", "spectral_radius": ..., "stable": ..., "n_fixed_points": ...,
        "stable_alpha_min": ..., "stable_alpha_max": ..., "stable_width": ...}``.
    """
    if axis not in ATLAS_AXES:
        raise ValueError(f"atlas axis must be one of {', '.join(ATLAS_AXES)}, got {axis!r}")
    names = (
        "r_star",
        "spectral_radius",
        "stable",
        "n_fixed_points",
        "stable_alpha_min",
        "stable_alpha_max",
        "stable_width",
    )
    return {name: f"{name}_{axis}" for name in names}


@dataclass(frozen=True)
class AtlasRow:
    """The fixed points of every gait over the angle grid at one parameter set.

    Attributes
    ----------
    r_star : numpy.ndarray
        (gait, alpha) fixed point leg length on the section [m]; NaN where there is none.
    spectral_radius : numpy.ndarray
        (gait, alpha) spectral radius of the linearised map [-]; NaN where there is none.
    stable : numpy.ndarray
        bool (gait, alpha): the fixed point is linearly stable.
    n_fixed_points : numpy.ndarray
        int (gait, alpha): symmetric fixed points found.
    ranges : list of list of (float, float)
        Per gait, the refined self-stable angle ranges [degree].
    """

    r_star: NDArray
    spectral_radius: NDArray
    stable: NDArray
    n_fixed_points: NDArray
    ranges: list[list[tuple[float, float]]]


def _pick(r: NDArray, rho: NDArray, stable: NDArray) -> int:
    """Branch kept at one angle: a stable one, else the smallest spectral radius (-1: none)."""
    exists = np.isfinite(r)
    if not exists.any():
        return -1
    key = np.where(exists, np.where(np.isfinite(rho), rho, np.inf), np.nan)
    # a stable branch first (its rho < 1 is the smallest anyway unless rho is unknown)
    key = np.where(stable & exists, -1.0, key)
    return int(np.nanargmin(key))


def atlas_row(
    alphas_deg: Sequence[float] | NDArray,
    params: Params,
    tol: Tolerances | None = None,
    gaits: Sequence[str] = GAITS,
    n_grid: int = 401,
) -> AtlasRow:
    """Fixed points, spectral radius and self-stable ranges of each gait at one parameter set.

    Parameters
    ----------
    alphas_deg : array_like
        Strictly increasing angle grid [degree].
    params : Params
        Model parameters and energy of the row.
    tol : Tolerances, optional
        Integrator tolerances of the root search.
    gaits : sequence of str, optional
        Gaits (default R, W, GR).
    n_grid : int, optional
        Points of the diameter scanned per angle [-].

    Returns
    -------
    AtlasRow
    """
    curves = fixed_point_curves(alphas_deg, gaits, params, tol, n_grid=n_grid, refine=True)
    rho_all = curves.spectral_radius()
    n_gait, _, n_alpha = curves.r.shape
    r_star = np.full((n_gait, n_alpha), np.nan)
    rho = np.full((n_gait, n_alpha), np.nan)
    stable = np.zeros((n_gait, n_alpha), dtype=bool)
    for gi in range(n_gait):
        for i in range(n_alpha):
            b = _pick(curves.r[gi, :, i], rho_all[gi, :, i], curves.stable[gi, :, i])
            if b >= 0:
                r_star[gi, i] = curves.r[gi, b, i]
                rho[gi, i] = rho_all[gi, b, i]
                stable[gi, i] = curves.stable[gi, b, i]
    ranges = [[(x.alpha_min, x.alpha_max) for x in curves.ranges[g]] for g in curves.gaits]
    return AtlasRow(r_star, rho, stable, curves.n_fixed_points.astype(np.int16), ranges)


def _row_job(job: tuple) -> AtlasRow:
    """One row from a picklable tuple (for process pools)."""
    alphas, params, tol, gaits, n_grid = job
    return atlas_row(alphas, params, tol, gaits, n_grid)


def atlas_slice(
    axis: str,
    values: Sequence[float] | NDArray,
    alphas_deg: Sequence[float] | NDArray,
    base: Params,
    tol: Tolerances | None = None,
    gaits: Sequence[str] = GAITS,
    n_grid: int = 401,
    map_rows: Callable[[Callable, Iterable], Iterable] = map,
) -> xr.Dataset:
    """One plane of the atlas: the rows of :func:`atlas_row` for every value of one parameter.

    Parameters
    ----------
    axis : {"k", "energy"}
        The parameter varied [N/m or J]; the others are those of ``base``.
    values : array_like
        Its values, strictly increasing; every one must give a non-empty disk.
    alphas_deg : array_like
        Angle grid [degree].
    base : Params
        The parameters held fixed.
    tol : Tolerances, optional
        Integrator tolerances.
    gaits : sequence of str, optional
        Gaits.
    n_grid : int, optional
        Points of the diameter per angle [-].
    map_rows : callable, optional
        ``map``-like function that computes the rows, e.g. the ``map`` of a process pool
        (rows are independent).

    Returns
    -------
    xarray.Dataset
        Dims (gait, axis, alpha) and (gait, axis, stable_range); variables named by
        :func:`slice_variables`. ``stable_alpha_min/max`` hold the refined ranges (NaN
        padding), ``stable_width`` their total width [degree].

    Raises
    ------
    ValueError
        On a bad axis, grid, or a value without a disk.
    """
    names = slice_variables(axis)
    vals = np.asarray(values, dtype=float)
    if vals.ndim != 1 or vals.size < 1 or (vals.size > 1 and not np.all(np.diff(vals) > 0)):
        raise ValueError(f"{axis} values must be a non-empty increasing 1-D grid")
    alphas = np.asarray(alphas_deg, dtype=float)
    gaits = tuple(Gait.parse(g).name for g in gaits)
    fields = base.as_dict()
    jobs = [(alphas, Params(**{**fields, axis: float(v)}), tol, gaits, n_grid) for v in vals]
    rows = list(map_rows(_row_job, jobs))
    n_range = max([len(rg) for row in rows for rg in row.ranges] + [1])
    lo = np.full((len(gaits), vals.size, n_range), np.nan)
    hi = np.full_like(lo, np.nan)
    for j, row in enumerate(rows):
        for gi, rg in enumerate(row.ranges):
            for q, (a, b) in enumerate(rg):
                lo[gi, j, q], hi[gi, j, q] = a, b
    dims, rdims = ("gait", axis, "alpha"), ("gait", axis, "stable_range")
    stack = lambda attr: np.stack([getattr(row, attr) for row in rows], axis=1)  # noqa: E731
    return xr.Dataset(
        {
            names["r_star"]: (dims, stack("r_star")),
            names["spectral_radius"]: (dims, stack("spectral_radius")),
            names["stable"]: (dims, stack("stable").astype(np.int8)),
            names["n_fixed_points"]: (dims, stack("n_fixed_points")),
            names["stable_alpha_min"]: (rdims, lo),
            names["stable_alpha_max"]: (rdims, hi),
            names["stable_width"]: (("gait", axis), np.nansum(hi - lo, axis=-1)),
        },
        coords={"gait": ("gait", list(gaits)), axis: (axis, vals), "alpha": ("alpha", alphas)},
    )


def atlas_dataset(
    alphas_deg: Sequence[float] | NDArray,
    k_values: Sequence[float] | NDArray,
    energies: Sequence[float] | NDArray,
    base: Params,
    k_plane_energy: float,
    energy_plane_k: float,
    tol: Tolerances | None = None,
    gaits: Sequence[str] = GAITS,
    n_grid: int = 401,
    map_rows: Callable[[Callable, Iterable], Iterable] = map,
) -> xr.Dataset:
    """The atlas: the k plane at ``k_plane_energy`` and the energy plane at ``energy_plane_k``.

    Parameters
    ----------
    alphas_deg : array_like
        Angle grid of both planes [degree].
    k_values : array_like
        Leg stiffnesses of the k plane [N/m].
    energies : array_like
        Energies of the energy plane [J].
    base : Params
        Mass, rest length and gravity (its k and energy are replaced).
    k_plane_energy : float
        Energy of the k plane [J].
    energy_plane_k : float
        Leg stiffness of the energy plane [N/m].
    tol, gaits, n_grid, map_rows
        As for :func:`atlas_slice`.

    Returns
    -------
    xarray.Dataset
        Both planes (see :func:`atlas_slice`), without CF attributes or provenance; global
        attributes ``k_plane_energy`` [J], ``energy_plane_k`` [N/m], the root search's
        ``n_grid``, the Jacobian's settings and the ``coexistence`` summary (JSON).
    """
    k_plane = atlas_slice(
        "k", k_values, alphas_deg, base.with_energy(k_plane_energy), tol, gaits, n_grid, map_rows
    )
    e_base = Params(base.m, energy_plane_k, base.r0, base.g, max(energies))
    e_plane = atlas_slice("energy", energies, alphas_deg, e_base, tol, gaits, n_grid, map_rows)
    # the planes may have different numbers of ranges per row: pad both to the larger
    n_range = max(k_plane.sizes["stable_range"], e_plane.sizes["stable_range"])
    planes = [
        p.pad(stable_range=(0, n_range - p.sizes["stable_range"])) for p in (k_plane, e_plane)
    ]
    ds = xr.merge(planes, combine_attrs="drop")
    ds.attrs = {
        "title": _TITLE,
        "k_plane_energy": float(k_plane_energy),
        "energy_plane_k": float(energy_plane_k),
        "n_grid": int(n_grid),
        "jacobian_step_relative": JACOBIAN_STEP,
        "jacobian_rtol": JACOBIAN_TOL.rtol,
        "jacobian_atol": JACOBIAN_TOL.atol,
        "fixed_point_choice": "per gait and angle: a stable fixed point if there is one, "
        "else the one with the smallest spectral radius",
    }
    if Gait.W.name in ds["gait"].values and Gait.R.name in ds["gait"].values:
        ds.attrs["coexistence"] = json.dumps(coexistence(ds))
    return ds


def _overlap(lo_a: NDArray, hi_a: NDArray, lo_b: NDArray, hi_b: NDArray) -> float | None:
    """Length [degree] of the intersection of two unions of closed intervals (NaN padded).

    None if they do not meet; 0.0 if they meet in single angles only.
    """
    total, meet = 0.0, False
    for a0, a1 in zip(lo_a, hi_a, strict=True):
        for b0, b1 in zip(lo_b, hi_b, strict=True):
            if np.isfinite(a0) and np.isfinite(b0) and min(a1, b1) >= max(a0, b0):
                meet = True
                total += min(a1, b1) - max(a0, b0)
    return total if meet else None


def coexistence(ds: xr.Dataset, first: str = "W", second: str = "R") -> dict:
    """Where two gaits are both self-stable at the same parameters, per plane of the atlas.

    Parameters
    ----------
    ds : xarray.Dataset
        An atlas (:func:`atlas_dataset`) or one plane of it (:func:`atlas_slice`).
    first, second : str, optional
        The two gaits (default walking and running).

    Returns
    -------
    dict
        Per axis present: ``values`` searched ([min, max], count), ``both_stable`` (the axis
        values where each gait has a self-stable range, possibly at different angles),
        ``same_alpha`` (the values where the ranges meet, with the length of the common
        angles [degree]: the same (k, E, alpha) is self-stable for both),
        and per gait the axis values with a self-stable range (``stable_values``) [N/m or J].
    """
    a, b = Gait.parse(first).name, Gait.parse(second).name
    out: dict = {}
    for axis in ATLAS_AXES:
        names = slice_variables(axis)
        if names["stable_width"] not in ds:
            continue
        vals = ds[axis].values
        lo, hi = ds[names["stable_alpha_min"]], ds[names["stable_alpha_max"]]
        # a range may be one grid angle wide (width 0) at the end of the angle grid
        has = {g: np.isfinite(lo.sel(gait=g).values).any(axis=-1) for g in (a, b)}
        both = has[a] & has[b]
        same = []
        for j in np.flatnonzero(both):
            ov = _overlap(
                lo.sel(gait=a).values[j],
                hi.sel(gait=a).values[j],
                lo.sel(gait=b).values[j],
                hi.sel(gait=b).values[j],
            )
            if ov is not None:
                same.append([float(vals[j]), ov])
        out[axis] = {
            "gaits": [a, b],
            "values_searched": [float(vals.min()), float(vals.max()), int(vals.size)],
            "alpha_searched": [float(ds["alpha"].min()), float(ds["alpha"].max())],
            "stable_values": {g: [float(v) for v in vals[has[g]]] for g in (a, b)},
            "both_stable": [float(v) for v in vals[both]],
            "same_alpha": same,
        }
    return out
