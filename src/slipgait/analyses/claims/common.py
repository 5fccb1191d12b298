"""What every claim reads, and the form of a claim's record.

A record is a dict::

    {"id": ..., "section": ..., "part": "whole" | "observation" | "explanation",
     "statement": <the paper's words>, "criterion": <how it is judged>,
     "measured": {<numbers>}, "verdict": "reproduced" | "not reproduced" | "not testable here",
     "reason": <the numbers that decide the verdict>, "reproduced": bool,
     "sentence": <one sentence with the numbers>}

``reproduced`` is ``verdict == "reproduced"`` (kept for the readers of the two-state record).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from slipgait.analyses.terms import Verdict, at_cap, vertex_areas
from slipgait.params import Params
from slipgait.vocabulary import GAITS

__all__ = [
    "MEAN_READINGS",
    "PARTS",
    "Inputs",
    "check_inputs",
    "entry",
    "gather_inputs",
    "mean_steps",
    "short",
    "stable_ranges",
]

#: The parts of a claim: a whole claim, or the two halves of a compound one.
PARTS = ("whole", "observation", "explanation")

#: The readings of "an average of n steps" (the paper: "the system can perform an average of
#: 10 steps in R"): which counts the mean runs over, and how they are weighted. "reached" is
#: the claims' reading; the others are variants (slipgait.analyses.claims.variants).
MEAN_READINGS = {
    "reached": "vertex mean of the best count over the vertices with at least one step",
    "all": "vertex mean of the best count over all vertices (E_0 counts 0)",
    "reached_area": "area-weighted mean of the best count over the vertices with at least one step",
    "pairs": "mean of the constant-angle counts over the (vertex, angle) pairs with at least "
    "one step (every angle, not the best one)",
}


@dataclass(frozen=True)
class Inputs:
    """What every claim reads, computed once from the maps, the regions and the mesh.

    ``fixed_points`` (the continuation's dataset) and ``orbits`` (the orbit search's record)
    are None where they were not given: the claims that rest on them are then not testable.
    """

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
    fixed_points: xr.Dataset | None = None
    orbits: dict | None = None
    mean_reading: str = "reached"
    steps_per_alpha: dict[str, np.ndarray] | None = None  # (n_alpha, n_point), "pairs" only

    def mean(self, gait: str) -> float:
        """Mean step count of a gait in this record's reading (:data:`MEAN_READINGS`) [-]."""
        per_alpha = None if self.steps_per_alpha is None else self.steps_per_alpha[gait]
        return mean_steps(self.steps[gait], self.mean_reading, self.weights, per_alpha)

    def reading_note(self) -> str:
        """Empty in the claims' reading of the mean, else the reading in words (criteria)."""
        if self.mean_reading == "reached":
            return ""
        return f" [variant reading of the mean: {MEAN_READINGS[self.mean_reading]}]"


def short(value: Any) -> str:
    """A number as the reasons write it (4 significant digits; NaN as 'undefined')."""
    if isinstance(value, float):
        return "undefined" if not np.isfinite(value) else f"{value:.4g}"
    return str(value)


def entry(
    cid: str,
    section: str,
    statement: str,
    criterion: str,
    measured: dict[str, Any],
    verdict: Verdict,
    reason: str,
    sentence: str,
    part: str = "whole",
) -> dict[str, Any]:
    """One claim's record (see the module docstring)."""
    if part not in PARTS:
        raise ValueError(f"part must be one of {PARTS}, got {part!r}")
    verdict = Verdict(verdict)
    return {
        "id": cid,
        "section": section,
        "part": part,
        "statement": statement,
        "criterion": criterion,
        "measured": measured,
        "verdict": verdict.value,
        "reason": reason,
        "reproduced": verdict is Verdict.REPRODUCED,
        "sentence": sentence,
    }


def mean_steps(
    steps: np.ndarray,
    reading: str = "reached",
    weights: np.ndarray | None = None,
    per_alpha: np.ndarray | None = None,
) -> float:
    """Mean step count [-]; by default over the vertices with at least one step (a vertex mean).

    ``reading`` is one of :data:`MEAN_READINGS`: "all" includes the vertices of E_0,
    "reached_area" weights the vertices by their lumped ``weights`` [m^2], "pairs" averages
    ``per_alpha`` (the constant-angle counts, shape (n_alpha, n_point)) over its entries >= 1.
    NaN where nothing is averaged.
    """
    if reading not in MEAN_READINGS:
        raise ValueError(f"mean reading must be one of {list(MEAN_READINGS)}, got {reading!r}")
    if reading == "pairs":
        if per_alpha is None:
            raise ValueError("the 'pairs' reading needs the constant-angle counts per_alpha")
        steps = np.asarray(per_alpha).ravel()
    if reading == "all":
        return float(np.mean(steps)) if np.size(steps) else float("nan")
    reached = steps >= 1
    if not reached.any():
        return float("nan")
    if reading == "reached_area":
        if weights is None:
            raise ValueError("the 'reached_area' reading needs the vertex weights")
        return float(np.average(steps[reached], weights=np.asarray(weights)[reached]))
    return float(steps[reached].mean())


def _steps(regions: xr.Dataset, gait: str, name: str = "steps") -> np.ndarray:
    return np.asarray(regions[name].sel(gait=gait).values, dtype=np.int64)


def check_inputs(regions: xr.Dataset, mesh: xr.Dataset) -> None:
    """Raise ValueError if the regions or the mesh lack what the claims read."""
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


def _check_evidence(fixed_points: xr.Dataset | None, orbits: dict | None) -> None:
    if fixed_points is not None:
        for name in ("stable", "gait", "alpha"):
            if name not in fixed_points.variables:
                raise ValueError(f"fixed-points dataset lacks {name!r}")
    if orbits is not None:
        for key in ("summary", "orbits", "n_alpha"):
            if key not in orbits:
                raise ValueError(f"orbit search record lacks {key!r}")


def gather_inputs(
    maps: xr.Dataset,
    regions: xr.Dataset,
    params: Params,
    mesh: xr.Dataset,
    fixed_points: xr.Dataset | None = None,
    orbits: dict | None = None,
    mean_reading: str = "reached",
    steps_per_alpha: dict[str, np.ndarray] | None = None,
) -> Inputs:
    """The :class:`Inputs` of one energy (the arguments as for ``evaluate_claims``)."""
    _check_evidence(fixed_points, orbits)
    if mean_reading not in MEAN_READINGS:
        raise ValueError(f"mean reading must be one of {list(MEAN_READINGS)}, got {mean_reading!r}")
    if mean_reading == "pairs" and steps_per_alpha is None:
        raise ValueError("the 'pairs' reading of the mean needs steps_per_alpha")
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
    return Inputs(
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
        fixed_points=fixed_points,
        orbits=orbits,
        mean_reading=mean_reading,
        steps_per_alpha=steps_per_alpha,
    )


def stable_ranges(fixed_points: xr.Dataset, gait: str) -> list[list[float]]:
    """The continuation's refined self-stable ranges of a gait ([alpha_min, alpha_max] [deg])."""
    text = fixed_points.attrs.get(f"self_stable_ranges_{gait}")
    return [list(map(float, x)) for x in json.loads(text)] if text else []
