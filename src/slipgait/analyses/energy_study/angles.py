"""Angle ranges of one energy: the plateau angles and the angles with a stable fixed point."""

from __future__ import annotations

import json
from collections.abc import Sequence

import numpy as np
import xarray as xr

from slipgait.analyses.energy_study.sizes import cap_of, check_labels
from slipgait.analyses.table import OneStepTable, same_points
from slipgait.analyses.terms import at_cap
from slipgait.chains import constant_alpha_steps
from slipgait.maps import numba_threads
from slipgait.params import Params, Tolerances
from slipgait.vocabulary import GAITS

__all__ = [
    "angle_range",
    "flagged_intervals",
    "plateau_angles",
    "self_stable_angles",
    "self_stable_ranges",
]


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


def _plateau_at(gait, r, vy, alpha, candidates, cap, params, tol, first_batch) -> bool:
    """True if one of the candidate vertices (most nearly fixed first) reaches the cap."""
    start, size = 0, int(first_batch)
    while start < candidates.size:
        part = candidates[start : start + size]
        n = constant_alpha_steps(gait, r[part], vy[part], np.array([alpha]), cap, params, tol)
        if at_cap(n, cap).any():
            return True
        start += size
        size *= 4  # few simulations where the first candidates reach the cap, all otherwise
    return False


def plateau_angles(
    regions: xr.Dataset,
    maps: xr.Dataset,
    params: Params,
    tol: Tolerances,
    max_steps: int | None = None,
    threads: int = 1,
    first_batch: int = 16,
) -> np.ndarray:
    """Grid angles under which a gait has a plateau (some mesh vertex is at the cap).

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
        Bool, shape (3, n_alpha), gaits in the order of :data:`slipgait.vocabulary.GAITS`:
        True where at least one vertex makes ``max_steps`` consecutive steps under that
        constant angle (:func:`slipgait.analyses.terms.at_cap`).

    Raises
    ------
    ValueError
        If maps and regions have other points, or ``first_batch`` is not positive.
    """
    if int(first_batch) < 1:
        raise ValueError(f"first_batch must be a positive integer, got {first_batch!r}")
    cap = cap_of(regions, max_steps)
    r, vy = same_points(regions, maps, "regions", "maps")
    alphas = np.asarray(maps["alpha"].values, dtype=np.float64)
    rh, vyh = (np.asarray(v, dtype=np.float64) for v in params.to_hat(r, vy))
    flags = np.zeros((len(GAITS), alphas.size), dtype=bool)
    with numba_threads(threads):
        for g, gait in enumerate(GAITS):
            # only a vertex at the cap over the grid can be at the cap under one angle
            on_plateau = at_cap(regions["steps"].sel(gait=gait).values, cap)
            if not on_plateau.any():
                continue
            table = OneStepTable.from_maps(maps, gait)
            rh_img, vyh_img = table.hat_images(params)
            for a in range(alphas.size):
                idx = np.flatnonzero(on_plateau & table.success[a])
                if idx.size == 0:
                    continue
                move = np.hypot(rh_img[a, idx] - rh[idx], vyh_img[a, idx] - vyh[idx])
                idx = idx[np.argsort(move, kind="stable")]
                flags[g, a] = _plateau_at(
                    gait, r, vy, alphas[a], idx, cap, params, tol, first_batch
                )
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
    check_labels(fixed_points, "gait", GAITS)
    extra = [d for d in stable.dims if d not in ("gait", "alpha")]
    is_stable = (stable.fillna(0) == 1).any(dim=extra) if extra else stable.fillna(0) == 1
    is_stable = is_stable.transpose("gait", "alpha")
    alphas = np.asarray(fixed_points["alpha"].values, dtype=np.float64)
    out = np.stack([np.asarray(is_stable.sel(gait=g).values, dtype=bool) for g in GAITS])
    return alphas, out


def self_stable_ranges(fixed_points: xr.Dataset) -> dict[str, list[tuple[float, float]]]:
    """Angle intervals with a linearly stable fixed point, per gait.

    The fixed-points dataset of :func:`slipgait.analyses.fixed_points.fixed_points_dataset`
    records the intervals refined by bisection in its global attributes
    ``self_stable_ranges_{gait}`` (JSON list of ``[alpha_min, alpha_max]`` [degree]); they are
    used where present. Otherwise the intervals are the runs of consecutive grid angles of
    :func:`self_stable_angles`.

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
    for g, gait in enumerate(GAITS):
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
