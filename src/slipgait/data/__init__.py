"""Data layer: what the analyses' results are called, say and record, and where they are written.

:mod:`~slipgait.data.attrs`
    The one registry of CF attributes of every variable (applied on every write).
:mod:`~slipgait.data.provenance`
    The one provenance writer and reader (parameters, tolerances, version, commit, time).
:mod:`~slipgait.data.datasets`
    The maps dataset: angle grid, chunks, sweep, merge, and its per-gait view
    (:func:`open_maps`, :func:`maps_by_gait`).
:mod:`~slipgait.data.io`
    Atomic writes of netCDF, JSON (NaN as ``null``) and figures; verified reads.
:mod:`~slipgait.data.json_safe`
    NaN as ``null``, without the netCDF stack (for the command line's JSON).
:mod:`~slipgait.data.integrity`
    The checksum file beside every written file, and the checks of a file, a dataset's
    dims and variables, and a whole results folder.
:mod:`~slipgait.data.paths`
    The layout of the results folder, imported by the Snakemake rules too.

For a notebook, ``from slipgait.data import open_maps`` reads a maps file per gait::

    walk = open_maps("results/E820/maps.nc", gait="W")
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = ["maps_by_gait", "open_maps"]

# Attributes loaded on first use (PEP 562): importing a light module of this package
# (json_safe, paths) must not import xarray, or every `slipgait step` would pay for it.
_LAZY = {"maps_by_gait": "slipgait.data.datasets", "open_maps": "slipgait.data.datasets"}


def __getattr__(name: str) -> Any:
    """``open_maps`` and ``maps_by_gait`` of :mod:`slipgait.data.datasets`, imported on use."""
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'slipgait.data' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_LAZY])
