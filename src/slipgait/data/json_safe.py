"""NaN and infinities as ``null``: the one conversion of results to strict JSON.

A module of its own, with numpy as its only dependency, so that the command line can print
JSON without importing xarray and the netCDF stack of :mod:`slipgait.data.io` (which
re-exports :func:`nan_to_none` and uses it for every JSON file it writes).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["nan_to_none"]


def nan_to_none(value: Any) -> Any:
    """Replace NaN and infinite floats by ``None``, recursively (strict JSON has no NaN).

    Parameters
    ----------
    value : object
        A number, mapping, list, tuple or numpy array (nested freely).

    Returns
    -------
    object
        The same structure with non-finite floats as ``None``, mappings as dicts with
        string keys, tuples and arrays as lists.
    """
    if isinstance(value, float | np.floating) and not math.isfinite(float(value)):
        return None
    if isinstance(value, Mapping):
        return {str(k): nan_to_none(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [nan_to_none(v) for v in value]
    if isinstance(value, np.ndarray):
        return nan_to_none(value.tolist())
    return value
