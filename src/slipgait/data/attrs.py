"""CF attributes of every variable of every dataset of the package.

This module is the one place that says what a variable means: its ``units``
(UDUNITS spelling; ``"1"`` for dimensionless numbers), a short ``long_name`` (at most
:data:`LONG_NAME_MAX` characters, so that xarray's automatic plot labels stay readable:
``viability width [degree]``), a ``description`` that says it in a full sentence and,
for integer codes, ``flag_values`` / ``flag_meanings``. Datasets get their attributes
from :func:`apply_cf_attrs`, which refuses a variable that has no entry here, so
a new variable cannot reach a file without being described.
:func:`slipgait.data.io.write_netcdf` applies them to every dataset it writes.

Nothing here re-declares a term: the descriptions that quote a shared constant are
built from it (the stable set ``|vy| < STABLE_VY_TOL`` and ``V(VIABILITY_THRESHOLD)``
from :mod:`slipgait.analyses.terms`), and the gait and pair dimensions, the gait
labels and the outcome flags come from :mod:`slipgait.vocabulary`.

Datasets (see :data:`DATASET_VARIABLES`):

``mesh``
    dims ``point``, ``triangle``, ``corner``; coordinates ``r_hat``, ``vy_hat``,
    ``r``, ``vy`` on ``point``; ``triangles`` (triangle, corner).
``maps``
    dims ``alpha``, ``point``; the one-step maps R_alpha and D_alpha (W or GR) of
    every mesh vertex for every angle of attack.
``regions``
    dims ``gait`` (R, W, GR), ``pair`` (R->GR, GR->W, W->GR, W->R), ``point``:
    finite stability, viability, one step to the stable set, transitions.
``fixed_points``
    dims ``gait``, ``alpha``, ``eig`` (2): fixed points of the one-step maps and
    their eigenvalues.
``atlas``
    dims ``gait``, ``k``, ``energy``, ``alpha``, ``stable_range``: the fixed points, their
    spectral radius and stability over (alpha, k) at one energy and over (alpha, E) at one
    stiffness (:mod:`slipgait.analyses.atlas`).
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType
from typing import Any

import numpy as np
import xarray as xr

from slipgait.analyses.atlas import ATLAS_AXES, slice_variables
from slipgait.analyses.terms import STABLE_VY_TOL, VIABILITY_THRESHOLD
from slipgait.core.outcomes import GAIT_NAMES, GAIT_NONE
from slipgait.vocabulary import GAITS, TRANSITION_PAIRS, Family, Gait, Outcome

__all__ = [
    "DATASET_VARIABLES",
    "GAIT_DIM",
    "LONG_NAME_MAX",
    "PAIR_DIM",
    "VARIABLE_ATTRS",
    "apply_cf_attrs",
    "cf_attrs",
]

#: Longest ``long_name`` [characters]: xarray writes ``long_name [units]`` on plot axes.
LONG_NAME_MAX = 40

#: Values of the ``gait`` dimension of the regions and fixed-points datasets.
GAIT_DIM: tuple[str, ...] = GAITS

#: Values of the ``pair`` dimension of the regions dataset (start gait -> target gait).
PAIR_DIM: tuple[str, ...] = tuple(pair.label for pair in TRANSITION_PAIRS)


def _sci(value: float) -> str:
    """A number in short scientific notation, as the long names write it (1e-3)."""
    mantissa, exponent = f"{value:e}".split("e")
    mantissa = mantissa.rstrip("0").rstrip(".")
    return f"{mantissa}e{int(exponent)}"


# Phrases of the descriptions that quote a shared term's constant (slipgait.analyses.terms),
# built from it so that the file always says what the analysis used.
_STABLE_SET = f"|vy| < {_sci(STABLE_VY_TOL)} m s-1"
_VIABLE_WINDOW = f"{VIABILITY_THRESHOLD:g} degree"
_VIABLE_SET = f"V({_VIABLE_WINDOW})"


def _outcome(prefix: str, family: str) -> dict[str, Any]:
    return {
        "long_name": f"outcome of the {prefix} step",
        "description": f"outcome code of the {family} step",
        "flag_values": [int(o) for o in Outcome],
        "flag_meanings": " ".join(o.label for o in Outcome),
        "comment": "; ".join(f"{int(o)} {o.label}: {o.description}" for o in Outcome),
    }


def _map_family(prefix: str, family: str) -> dict[str, dict[str, Any]]:
    return {
        f"{prefix}_r": {
            "units": "m",
            "long_name": f"leg length after the {prefix} step",
            "description": f"leg length r on the section S after one {family} step",
        },
        f"{prefix}_vy": {
            "units": "m s-1",
            "long_name": f"vertical velocity after the {prefix} step",
            "description": f"vertical velocity vy on the section S after one {family} step",
        },
        f"{prefix}_vx": {
            "units": "m s-1",
            "long_name": f"horizontal velocity after the {prefix} step",
            "description": f"horizontal velocity vx on the section S after one {family} step",
        },
        f"{prefix}_outcome": _outcome(prefix, family),
        f"{prefix}_step_time": {
            "units": "s",
            "long_name": f"duration of the {prefix} step",
            "description": f"duration of the {family} step from S to S",
        },
        f"{prefix}_step_length": {
            "units": "m",
            "long_name": f"distance travelled in the {prefix} step",
            "description": f"horizontal distance travelled by the body in the {family} step, "
            "S to S",
        },
        f"{prefix}_energy_error": {
            "units": "J",
            "long_name": f"energy error of the {prefix} step",
            "description": f"energy error |E_after - E| of the {family} step",
        },
    }


_COORDS: dict[str, dict[str, Any]] = {
    "alpha": {
        "units": "degree",
        "long_name": "angle of attack",
        "description": "angle of attack (angle of the landing leg from the horizontal)",
    },
    "r": {
        "units": "m",
        "long_name": "leg length",
        "description": "leg length r on the section S (the stance leg vertical)",
    },
    "vy": {
        "units": "m s-1",
        "long_name": "vertical velocity",
        "description": "vertical velocity vy on the section S",
    },
    "r_hat": {
        "units": "m",
        "long_name": "r_hat",
        "description": "hat coordinate r_hat = r - (r0 - m g / k)",
    },
    "vy_hat": {
        "units": "m",
        "long_name": "vy_hat",
        "description": "hat coordinate vy_hat = vy / omega",
    },
    "gait": {
        "long_name": "gait",
        "description": "gait (" + ", ".join(f"{g.name} {g.title}" for g in Gait) + ")",
    },
    "pair": {
        "long_name": "gait transition",
        "description": "gait transition, start gait -> target gait",
    },
    "eig": {
        "units": "1",
        "long_name": "eigenvalue index",
        "description": "index of the eigenvalue of the linearised map",
    },
}

_MESH: dict[str, dict[str, Any]] = {
    "triangles": {
        "units": "1",
        "long_name": "vertices of the mesh triangles",
        "description": "vertex indices of the mesh triangles, counter-clockwise in (r_hat, vy_hat)",
    },
}

_MAPS: dict[str, dict[str, Any]] = {
    **_map_family(Family.R.prefix, "running (R_alpha)"),
    **_map_family(Family.D.prefix, f"double-support (D_alpha, {Gait.W.name} or {Gait.GR.name})"),
    "D_gait": {
        "long_name": "gait of the D step",
        "description": "gait label of the double-support step "
        f"({Gait.W.name}: rdot < 0 at touchdown, {Gait.GR.name}: rdot > 0)",
        # the kernels' labels: 0 for "no gait", then the gaits' codes
        "flag_values": [GAIT_NONE, *(g.code for g in Gait)],
        "flag_meanings": " ".join([GAIT_NAMES[GAIT_NONE], *(g.name for g in Gait)]),
    },
}


def _gait_maps() -> dict[str, dict[str, Any]]:
    """The per-gait view of the maps: one family's variables without prefix, dim ``gait``."""
    family = f"{GAITS[0]}, {GAITS[1]} or {GAITS[2]} (coordinate gait)"
    view = {
        name.removeprefix("R_"): dict(attrs) for name, attrs in _map_family("R", family).items()
    }
    for key in ("r", "vy", "vx"):
        view[f"{key}_after"] = view.pop(key)
    for attrs in view.values():
        attrs["long_name"] = attrs["long_name"].replace("the R step", "the step")
    return view


#: Variables of the per-gait view of a maps dataset (dims ``gait``, ``alpha``, ``point``).
_GAIT_MAPS: dict[str, dict[str, Any]] = _gait_maps()

_REGIONS: dict[str, dict[str, Any]] = {
    "steps": {
        "units": "1",
        "long_name": "steps under a constant angle",
        "description": "number of consecutive successful steps under a constant angle of "
        "attack, best over alpha, capped at max_steps (finite stability E_n)",
    },
    "steps_interp": {
        "units": "1",
        "long_name": "steps under a constant angle (interp.)",
        "description": "number of consecutive successful steps under a constant angle of "
        "attack, best over alpha, by linear interpolation of the one-step maps in the mesh "
        "triangles",
    },
    "viability": {
        "units": "degree",
        "long_name": "viability width",
        "description": "length of the longest contiguous interval of alpha with a successful "
        "step (viability V)",
    },
    "viability_alpha_min": {
        "units": "degree",
        "long_name": "lower end of the viable window",
        "description": "lower end of the longest contiguous interval of alpha with a "
        "successful step",
    },
    "viability_alpha_max": {
        "units": "degree",
        "long_name": "upper end of the viable window",
        "description": "upper end of the longest contiguous interval of alpha with a "
        "successful step",
    },
    "alpha_to_stable": {
        "units": "degree",
        "long_name": "angle into the stable set",
        "description": "angle of attack that maps the point in one step into the stable set "
        + _STABLE_SET,
    },
    "vy_after_stable_step": {
        "units": "m s-1",
        "long_name": "vy after the step into the stable set",
        "description": "vertical velocity on S after the step into the stable set",
    },
    "transition_alpha": {
        "units": "degree",
        "long_name": "angle of the transition step",
        "description": "angle of attack of a step of the target gait from E_n of the start "
        f"gait into {_VIABLE_SET} of the target gait",
    },
}

_FIXED_POINTS: dict[str, dict[str, Any]] = {
    "r_star": {
        "units": "m",
        "long_name": "leg length of the fixed point",
        "description": "leg length r on S of the fixed point",
    },
    "vy_star": {
        "units": "m s-1",
        "long_name": "vertical velocity of the fixed point",
        "description": "vertical velocity vy on S of the fixed point",
    },
    "eig_re": {
        "units": "1",
        "long_name": "eigenvalue, real part",
        "description": "real part of the eigenvalues of the linearised map at the fixed point",
    },
    "eig_im": {
        "units": "1",
        "long_name": "eigenvalue, imaginary part",
        "description": "imaginary part of the eigenvalues of the linearised map at the fixed point",
    },
    "stable": {
        "long_name": "linear stability of the fixed point",
        "description": "linear stability of the fixed point (all eigenvalues inside the unit "
        "circle)",
        "flag_values": [0, 1],
        "flag_meanings": "unstable stable",
    },
    "n_fixed_points": {
        "units": "1",
        "long_name": "number of fixed points",
        "description": "number of fixed points of the one-step map found",
    },
}


def _angle_range_attrs(kind: str, what: str, short: str) -> dict[str, dict[str, Any]]:
    return {
        f"{kind}_alpha_min": {
            "units": "degree",
            "long_name": f"smallest {short} angle",
            "description": f"smallest angle of attack {what}",
        },
        f"{kind}_alpha_max": {
            "units": "degree",
            "long_name": f"largest {short} angle",
            "description": f"largest angle of attack {what}",
        },
        f"{kind}_alpha_width": {
            "units": "degree",
            "long_name": f"width of the {short} angles",
            "description": f"total length of the intervals of angles of attack {what}",
        },
    }


_ENERGY_STUDY: dict[str, dict[str, Any]] = {
    "energy": {
        "units": "J",
        "long_name": "total mechanical energy",
        "description": "total mechanical energy of the model (kinetic, gravitational and "
        "spring), constant along every step",
    },
    "L": {
        "units": "m",
        "long_name": "radius of the energy disk",
        "description": "radius L of the energy disk in hat coordinates",
    },
    "frac_stance_domain": {
        "units": "1",
        "long_name": "disk fraction with r < r0",
        "description": "area fraction of the energy disk with r < r0 (stance possible)",
    },
    "frac_at_least_one_step": {
        "units": "1",
        "long_name": "disk fraction with one step",
        "description": "area fraction of the energy disk where some angle of attack gives one "
        "successful step (E_n, n >= 1)",
    },
    "frac_finite_stable": {
        "units": "1",
        "long_name": "disk fraction finitely stable",
        "description": "area fraction of the energy disk with at least max_steps "
        "constant-angle steps (E_inf stand-in)",
    },
    "frac_viable_2deg": {
        "units": "1",
        "long_name": f"disk fraction viable ({_VIABLE_SET})",
        "description": "area fraction of the energy disk with a viable window of at least "
        f"{_VIABLE_WINDOW} ({_VIABLE_SET})",
    },
    "frac_one_step_to_stable": {
        "units": "1",
        "long_name": "disk fraction one step from stable",
        "description": f"area fraction of the energy disk mapped in one step into {_STABLE_SET}",
    },
    "mean_steps": {
        "units": "1",
        "long_name": "mean constant-angle steps",
        "description": "area-weighted mean number of constant-angle steps over the points with "
        "at least one step",
    },
    "frac_transition": {
        "units": "1",
        "long_name": "disk fraction with a transition",
        "description": "area fraction of the energy disk with a transition step from E_n of "
        f"the start gait into {_VIABLE_SET} of the target gait",
    },
    "n_transition_points": {
        "units": "1",
        "long_name": "vertices with a transition",
        "description": "number of mesh vertices with a transition step from E_n of the start "
        f"gait into {_VIABLE_SET} of the target gait",
    },
    "plateau": {
        "long_name": "plateau of constant-angle steps",
        "description": "some mesh vertex makes at least max_steps steps under this constant "
        "angle of attack",
        "flag_values": [0, 1],
        "flag_meanings": "no_plateau plateau",
    },
    **_angle_range_attrs(
        "plateau", "under which some mesh vertex makes at least max_steps steps", "plateau"
    ),
    **_angle_range_attrs(
        "self_stable", "with a linearly stable fixed point of the one-step map", "self-stable"
    ),
    "has_fixed_points": {
        "long_name": "fixed points available",
        "description": "a fixed-points dataset was available for this energy",
        "flag_values": [0, 1],
        "flag_meanings": "fixed_points_absent fixed_points_present",
    },
}


def _atlas_plane(axis: str, held: str) -> dict[str, dict[str, Any]]:
    """The variables of one plane of the atlas (slipgait.analyses.atlas.slice_variables)."""
    names = slice_variables(axis)
    where = f"over (gait, {axis}, alpha) at fixed {held}"
    return {
        names["r_star"]: {
            "units": "m",
            "long_name": "leg length of the fixed point",
            "description": f"leg length r on S of the fixed point, {where}",
        },
        names["spectral_radius"]: {
            "units": "1",
            "long_name": "spectral radius at the fixed point",
            "description": f"spectral radius of the linearised map at the fixed point, {where}",
        },
        names["stable"]: {
            "long_name": "linear stability of the fixed point",
            "description": "linear stability of the fixed point (all eigenvalues inside the "
            f"unit circle), {where}",
            "flag_values": [0, 1],
            "flag_meanings": "unstable stable",
            "comment": "0 also where the gait has no fixed point (r_star is NaN there)",
        },
        names["n_fixed_points"]: {
            "units": "1",
            "long_name": "number of fixed points",
            "description": f"number of symmetric fixed points of the one-step map found, {where}",
        },
        names["stable_alpha_min"]: {
            "units": "degree",
            "long_name": "lower end of a self-stable interval",
            "description": "lower end of a self-stable interval of angles of attack (refined), "
            f"over (gait, {axis}, stable_range) at fixed {held}",
        },
        names["stable_alpha_max"]: {
            "units": "degree",
            "long_name": "upper end of a self-stable interval",
            "description": "upper end of a self-stable interval of angles of attack (refined), "
            f"over (gait, {axis}, stable_range) at fixed {held}",
        },
        names["stable_width"]: {
            "units": "degree",
            "long_name": "width of the self-stable intervals",
            "description": "total length of the self-stable intervals of angles of attack, "
            f"over (gait, {axis}) at fixed {held}",
        },
    }


_ATLAS: dict[str, dict[str, Any]] = {
    **_atlas_plane(ATLAS_AXES[0], "energy"),
    **_atlas_plane(ATLAS_AXES[1], "leg stiffness k"),
}

_ATLAS_COORDS: dict[str, dict[str, Any]] = {
    "k": {
        "units": "N m-1",
        "long_name": "leg stiffness",
        "description": "stiffness k of the leg springs (both legs)",
    },
}

# the other axes a parameter study can have (slipgait.analyses.energy_study.collect_study;
# energy is in _ENERGY_STUDY, k above)
_STUDY_COORDS: dict[str, dict[str, Any]] = {
    "m": {"units": "kg", "long_name": "body mass", "description": "mass m of the body"},
    "r0": {
        "units": "m",
        "long_name": "rest length of the legs",
        "description": "rest length r0 of the leg springs (both legs)",
    },
    "g": {
        "units": "m s-2",
        "long_name": "gravitational acceleration",
        "description": "gravitational acceleration g",
    },
}


def _freeze(table: Mapping[str, Mapping[str, Any]]) -> Mapping[str, Mapping[str, Any]]:
    return MappingProxyType({name: MappingProxyType(dict(attrs)) for name, attrs in table.items()})


#: CF attributes of every variable and coordinate, by variable name.
VARIABLE_ATTRS: Mapping[str, Mapping[str, Any]] = _freeze(
    {**_COORDS, **_MESH, **_MAPS, **_GAIT_MAPS, **_REGIONS, **_FIXED_POINTS, **_ENERGY_STUDY}
    | _ATLAS_COORDS
    | _STUDY_COORDS
    | _ATLAS
)

#: Data variables of each dataset of the package (coordinates excluded).
DATASET_VARIABLES: Mapping[str, tuple[str, ...]] = MappingProxyType(
    {
        "mesh": tuple(_MESH),
        "maps": tuple(_MAPS),
        "maps_by_gait": tuple(_GAIT_MAPS),
        "regions": tuple(_REGIONS),
        "fixed_points": tuple(_FIXED_POINTS),
        "energy_study": tuple(name for name in _ENERGY_STUDY if name != "energy"),
        "atlas": tuple(_ATLAS),
    }
)


def cf_attrs(name: str) -> dict[str, Any]:
    """CF attributes of one variable.

    Parameters
    ----------
    name : str
        Variable or coordinate name, e.g. ``"R_outcome"``.

    Returns
    -------
    dict
        A fresh copy of the attributes (``units``, ``long_name``, ``description``, and
        ``flag_values`` / ``flag_meanings`` for codes).

    Raises
    ------
    ValueError
        If the variable has no entry in :data:`VARIABLE_ATTRS`.
    """
    try:
        entry = VARIABLE_ATTRS[name]
    except KeyError:
        raise ValueError(
            f"variable {name!r} has no CF attributes in slipgait.data.attrs.VARIABLE_ATTRS"
        ) from None
    return {
        key: (list(value) if isinstance(value, list) else value) for key, value in entry.items()
    }


def apply_cf_attrs(ds: xr.Dataset) -> xr.Dataset:
    """Set the CF attributes of every variable and coordinate of a dataset.

    Parameters
    ----------
    ds : xarray.Dataset
        Dataset whose data variables and coordinates are all registered in
        :data:`VARIABLE_ATTRS`. Dimensions without a coordinate variable (such as
        ``point``) need no entry.

    Returns
    -------
    xarray.Dataset
        A shallow copy of ``ds`` whose variables carry the registered attributes
        (other attributes they had are kept); ``flag_values`` have the dtype of
        their variable, as CF requires.

    Raises
    ------
    ValueError
        If a data variable or coordinate has no entry, naming all such variables.
    """
    missing = sorted(str(name) for name in ds.variables if name not in VARIABLE_ATTRS)
    if missing:
        raise ValueError(
            "variables without CF attributes in slipgait.data.attrs.VARIABLE_ATTRS: "
            + ", ".join(missing)
        )
    out = ds.copy(deep=False)
    for name, variable in out.variables.items():
        attrs = cf_attrs(str(name))
        if "flag_values" in attrs:
            attrs["flag_values"] = np.asarray(attrs["flag_values"], dtype=variable.dtype)
        variable.attrs = {**variable.attrs, **attrs}
    return out
