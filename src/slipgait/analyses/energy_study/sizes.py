"""Region sizes of one energy: area fractions of the disk per gait and per transition pair."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr

from slipgait.analyses.terms import at_cap, disk_fraction, is_viable, vertex_areas
from slipgait.vocabulary import GAITS, TRANSITION_PAIRS

__all__ = [
    "FRACTION_NAMES",
    "cap_of",
    "check_labels",
    "check_same_points",
    "mesh_weights",
    "region_sizes",
]

#: The per-gait area fractions of :func:`region_sizes`, in the datasets' order.
FRACTION_NAMES = (
    "frac_at_least_one_step",
    "frac_finite_stable",
    "frac_viable_2deg",
    "frac_one_step_to_stable",
)

_PAIRS = tuple(p.label for p in TRANSITION_PAIRS)


def mesh_weights(mesh: xr.Dataset) -> np.ndarray:
    """Lumped vertex areas [m^2] of a mesh dataset (:func:`slipgait.analyses.terms.vertex_areas`).

    Raises
    ------
    ValueError
        If the mesh lacks ``triangles``, ``r_hat`` or ``vy_hat``, or a triangle is malformed.
    """
    for name in ("triangles", "r_hat", "vy_hat"):
        if name not in mesh.variables:
            raise ValueError(f"mesh dataset lacks {name!r}")
    return vertex_areas(mesh["r_hat"].values, mesh["vy_hat"].values, mesh["triangles"].values)


def check_same_points(regions: xr.Dataset, mesh: xr.Dataset) -> None:
    """Raise ValueError unless the regions are on the mesh's vertices."""
    n_mesh = mesh.sizes.get("point")
    n_reg = regions.sizes.get("point")
    if n_mesh != n_reg:
        raise ValueError(f"regions has {n_reg} points but the mesh has {n_mesh} vertices")
    for name in ("r_hat", "vy_hat"):
        if name in regions.variables and not np.allclose(
            regions[name].values, mesh[name].values, rtol=0.0, atol=1e-12
        ):
            raise ValueError(f"regions point coordinate {name!r} does not match the mesh vertices")


def check_labels(ds: xr.Dataset, dim: str, expected: Sequence[str]) -> list[str]:
    """The labels of a dimension; ValueError if the coordinate or an expected label is missing."""
    if dim not in ds.coords:
        raise ValueError(f"dataset lacks the {dim!r} coordinate")
    labels = [str(v) for v in ds[dim].values]
    missing = [v for v in expected if v not in labels]
    if missing:
        raise ValueError(f"dataset lacks {dim} values {missing}")
    return labels


def cap_of(regions: xr.Dataset, max_steps: int | None) -> int:
    """The step cap [-]: ``max_steps``, else the ``max_steps`` attribute of the regions."""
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

    See :mod:`slipgait.analyses.energy_study` for the definitions; the fraction of the disk
    is :func:`slipgait.analyses.terms.disk_fraction` (area-weighted on the mesh).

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
    check_same_points(regions, mesh)
    check_labels(regions, "gait", GAITS)
    check_labels(regions, "pair", _PAIRS)
    cap = cap_of(regions, max_steps)
    w = mesh_weights(mesh)
    if not float(w.sum()) > 0.0:
        raise ValueError("mesh has zero area")
    out: dict[str, dict[str, float]] = {name: {} for name in (*FRACTION_NAMES, "mean_steps")}
    for gait in GAITS:
        steps = np.asarray(regions["steps"].sel(gait=gait).values, dtype=np.int64)
        viab = np.asarray(regions["viability"].sel(gait=gait).values, dtype=np.float64)
        a_st = np.asarray(regions["alpha_to_stable"].sel(gait=gait).values, dtype=np.float64)
        reached = steps >= 1
        out["frac_at_least_one_step"][gait] = disk_fraction(reached, w)
        out["frac_finite_stable"][gait] = disk_fraction(at_cap(steps, cap), w)
        out["frac_viable_2deg"][gait] = disk_fraction(is_viable(viab), w)
        out["frac_one_step_to_stable"][gait] = disk_fraction(np.isfinite(a_st), w)
        wr = w[reached]
        out["mean_steps"][gait] = (
            float(np.sum(wr * steps[reached]) / wr.sum()) if wr.sum() > 0 else float("nan")
        )
    out["frac_transition"] = {}
    out["n_transition_points"] = {}
    for pair in _PAIRS:
        found = np.isfinite(np.asarray(regions["transition_alpha"].sel(pair=pair).values))
        out["frac_transition"][pair] = disk_fraction(found, w)
        out["n_transition_points"][pair] = int(found.sum())
    return out
