"""Provenance: the one writer and reader of "how was this result made".

Every dataset and JSON record of the package carries the same global attributes
(:func:`provenance_attrs`):

``Conventions``
    ``"CF-1.10"``.
``param_{field}``
    Every field of :class:`slipgait.Params` (SI units).
``tolerance_{field}``
    Every field of :class:`slipgait.Tolerances`.
``slipgait_version``, ``git_commit``, ``created``
    Package version, commit of the source checkout (``-dirty`` if tracked files
    changed, ``unknown`` without git) and creation time (ISO 8601, UTC).

:func:`with_provenance` stamps a dataset; :func:`params_from_attrs` and
:func:`tolerances_from_attrs` read the settings back; :func:`recorded_settings`,
:func:`settings_differences` and :func:`source_commits` are what a merge of
several results (map chunks, per-energy summaries) checks and records.
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import subprocess
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from slipgait import __version__
from slipgait.params import Params, Tolerances

__all__ = [
    "CONVENTIONS",
    "PARAM_PREFIX",
    "SETTINGS_PREFIXES",
    "TOLERANCE_PREFIX",
    "build_attrs",
    "git_commit",
    "params_from_attrs",
    "provenance_attrs",
    "recorded_settings",
    "settings_differences",
    "source_commits",
    "tolerances_from_attrs",
    "with_provenance",
]

#: CF version the datasets follow (global attribute ``Conventions``).
CONVENTIONS = "CF-1.10"
#: Prefix of the attributes holding the model parameters.
PARAM_PREFIX = "param_"
#: Prefix of the attributes holding the integrator tolerances.
TOLERANCE_PREFIX = "tolerance_"
#: Prefixes of the attributes that say which computation a result is (not when or where).
SETTINGS_PREFIXES = (PARAM_PREFIX, TOLERANCE_PREFIX)


def git_commit(folder: str | Path | None = None) -> str:
    """Commit hash of the git checkout holding the package source.

    Parameters
    ----------
    folder : str or Path, optional
        Folder inside the checkout; default: the folder of this module.

    Returns
    -------
    str
        Output of ``git rev-parse HEAD``, with ``"-dirty"`` appended if tracked
        files have uncommitted changes, or ``"unknown"`` if git or the checkout is
        not available.
    """
    where = Path(folder) if folder is not None else Path(__file__).resolve().parent
    try:
        head = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=where,
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout.strip()
        status = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=where,
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    if not head:
        return "unknown"
    return f"{head}-dirty" if status else head


def build_attrs() -> dict[str, Any]:
    """Where and when a result is being made, without its settings.

    Returns
    -------
    dict
        ``slipgait_version``, ``git_commit`` and ``created`` (ISO 8601, UTC, seconds).
        For results that join others (the energy study) and record only the
        settings they share.
    """
    return {
        "slipgait_version": str(__version__),
        "git_commit": git_commit(),
        "created": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
    }


def _as_dict(obj: Any) -> dict[str, Any]:
    if hasattr(obj, "as_dict"):
        return dict(obj.as_dict())
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return dataclasses.asdict(obj)
    raise TypeError(f"cannot read the fields of {type(obj).__name__}")


def provenance_attrs(params: Params, tol: Tolerances) -> dict[str, Any]:
    """Global attributes saying how a result was made.

    Parameters
    ----------
    params : slipgait.Params
        Model parameters; each field ``f`` becomes attribute ``param_f``.
    tol : slipgait.Tolerances
        Integrator tolerances; each field ``f`` becomes attribute ``tolerance_f``.

    Returns
    -------
    dict
        Flat attributes (numbers and strings only, so they fit netCDF and JSON):
        ``Conventions``, ``param_*``, ``tolerance_*``, ``slipgait_version``,
        ``git_commit`` and ``created`` (ISO 8601, UTC), in that order.
    """
    attrs: dict[str, Any] = {"Conventions": CONVENTIONS}
    for key, value in _as_dict(params).items():
        attrs[f"{PARAM_PREFIX}{key}"] = value
    for key, value in _as_dict(tol).items():
        attrs[f"{TOLERANCE_PREFIX}{key}"] = value
    attrs.update(build_attrs())
    return attrs


def with_provenance(ds: xr.Dataset, params: Params, tol: Tolerances, **extra: Any) -> xr.Dataset:
    """Copy of a dataset with the provenance global attributes set.

    Parameters
    ----------
    ds : xarray.Dataset
        Any dataset.
    params : slipgait.Params
        Parameters it was computed with.
    tol : slipgait.Tolerances
        Integrator tolerances it was computed with.
    **extra
        Further global attributes (numbers or strings), e.g. ``max_steps=25``.

    Returns
    -------
    xarray.Dataset
        Shallow copy; existing global attributes are kept unless overwritten by
        :func:`provenance_attrs` or ``extra``.
    """
    out = ds.copy(deep=False)
    out.attrs = {**ds.attrs, **provenance_attrs(params, tol), **extra}
    return out


def _attrs_of(ds: xr.Dataset | Mapping[str, Any]) -> Mapping[str, Any]:
    return ds.attrs if isinstance(ds, xr.Dataset) else ds


def params_from_attrs(ds: xr.Dataset | Mapping[str, Any]) -> Params:
    """Model parameters recorded in a dataset's (or JSON file's) provenance.

    Parameters
    ----------
    ds : xarray.Dataset or mapping
        Dataset with ``param_*`` global attributes, or such a mapping.

    Returns
    -------
    slipgait.Params

    Raises
    ------
    ValueError
        If the attributes do not hold a complete parameter set.
    """
    attrs = _attrs_of(ds)
    n = len(PARAM_PREFIX)
    fields = {k[n:]: float(v) for k, v in attrs.items() if k.startswith(PARAM_PREFIX)}
    try:
        return Params(**fields)
    except TypeError as err:
        raise ValueError(f"dataset attributes hold no valid parameter set: {err}") from None


def tolerances_from_attrs(ds: xr.Dataset | Mapping[str, Any]) -> Tolerances:
    """Integrator tolerances recorded in a dataset's (or JSON file's) provenance.

    Parameters
    ----------
    ds : xarray.Dataset or mapping
        Dataset with ``tolerance_*`` global attributes, or such a mapping.

    Returns
    -------
    slipgait.Tolerances

    Raises
    ------
    ValueError
        If the attributes do not hold a valid set of tolerances.
    """
    attrs = _attrs_of(ds)
    n = len(TOLERANCE_PREFIX)
    fields = {
        k[n:]: (v.item() if isinstance(v, np.generic) else v)
        for k, v in attrs.items()
        if k.startswith(TOLERANCE_PREFIX)
    }
    try:
        return Tolerances(**fields)
    except TypeError as err:
        raise ValueError(f"dataset attributes hold no valid tolerances: {err}") from None


def recorded_settings(ds: xr.Dataset | Mapping[str, Any]) -> dict[str, Any]:
    """The ``param_*`` and ``tolerance_*`` attributes of a dataset, as recorded.

    Parameters
    ----------
    ds : xarray.Dataset or mapping
        Dataset (or its attributes).

    Returns
    -------
    dict
        Attribute name -> value, in the dataset's order.
    """
    return {k: v for k, v in _attrs_of(ds).items() if k.startswith(SETTINGS_PREFIXES)}


def settings_differences(
    a: xr.Dataset | Mapping[str, Any],
    b: xr.Dataset | Mapping[str, Any],
    ignore: Iterable[str] = (),
) -> list[str]:
    """Names of the settings (:func:`recorded_settings`) two results disagree on.

    Parameters
    ----------
    a, b : xarray.Dataset or mapping
        Two results (or their attributes).
    ignore : iterable of str, optional
        Attribute names not compared (e.g. ``"param_energy"`` across energies).

    Returns
    -------
    list of str
        Sorted names present in only one of them or with different values
        (compared with :func:`numpy.array_equal`, so NaN never equals NaN).
    """
    sa, sb = recorded_settings(a), recorded_settings(b)
    skip = set(ignore)
    keys = (set(sa) | set(sb)) - skip
    return sorted(k for k in keys if not np.array_equal(sa.get(k), sb.get(k)))


def source_commits(datasets: Iterable[xr.Dataset | Mapping[str, Any]]) -> list[str]:
    """Sorted distinct ``git_commit`` attributes of several results.

    Parameters
    ----------
    datasets : iterable of xarray.Dataset or mapping
        Results being joined (``"unknown"`` stands for a missing attribute).

    Returns
    -------
    list of str
    """
    return sorted({str(_attrs_of(ds).get("git_commit", "unknown")) for ds in datasets})
