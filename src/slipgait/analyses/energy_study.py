"""Energy study: region sizes and self-stable angle ranges against the total energy.

The paper works at one energy (820 J). This module measures, for each energy of a parameter
study, how large the paper's regions of the section S are and which angles of attack keep each
gait going, so that one can read off at which energies walking (W) and running (R) coexist and
at which energies a transition between them is possible.

Definitions (the exact choices; the book's energy-study chapter repeats them)
---------------------------------------------------------------------------
Area fraction of the disk
    Every region of :mod:`slipgait.analyses.regions` is a set of mesh vertices. Its size is the
    integral
    over the energy disk (hat coordinates, where the disk is round) of the piecewise-linear
    interpolant, on the mesh triangles, of the region's 0/1 indicator, divided by the area of
    the meshed disk. That integral is the sum of the vertex weights ``w_i`` of the region's
    vertices, ``w_i`` = one third of the area of every triangle that has vertex i (lumped
    areas, :func:`vertex_areas`), so the fraction is in [0, 1] and the whole disk is 1.
    The denominator is the whole disk, including its part r >= r0 where no stance is possible;
    ``frac_stance_domain`` (exact, from the circle-segment formula) gives the size of the part
    r < r0.
``frac_at_least_one_step`` (gait)
    Points with ``steps >= 1``: some grid angle gives one successful step (E_n, n >= 1).
``frac_finite_stable`` (gait)
    Points with ``steps >= max_steps``: the stand-in for E_inf (the paper's 25-step plateau).
``frac_viable_2deg`` (gait)
    Points with ``viability >= 2`` degree: V(2 degree).
``frac_one_step_to_stable`` (gait)
    Points with a finite ``alpha_to_stable``: one step maps them into |vy| < 1e-3 m/s.
``mean_steps`` (gait)
    Area-weighted mean of ``steps`` over the points with ``steps >= 1`` (the paper's "average
    of 10 steps" for running is this number at 820 J); NaN if there are none.
``frac_transition``, ``n_transition_points`` (pair)
    Points with a finite ``transition_alpha`` of the pair (a step of the objective gait from
    E_n, n >= 1, of the start gait into V(2 degree) of the objective gait), as an area fraction
    and as a vertex count. A transition is *possible* at an energy iff the count is >= 1.
``plateau`` (gait, alpha), ``plateau_alpha_min`` / ``_max`` / ``_width`` (gait)
    ``plateau`` is 1 at a grid angle alpha iff at least one mesh vertex makes ``max_steps``
    consecutive steps of the gait under the constant angle alpha, counted by direct simulation
    (:func:`slipgait.constant_alpha_steps`, the same count as the regions' ``steps``, which is
    its maximum over alpha). Only vertices with ``steps = max_steps`` whose tabulated first step
    at alpha succeeds can qualify, so only those are simulated, most nearly fixed first (smallest
    one-step displacement), stopping at the first one that reaches the cap: the answer is exact
    for the grid, not a sample. ``_min`` and ``_max`` are the smallest and largest such angle
    [degree]; ``_width`` is the total length of the runs of consecutive plateau angles
    ((n - 1) * d_alpha for a run of n grid angles, as the regions' viability width), which is
    ``_max - _min`` when the plateau angles form one run. All NaN where there is none. These are
    the constant angles of attack that sustain the gait on the paper's 25-step plateau.
``self_stable_alpha_min`` / ``_max`` / ``_width`` (gait)
    From the fixed points of the one-step maps (``fixed_points.nc`` of the energy, when the
    workflow computes it; ``has_fixed_points`` says whether it did): the angle intervals with a
    linearly stable fixed point (:func:`self_stable_ranges`: the bisection-refined intervals
    of :mod:`slipgait.analyses.fixed_points` where recorded, else runs of grid angles with
    ``stable == 1``); their smallest and largest end and their total length [degree]. NaN where
    no stable fixed point was found or there is no fixed-points dataset.
Coexistence and walk-run transitions (:func:`coexistence_summary`)
    W and R *coexist* at an energy by a criterion if both gaits meet it there: plateau regions
    (``frac_finite_stable > 0``) or stable fixed points (finite ``self_stable_alpha_min``). A
    W -> R transition is possible where the pair W->R has a transition point; R -> W where R->GR
    and GR->W both have one (the regions dataset has no direct R->W pair: via GR it takes two
    steps, each of which lands in the next gait's V(2 degree)).
"""

from __future__ import annotations

import datetime as _dt
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr

from slipgait.data.attrs import GAIT_DIM, PAIR_DIM, apply_cf_attrs
from slipgait.data.io import open_dataset
from slipgait.maps import numba_threads

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from slipgait import Params, Tolerances

__all__ = [
    "ENERGY_STUDY",
    "ENERGY_STUDY_FIGURES",
    "ENERGY_SUMMARY",
    "FIXED_POINTS",
    "VIABILITY_THRESHOLD",
    "angle_range",
    "coexistence_summary",
    "collect_energy_study",
    "disk_fraction_below",
    "flagged_intervals",
    "plateau_angles",
    "plot_energy_angles",
    "plot_energy_study",
    "region_sizes",
    "self_stable_angles",
    "self_stable_ranges",
    "summarize_energy",
    "vertex_areas",
    "write_energy_figures",
]

#: Dataset of the whole study, in the results folder (``results_dir/energy_study.nc``).
ENERGY_STUDY = "energy_study.nc"
#: Per-energy summary, in each energy folder (``results_dir/E{energy}/energy_summary.nc``).
ENERGY_SUMMARY = "energy_summary.nc"
#: Fixed points of the one-step maps, in each energy folder, when the workflow computes them.
FIXED_POINTS = "fixed_points.nc"
#: Figures of the study, in ``results_dir/figures/``: region sizes and angle ranges.
ENERGY_STUDY_FIGURES = ("energy_study.png", "energy_study_angles.png")
#: Viable window of ``frac_viable_2deg`` [degree] (the paper's V(2 degree)).
VIABILITY_THRESHOLD = 2.0

_FRACTION_NAMES = (
    "frac_at_least_one_step",
    "frac_finite_stable",
    "frac_viable_2deg",
    "frac_one_step_to_stable",
)
_RANGE_SUFFIXES = ("_alpha_min", "_alpha_max", "_alpha_width")
_SAME_ACROSS_ENERGIES = ("param_m", "param_k", "param_r0", "param_g", "max_steps")


# --------------------------------------------------------------------------------------------
# region sizes


def vertex_areas(mesh: xr.Dataset) -> np.ndarray:
    """Lumped areas of the mesh vertices in hat coordinates.

    Parameters
    ----------
    mesh : xarray.Dataset
        Mesh with ``triangles`` (triangle, corner) and point coordinates ``r_hat``, ``vy_hat``
        [m] (:func:`slipgait.mesh.disk_mesh`).

    Returns
    -------
    numpy.ndarray
        Weight of each vertex, one third of the area of every triangle it belongs to [m^2],
        shape (n_point,). The weights sum to the area of the meshed disk; the integral of a
        piecewise-linear field over the mesh is the weighted sum of its vertex values.

    Raises
    ------
    ValueError
        If the mesh lacks a variable or a triangle index is out of range.
    """
    for name in ("triangles", "r_hat", "vy_hat"):
        if name not in mesh.variables:
            raise ValueError(f"mesh dataset lacks {name!r}")
    x = np.asarray(mesh["r_hat"].values, dtype=np.float64)
    y = np.asarray(mesh["vy_hat"].values, dtype=np.float64)
    tri = np.asarray(mesh["triangles"].values, dtype=np.int64)
    if tri.ndim != 2 or tri.shape[1] != 3:
        raise ValueError(f"mesh triangles must have shape (n, 3), got {tri.shape}")
    if tri.size and (tri.min() < 0 or tri.max() >= x.size):
        raise ValueError("mesh triangles name a vertex index outside 0..n_point-1")
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    area = 0.5 * np.abs((x[b] - x[a]) * (y[c] - y[a]) - (x[c] - x[a]) * (y[b] - y[a]))
    weights = np.zeros(x.size, dtype=np.float64)
    for corner in (a, b, c):
        np.add.at(weights, corner, area / 3.0)
    return weights


def disk_fraction_below(L: float, x_max: float) -> float:  # noqa: N803 - the paper's symbol
    """Exact area fraction of the disk of radius L where the first coordinate is below x_max.

    Parameters
    ----------
    L : float
        Disk radius [m] (> 0).
    x_max : float
        Bound on the first hat coordinate [m] (for r < r0: x_max = m g / k).

    Returns
    -------
    float
        Fraction of the disk ``x^2 + y^2 <= L^2`` with ``x < x_max``, in [0, 1].

    Raises
    ------
    ValueError
        If L is not finite and positive.
    """
    if not (math.isfinite(L) and L > 0.0):
        raise ValueError(f"disk radius L must be finite and positive, got {L!r}")
    d = float(x_max)
    if d >= L:
        return 1.0
    if d <= -L:
        return 0.0
    segment = L * L * math.acos(d / L) - d * math.sqrt(L * L - d * d)  # part with x >= d
    return 1.0 - segment / (math.pi * L * L)


def _check_same_points(regions: xr.Dataset, mesh: xr.Dataset) -> None:
    n_mesh = mesh.sizes.get("point")
    n_reg = regions.sizes.get("point")
    if n_mesh != n_reg:
        raise ValueError(f"regions has {n_reg} points but the mesh has {n_mesh} vertices")
    for name in ("r_hat", "vy_hat"):
        if name in regions.variables and not np.allclose(
            regions[name].values, mesh[name].values, rtol=0.0, atol=1e-12
        ):
            raise ValueError(f"regions point coordinate {name!r} does not match the mesh vertices")


def _labels(ds: xr.Dataset, dim: str, expected: Sequence[str]) -> list[str]:
    if dim not in ds.coords:
        raise ValueError(f"dataset lacks the {dim!r} coordinate")
    labels = [str(v) for v in ds[dim].values]
    missing = [v for v in expected if v not in labels]
    if missing:
        raise ValueError(f"dataset lacks {dim} values {missing}")
    return labels


def _max_steps(regions: xr.Dataset, max_steps: int | None) -> int:
    if max_steps is None:
        if "max_steps" not in regions.attrs:
            raise ValueError("regions dataset has no max_steps attribute: pass max_steps")
        max_steps = regions.attrs["max_steps"]
    value = int(np.asarray(max_steps).item())
    if value < 1:
        raise ValueError(f"max_steps must be a positive integer, got {max_steps!r}")
    return value


def region_sizes(
    regions: xr.Dataset, mesh: xr.Dataset, max_steps: int | None = None
) -> dict[str, dict[str, float]]:
    """Area fractions of the disk covered by each region of one energy, per gait and pair.

    See the module docstring for the definitions.

    Parameters
    ----------
    regions : xarray.Dataset
        Output of :func:`slipgait.analyses.regions.compute_regions`: ``steps``, ``viability``,
        ``alpha_to_stable`` (gait, point) and ``transition_alpha`` (pair, point).
    mesh : xarray.Dataset
        The mesh the regions were computed on.
    max_steps : int, optional
        Cap of the step count [-]; default: the ``max_steps`` attribute of ``regions``.

    Returns
    -------
    dict
        ``{name: {label: value}}`` with the gait quantities ``frac_at_least_one_step``,
        ``frac_finite_stable``, ``frac_viable_2deg``, ``frac_one_step_to_stable`` [-],
        ``mean_steps`` [-] (labels R, W, GR) and the pair quantities ``frac_transition`` [-],
        ``n_transition_points`` [-] (labels R->GR, GR->W, W->GR, W->R).

    Raises
    ------
    ValueError
        If a variable, gait or pair is missing, or regions and mesh have other points.
    """
    for name in ("steps", "viability", "alpha_to_stable", "transition_alpha"):
        if name not in regions:
            raise ValueError(f"regions dataset lacks variable {name!r}")
    _check_same_points(regions, mesh)
    _labels(regions, "gait", GAIT_DIM)
    _labels(regions, "pair", PAIR_DIM)
    cap = _max_steps(regions, max_steps)
    w = vertex_areas(mesh)
    total = float(w.sum())
    if not total > 0.0:
        raise ValueError("mesh has zero area")

    def frac(mask: np.ndarray) -> float:
        return float(w[mask].sum() / total)

    out: dict[str, dict[str, float]] = {name: {} for name in (*_FRACTION_NAMES, "mean_steps")}
    for gait in GAIT_DIM:
        steps = np.asarray(regions["steps"].sel(gait=gait).values, dtype=np.int64)
        viab = np.asarray(regions["viability"].sel(gait=gait).values, dtype=np.float64)
        a_st = np.asarray(regions["alpha_to_stable"].sel(gait=gait).values, dtype=np.float64)
        reached = steps >= 1
        out["frac_at_least_one_step"][gait] = frac(reached)
        out["frac_finite_stable"][gait] = frac(steps >= cap)
        out["frac_viable_2deg"][gait] = frac(np.nan_to_num(viab, nan=-1.0) >= VIABILITY_THRESHOLD)
        out["frac_one_step_to_stable"][gait] = frac(np.isfinite(a_st))
        wr = w[reached]
        out["mean_steps"][gait] = (
            float(np.sum(wr * steps[reached]) / wr.sum()) if wr.sum() > 0 else float("nan")
        )
    out["frac_transition"] = {}
    out["n_transition_points"] = {}
    for pair in PAIR_DIM:
        found = np.isfinite(np.asarray(regions["transition_alpha"].sel(pair=pair).values))
        out["frac_transition"][pair] = frac(found)
        out["n_transition_points"][pair] = int(found.sum())
    return out


# --------------------------------------------------------------------------------------------
# angle ranges


def flagged_intervals(alphas_deg: np.ndarray, flags: np.ndarray) -> list[tuple[float, float]]:
    """Intervals of consecutive flagged grid angles.

    Parameters
    ----------
    alphas_deg : numpy.ndarray
        Strictly increasing angles [degree], shape (n,).
    flags : numpy.ndarray
        Bool, shape (n,).

    Returns
    -------
    list of (float, float)
        ``(first, last)`` angle of every maximal run of consecutive flagged angles [degree],
        in increasing order (an isolated angle gives ``(a, a)``).

    Raises
    ------
    ValueError
        If the shapes differ or the angles are not strictly increasing.
    """
    alphas = np.asarray(alphas_deg, dtype=np.float64).reshape(-1)
    flags = np.asarray(flags, dtype=bool).reshape(-1)
    if alphas.shape != flags.shape:
        raise ValueError(f"alphas {alphas.shape} and flags {flags.shape} must have one shape")
    if alphas.size > 1 and not np.all(np.diff(alphas) > 0):
        raise ValueError("angles must be strictly increasing")
    edges = np.diff(np.concatenate([[0], flags.astype(np.int8), [0]]))
    starts = np.flatnonzero(edges == 1)
    stops = np.flatnonzero(edges == -1) - 1
    return [(float(alphas[a]), float(alphas[b])) for a, b in zip(starts, stops, strict=True)]


def angle_range(intervals: Sequence[tuple[float, float]]) -> tuple[float, float, float]:
    """Extent and total length of a set of angle intervals.

    Parameters
    ----------
    intervals : sequence of (float, float)
        Disjoint intervals ``(lo, hi)`` with ``lo <= hi`` [degree].

    Returns
    -------
    alpha_min, alpha_max, width : float
        Smallest ``lo``, largest ``hi`` and the summed lengths ``sum(hi - lo)`` [degree]; all
        NaN for no interval. On a grid (:func:`flagged_intervals`) an isolated angle has length
        0 and a run of n angles (n - 1) times the spacing, as the regions' viability windows.

    Raises
    ------
    ValueError
        If an interval has ``lo > hi`` or a non-finite end.
    """
    if len(intervals) == 0:
        return float("nan"), float("nan"), float("nan")
    lo = np.array([float(a) for a, _ in intervals])
    hi = np.array([float(b) for _, b in intervals])
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)) and np.all(lo <= hi)):
        raise ValueError(f"angle intervals must be finite with lo <= hi, got {list(intervals)}")
    return float(lo.min()), float(hi.max()), float(np.sum(hi - lo))


def plateau_angles(
    regions: xr.Dataset,
    maps: xr.Dataset,
    params: Params,
    tol: Tolerances,
    max_steps: int | None = None,
    threads: int = 1,
    first_batch: int = 16,
) -> np.ndarray:
    """Grid angles under which some mesh vertex makes ``max_steps`` steps, per gait.

    Parameters
    ----------
    regions : xarray.Dataset
        Regions of the maps (its ``steps`` is the maximum over the grid of the counts
        simulated here).
    maps : xarray.Dataset
        One-step maps on the mesh vertices (dims ``alpha``, ``point``).
    params : slipgait.Params
        Model parameters of the maps.
    tol : slipgait.Tolerances
        Integrator tolerances of the maps.
    max_steps : int, optional
        Cap [-]; default: the ``max_steps`` attribute of ``regions``.
    threads : int, optional
        Numba threads for the simulations [-].
    first_batch : int, optional
        Vertices simulated together at first at one angle; each further batch is four times
        larger [-].

    Returns
    -------
    numpy.ndarray
        Bool, shape (3, n_alpha), gaits in the order R, W, GR: True where at least one vertex
        makes ``max_steps`` consecutive steps under that constant angle.

    Raises
    ------
    ValueError
        If maps and regions have other points, or ``first_batch`` is not positive.
    """
    from slipgait import constant_alpha_steps
    from slipgait.analyses.regions import gait_tables

    if int(first_batch) < 1:
        raise ValueError(f"first_batch must be a positive integer, got {first_batch!r}")
    cap = _max_steps(regions, max_steps)
    n_point = maps.sizes.get("point")
    if regions.sizes.get("point") != n_point:
        raise ValueError(
            f"regions has {regions.sizes.get('point')} points but the maps have {n_point}"
        )
    r = np.asarray(maps["r"].values, dtype=np.float64)
    vy = np.asarray(maps["vy"].values, dtype=np.float64)
    if "r" in regions.variables and not np.allclose(regions["r"].values, r, rtol=0, atol=1e-12):
        raise ValueError("regions point coordinate 'r' does not match the maps")
    alphas = np.asarray(maps["alpha"].values, dtype=np.float64)
    rh, vyh = (np.asarray(v, dtype=np.float64) for v in params.to_hat(r, vy))
    flags = np.zeros((len(GAIT_DIM), alphas.size), dtype=bool)
    with numba_threads(threads):
        for g, gait in enumerate(GAIT_DIM):
            at_cap = np.asarray(regions["steps"].sel(gait=gait).values) >= cap
            if not at_cap.any():
                continue
            success, r_img, vy_img = gait_tables(maps, gait)
            rh_img, vyh_img = (
                np.asarray(v, dtype=np.float64) for v in params.to_hat(r_img, vy_img)
            )
            for a in range(alphas.size):
                idx = np.flatnonzero(at_cap & success[a])
                if idx.size == 0:
                    continue
                move = np.hypot(rh_img[a, idx] - rh[idx], vyh_img[a, idx] - vyh[idx])
                idx = idx[np.argsort(move, kind="stable")]
                start, size = 0, int(first_batch)
                while start < idx.size and not flags[g, a]:
                    part = idx[start : start + size]
                    n = constant_alpha_steps(
                        gait, r[part], vy[part], alphas[a : a + 1], cap, params, tol
                    )
                    flags[g, a] = bool(np.any(np.asarray(n) >= cap))
                    start += size
                    size *= 4
    return flags


def self_stable_angles(fixed_points: xr.Dataset) -> tuple[np.ndarray, np.ndarray]:
    """Angles with a linearly stable fixed point, per gait, from a fixed-points dataset.

    Parameters
    ----------
    fixed_points : xarray.Dataset
        Dataset with a ``gait`` coordinate (R, W, GR), an ``alpha`` coordinate [degree] and a
        variable ``stable`` (1 = linearly stable fixed point) with dims ``gait`` and ``alpha``
        and possibly more (several fixed points per angle); an angle counts if any of its fixed
        points is stable.

    Returns
    -------
    alphas : numpy.ndarray
        The dataset's angles [degree], shape (n_alpha,).
    stable : numpy.ndarray
        Bool, shape (3, n_alpha), gaits in the order R, W, GR.

    Raises
    ------
    ValueError
        If ``stable``, the gait or the alpha coordinate is missing.
    """
    if "stable" not in fixed_points:
        raise ValueError("fixed-points dataset lacks variable 'stable'")
    stable = fixed_points["stable"]
    for dim in ("gait", "alpha"):
        if dim not in stable.dims:
            raise ValueError(f"fixed-points variable 'stable' lacks dimension {dim!r}")
    _labels(fixed_points, "gait", GAIT_DIM)
    extra = [d for d in stable.dims if d not in ("gait", "alpha")]
    is_stable = (stable.fillna(0) == 1).any(dim=extra) if extra else stable.fillna(0) == 1
    is_stable = is_stable.transpose("gait", "alpha")
    alphas = np.asarray(fixed_points["alpha"].values, dtype=np.float64)
    out = np.stack([np.asarray(is_stable.sel(gait=g).values, dtype=bool) for g in GAIT_DIM])
    return alphas, out


def self_stable_ranges(fixed_points: xr.Dataset) -> dict[str, list[tuple[float, float]]]:
    """Angle intervals with a linearly stable fixed point, per gait.

    The fixed-points dataset of :func:`slipgait.analyses.fixed_points.fixed_points_dataset` records
    the
    intervals refined by bisection in its global attributes ``self_stable_ranges_{gait}`` (JSON
    list of ``[alpha_min, alpha_max]`` [degree]); they are used where present. Otherwise the
    intervals are the runs of consecutive grid angles of :func:`self_stable_angles`.

    Parameters
    ----------
    fixed_points : xarray.Dataset
        Fixed points of one energy.

    Returns
    -------
    dict
        ``{gait: [(alpha_min, alpha_max), ...]}`` for R, W, GR [degree].

    Raises
    ------
    ValueError
        If a ``self_stable_ranges_{gait}`` attribute is not a JSON list of pairs, or the
        dataset has neither those attributes nor a ``stable`` variable.
    """
    out: dict[str, list[tuple[float, float]]] = {}
    grid = None
    for g, gait in enumerate(GAIT_DIM):
        key = f"self_stable_ranges_{gait}"
        if key in fixed_points.attrs:
            try:
                pairs = json.loads(str(fixed_points.attrs[key]))
                out[gait] = [(float(a), float(b)) for a, b in pairs]
            except (TypeError, ValueError) as err:
                raise ValueError(
                    f"fixed-points attribute {key} is not a JSON list of [alpha_min, alpha_max]: "
                    f"{fixed_points.attrs[key]!r}"
                ) from err
            continue
        if grid is None:
            grid = self_stable_angles(fixed_points)
        out[gait] = flagged_intervals(grid[0], grid[1][g])
    return out


# --------------------------------------------------------------------------------------------
# datasets


def _provenance(ds: xr.Dataset) -> dict[str, Any]:
    keys = ("param_", "tolerance_")
    return {k: v for k, v in ds.attrs.items() if k.startswith(keys)}


def summarize_energy(
    regions: xr.Dataset,
    mesh: xr.Dataset,
    maps: xr.Dataset,
    params: Params,
    tol: Tolerances,
    fixed_points: xr.Dataset | None = None,
    max_steps: int | None = None,
    threads: int = 1,
) -> xr.Dataset:
    """Region sizes and angle ranges of one energy.

    Parameters
    ----------
    regions : xarray.Dataset
        Regions of the energy (:func:`slipgait.analyses.regions.compute_regions`).
    mesh : xarray.Dataset
        Its mesh.
    maps : xarray.Dataset
        Its one-step maps (for the plateau angles).
    params : slipgait.Params
        Model parameters (with the energy) [SI units].
    tol : slipgait.Tolerances
        Integrator tolerances of the maps.
    fixed_points : xarray.Dataset, optional
        Fixed points of the one-step maps (see :func:`self_stable_angles`); without it the
        ``self_stable_*`` variables are NaN and ``has_fixed_points`` is 0.
    max_steps : int, optional
        Cap [-]; default: the ``max_steps`` attribute of ``regions``.
    threads : int, optional
        Numba threads for the plateau simulations [-].

    Returns
    -------
    xarray.Dataset
        Scalar coordinate ``energy`` [J]; dims ``gait``, ``pair``, ``alpha``; the variables of
        the module docstring, with CF attributes from :mod:`slipgait.data.attrs`, the provenance
        global attributes and ``max_steps``.

    Raises
    ------
    ValueError
        If the inputs do not belong together (points, energy) or lack a variable, or a
        variable has no CF attributes in :mod:`slipgait.data.attrs`.
    """
    from slipgait.data.datasets import with_provenance

    cap = _max_steps(regions, max_steps)
    for name, ds in (("regions", regions), ("mesh", mesh), ("maps", maps)):
        e = ds.attrs.get("param_energy", ds.attrs.get("energy"))
        if e is not None and not np.isclose(float(e), params.energy, rtol=1e-12, atol=0.0):
            raise ValueError(f"{name} is at E = {float(e)!r} J but params at {params.energy!r} J")
    sizes = region_sizes(regions, mesh, cap)
    plateau = plateau_angles(regions, maps, params, tol, cap, threads)
    alphas = np.asarray(maps["alpha"].values, dtype=np.float64)
    data: dict[str, Any] = {}
    for name in (*_FRACTION_NAMES, "mean_steps"):
        data[name] = ("gait", np.array([sizes[name][g] for g in GAIT_DIM], dtype=np.float64))
    data["frac_transition"] = (
        "pair",
        np.array([sizes["frac_transition"][p] for p in PAIR_DIM], dtype=np.float64),
    )
    data["n_transition_points"] = (
        "pair",
        np.array([sizes["n_transition_points"][p] for p in PAIR_DIM], dtype=np.int32),
    )
    data["plateau"] = (("gait", "alpha"), plateau.astype(np.int8))
    ranges = np.array(
        [angle_range(flagged_intervals(alphas, plateau[g])) for g in range(len(GAIT_DIM))]
    )
    for k, suffix in enumerate(_RANGE_SUFFIXES):
        data[f"plateau{suffix}"] = ("gait", ranges[:, k])
    if fixed_points is not None:
        stable_ranges = self_stable_ranges(fixed_points)
        ss = np.array([angle_range(stable_ranges[g]) for g in GAIT_DIM])
    else:
        ss = np.full((len(GAIT_DIM), 3), np.nan)
    for k, suffix in enumerate(_RANGE_SUFFIXES):
        data[f"self_stable{suffix}"] = ("gait", ss[:, k])
    data["has_fixed_points"] = ((), np.int8(fixed_points is not None))
    data["L"] = ((), float(params.L))
    data["frac_stance_domain"] = (
        (),
        disk_fraction_below(params.L, params.r0 - params.r_offset),
    )
    ds = xr.Dataset(
        data_vars=data,
        coords={
            "energy": ((), float(params.energy)),
            "gait": ("gait", list(GAIT_DIM)),
            "pair": ("pair", list(PAIR_DIM)),
            "alpha": ("alpha", alphas),
        },
        attrs={"title": "energy study: region sizes and angle ranges of one energy"},
    )
    ds = apply_cf_attrs(ds)
    return with_provenance(
        ds,
        params,
        tol,
        max_steps=np.int32(cap),
        viability_threshold=VIABILITY_THRESHOLD,
        n_point=np.int32(mesh.sizes["point"]),
    )


def collect_energy_study(summaries: Sequence[str | Path | xr.Dataset]) -> xr.Dataset:
    """Join the per-energy summaries into one dataset along ``energy``.

    Parameters
    ----------
    summaries : sequence of path or xarray.Dataset
        Files written from :func:`summarize_energy` (one per energy, e.g.
        ``results_dir/E{energy}/energy_summary.nc``), or the datasets themselves, in any order.

    Returns
    -------
    xarray.Dataset
        Dims ``energy`` (increasing), ``gait``, ``pair``, ``alpha``; every variable of the
        summaries with ``energy`` prepended; CF attributes from :mod:`slipgait.data.attrs`; global
        attributes: the parameters shared by all energies (``param_m``, ``param_k``,
        ``param_r0``, ``param_g``), the tolerances, ``max_steps``, ``slipgait_version``,
        ``git_commit``, ``created`` and ``energy_git_commits`` (commits of the summaries).

    Raises
    ------
    ValueError
        If there are no summaries, an energy repeats, or they differ in parameters other than
        the energy, tolerances, ``max_steps``, gaits, pairs or angle grid.
    """
    from slipgait import __version__
    from slipgait.data import io

    if len(summaries) == 0:
        raise ValueError("no energy summaries to collect")
    datasets = [s if isinstance(s, xr.Dataset) else open_dataset(s) for s in summaries]
    energies = [float(ds["energy"].values) for ds in datasets]
    if len(set(energies)) != len(energies):
        raise ValueError(f"an energy appears more than once among the summaries: {energies}")
    first = datasets[0]
    ref = _provenance(first)
    for ds, energy in zip(datasets[1:], energies[1:], strict=True):
        prov = _provenance(ds)
        keys = set(prov) | set(ref)
        diff = sorted(
            k for k in keys if k != "param_energy" and not np.array_equal(prov.get(k), ref.get(k))
        )
        diff += [
            k
            for k in ("max_steps", "viability_threshold")
            if not np.array_equal(ds.attrs.get(k), first.attrs.get(k))
        ]
        if diff:
            raise ValueError(
                f"summary of E = {energy:g} J was computed with other settings: {', '.join(diff)}"
            )
        for dim in ("gait", "pair", "alpha"):
            if not np.array_equal(ds[dim].values, first[dim].values):
                raise ValueError(f"summary of E = {energy:g} J has another {dim!r} coordinate")
    order = np.argsort(energies)
    joined = xr.concat(
        [datasets[i].expand_dims("energy") for i in order],
        dim="energy",
        data_vars="all",
        coords="different",
        compat="equals",
        join="exact",
        combine_attrs="drop",
    )
    attrs: dict[str, Any] = {
        "title": "energy study: region sizes and angle ranges against the total energy",
        "Conventions": "CF-1.10",
    }
    attrs.update({k: v for k, v in ref.items() if k != "param_energy"})
    for key in ("max_steps", "viability_threshold", "n_point"):
        if key in first.attrs:
            attrs[key] = first.attrs[key]
    attrs["slipgait_version"] = str(__version__)
    attrs["git_commit"] = io.git_commit()
    attrs["energy_git_commits"] = " ".join(
        sorted({str(ds.attrs.get("git_commit", "unknown")) for ds in datasets})
    )
    attrs["created"] = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    joined.attrs = attrs
    return apply_cf_attrs(joined)


# --------------------------------------------------------------------------------------------
# reading the study


def coexistence_summary(study: xr.Dataset) -> dict[str, Any]:
    """Energies at which walking and running coexist, and where transitions between them exist.

    Parameters
    ----------
    study : xarray.Dataset
        Output of :func:`collect_energy_study`.

    Returns
    -------
    dict
        ``energies`` (list of float [J], increasing) and, each a list of the energies where the
        statement holds:

        - ``plateau``: ``{gait: [...]}``, ``frac_finite_stable > 0`` (a 25-step plateau);
        - ``self_stable``: ``{gait: [...]}``, a stable fixed point exists (empty lists where no
          fixed points were computed; ``fixed_points_energies`` lists where they were);
        - ``viable``: ``{gait: [...]}``, ``frac_viable_2deg > 0`` (one step with a 2° window);
        - ``coexist_viable``: W and R both have a V(2°) region;
        - ``coexist_plateau``: W and R both have a plateau;
        - ``coexist_self_stable``: W and R both have a stable fixed point;
        - ``transition``: ``{pair: [...]}``, the pair has at least one transition point;
        - ``walk_to_run``: a W -> R transition exists (pair W->R);
        - ``run_to_walk``: an R -> W transition through GR exists (pairs R->GR and GR->W).

    Raises
    ------
    ValueError
        If the study lacks a variable.
    """
    need = (
        "frac_finite_stable",
        "frac_viable_2deg",
        "self_stable_alpha_min",
        "has_fixed_points",
        "n_transition_points",
    )
    missing = [name for name in need if name not in study]
    if missing:
        raise ValueError(f"energy study lacks variables {missing}")
    energies = [float(e) for e in study["energy"].values]

    def where(mask: np.ndarray) -> list[float]:
        return [e for e, m in zip(energies, np.asarray(mask, dtype=bool), strict=True) if m]

    plateau = {g: where(study["frac_finite_stable"].sel(gait=g).values > 0.0) for g in GAIT_DIM}
    viable = {g: where(study["frac_viable_2deg"].sel(gait=g).values > 0.0) for g in GAIT_DIM}
    has_fp = study["has_fixed_points"].values == 1
    self_stable = {
        g: where(has_fp & np.isfinite(study["self_stable_alpha_min"].sel(gait=g).values))
        for g in GAIT_DIM
    }
    transition = {p: where(study["n_transition_points"].sel(pair=p).values > 0) for p in PAIR_DIM}
    return {
        "energies": energies,
        "plateau": plateau,
        "self_stable": self_stable,
        "fixed_points_energies": where(has_fp),
        "viable": viable,
        "coexist_viable": [e for e in viable["W"] if e in viable["R"]],
        "coexist_plateau": [e for e in plateau["W"] if e in plateau["R"]],
        "coexist_self_stable": [e for e in self_stable["W"] if e in self_stable["R"]],
        "transition": transition,
        "walk_to_run": list(transition["W->R"]),
        "run_to_walk": [e for e in transition["R->GR"] if e in transition["GR->W"]],
    }


# --------------------------------------------------------------------------------------------
# figures

_GAIT_STYLE = {
    "R": {"color": "tab:red", "marker": "o", "label": "running R"},
    "W": {"color": "tab:blue", "marker": "s", "label": "walking W"},
    "GR": {"color": "tab:green", "marker": "^", "label": "grounded running GR"},
}
_PAIR_STYLE = {
    "R->GR": {"color": "tab:orange", "marker": "o"},
    "GR->W": {"color": "tab:cyan", "marker": "s"},
    "W->GR": {"color": "tab:olive", "marker": "^"},
    "W->R": {"color": "tab:purple", "marker": "D"},
}
_FRACTION_TITLES = {
    "frac_finite_stable": "finite stability: at least max_steps steps",
    "frac_viable_2deg": "viability: window of at least 2°",
    "frac_one_step_to_stable": "one step into |vy| < 1e-3 m/s",
}


def _new_figure(n_rows: int, n_cols: int, size: tuple[float, float]) -> tuple[Figure, Any]:
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    axes = fig.subplots(n_rows, n_cols, squeeze=False)
    return fig, axes


def plot_energy_study(study: xr.Dataset) -> Figure:
    """Region sizes against the energy: one panel per region kind, one line per gait or pair.

    Parameters
    ----------
    study : xarray.Dataset
        Output of :func:`collect_energy_study`.

    Returns
    -------
    matplotlib.figure.Figure
        2 x 2 panels: area fractions of the disk with at least ``max_steps`` steps, with a
        viable window of at least 2°, reaching the stable set in one step (per gait), and with
        a transition step (per pair), against the energy [J].
    """
    energy = np.asarray(study["energy"].values, dtype=np.float64)
    cap = study.attrs.get("max_steps", "max_steps")
    fig, axes = _new_figure(2, 2, (10.0, 7.5))
    for ax, name in zip(axes.flat[:3], _FRACTION_TITLES, strict=True):
        for gait in GAIT_DIM:
            style = _GAIT_STYLE[gait]
            ax.plot(energy, study[name].sel(gait=gait).values, **style, lw=1.5, ms=5)
        ax.set_title(_FRACTION_TITLES[name].replace("max_steps", str(cap)), fontsize=10)
    ax = axes.flat[3]
    for pair in PAIR_DIM:
        ax.plot(
            energy,
            study["frac_transition"].sel(pair=pair).values,
            label=pair,
            **_PAIR_STYLE[pair],
            lw=1.5,
            ms=5,
        )
    ax.set_title("transition step into V(2°) of the target gait", fontsize=10)
    for ax in axes.flat:
        ax.set_xlabel("total energy E [J]")
        ax.set_ylabel("area fraction of the disk")
        ax.set_ylim(bottom=0.0)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Region sizes on the section S against the energy")
    return fig


def plot_energy_angles(study: xr.Dataset) -> Figure:
    """Angles of attack that sustain each gait, against the energy.

    Parameters
    ----------
    study : xarray.Dataset
        Output of :func:`collect_energy_study`.

    Returns
    -------
    matplotlib.figure.Figure
        One panel per gait: a mark at (E, alpha) for every grid angle with a plateau (some
        vertex makes ``max_steps`` constant-angle steps), and, where fixed points were
        computed, a black bar from the smallest to the largest angle with a stable fixed point.
    """
    energy = np.asarray(study["energy"].values, dtype=np.float64)
    alphas = np.asarray(study["alpha"].values, dtype=np.float64)
    cap = study.attrs.get("max_steps", "max_steps")
    fig, axes = _new_figure(1, 3, (12.0, 4.2))
    has_fp = np.asarray(study["has_fixed_points"].values) == 1
    span = float(np.ptp(energy)) if energy.size > 1 else 20.0
    for ax, gait in zip(axes.flat, GAIT_DIM, strict=True):
        style = _GAIT_STYLE[gait]
        flags = np.asarray(study["plateau"].sel(gait=gait).values) == 1
        ie, ia = np.nonzero(flags)
        ax.scatter(
            energy[ie],
            alphas[ia],
            s=12,
            marker="s",
            color=style["color"],
            label=f"plateau ({cap} steps)",
        )
        lo = np.asarray(study["self_stable_alpha_min"].sel(gait=gait).values)
        hi = np.asarray(study["self_stable_alpha_max"].sel(gait=gait).values)
        ok = has_fp & np.isfinite(lo)
        if ok.any():
            ax.vlines(
                energy[ok] + 0.01 * span,
                lo[ok],
                hi[ok],
                color="k",
                lw=2.5,
                label="stable fixed points (smallest to largest angle)",
            )
        ax.set_title(style["label"], fontsize=10)
        ax.set_xlabel("total energy E [J]")
        ax.set_ylabel("angle of attack α [°]")
        ax.set_ylim(alphas.min() - 1.0, alphas.max() + 1.0)
        ax.set_xlim(energy.min() - 0.05 * span, energy.max() + 0.05 * span)
        ax.grid(True, alpha=0.3)
        if ie.size or ok.any():
            ax.legend(fontsize=8, loc="lower right")
        else:
            ax.text(
                0.5,
                0.5,
                "no plateau angle" + ("\nno stable fixed point" if has_fp.any() else ""),
                transform=ax.transAxes,
                ha="center",
                va="center",
                color="0.4",
            )
    fig.suptitle("Constant angles of attack that sustain each gait")
    return fig


def write_energy_figures(study: xr.Dataset, folder: str | Path) -> list[Path]:
    """Draw the figures of the study and write them atomically.

    Parameters
    ----------
    study : xarray.Dataset
        Output of :func:`collect_energy_study`.
    folder : str or Path
        Folder receiving the files named in :data:`ENERGY_STUDY_FIGURES` (created if needed).

    Returns
    -------
    list of Path
        The files written, in the order of :data:`ENERGY_STUDY_FIGURES`.
    """
    from slipgait.data.io import save_figure

    plots = dict(zip(ENERGY_STUDY_FIGURES, (plot_energy_study, plot_energy_angles), strict=True))
    return [save_figure(plot(study), Path(folder) / name) for name, plot in plots.items()]
