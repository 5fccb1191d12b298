"""Numba kernels of the hybrid SLIP model.

Floats and arrays in, arrays and integer codes out: nothing here raises,
allocates Python objects or imports xarray, snakemake or matplotlib. The typed,
validated public layer is :mod:`slipgait`.
"""

from .outcomes import GAIT_NAMES, OUTCOME_NAMES

__all__ = ["GAIT_NAMES", "OUTCOME_NAMES"]
