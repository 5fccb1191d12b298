"""The one-step map kernels that the public layer (:mod:`slipgait.maps`) calls.

The kernels live by concern: the section and the shared pieces of a step in
:mod:`slipgait.core.section`, the phases of one step and the maps R_alpha,
D_alpha in :mod:`slipgait.core.one_step`, trajectory samples in
:mod:`slipgait.core.samples`, and the batched, parallel drivers in
:mod:`slipgait.core.sweeps`. This module gathers the names the public layer
uses, so that it imports one kernel module.
"""

from .one_step import double_support_map, gait_map, running_map
from .section import disk_radius_squared, section_state
from .sweeps import (
    MAX_SEGMENTS,
    constant_alpha_chains,
    map_elementwise,
    sweep_double_support,
    sweep_running,
)

# map families
FAMILY_RUNNING = 0
FAMILY_DOUBLE_SUPPORT = 1

__all__ = [
    "FAMILY_DOUBLE_SUPPORT",
    "FAMILY_RUNNING",
    "MAX_SEGMENTS",
    "constant_alpha_chains",
    "disk_radius_squared",
    "double_support_map",
    "gait_map",
    "map_elementwise",
    "running_map",
    "section_state",
    "sweep_double_support",
    "sweep_running",
]
