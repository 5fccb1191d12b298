"""slipgait: gait transitions of the bipedal spring-loaded inverted pendulum.

The bipedal SLIP as a hybrid dynamical system (flight, single stance and double
stance charts switched by event functions), observed on the section where the
stance leg is vertical; its one-step maps for running (R), walking (W) and
grounded running (GR) at constant energy, and the analyses built on them.

In a notebook: :func:`step` and :func:`iterate` give :class:`StepResult` s,
:func:`trajectory` a :class:`Trajectory` (samples, ground reaction forces per leg,
energy components, ``to_xarray()``), :func:`sample_disk` points of the energy disk.
Plots stay out of this namespace (it never imports matplotlib)::

    from slipgait.plots.trajectory import animate, plot_com_path, plot_forces
    from slipgait.plots.section import plot_iterates, plot_region
"""

from importlib.metadata import PackageNotFoundError, version

from .chains import constant_alpha_chains, constant_alpha_steps
from .core.outcomes import GAIT_NAMES, OUTCOME_DESCRIPTIONS, OUTCOME_NAMES
from .maps import (
    StepResult,
    gait_view,
    iterate,
    step,
    step_arrays,
    sweep,
    trajectory,
)
from .mesh import sample_disk
from .motion import Trajectory
from .params import Params, Tolerances
from .vocabulary import GAITS, TRANSITION_PAIRS, Family, Gait, GaitPair, Outcome

try:
    __version__ = version("slipgait")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+unknown"

__all__ = [
    "GAITS",
    "TRANSITION_PAIRS",
    "Family",
    "Gait",
    "GaitPair",
    "Outcome",
    "GAIT_NAMES",
    "OUTCOME_DESCRIPTIONS",
    "OUTCOME_NAMES",
    "Params",
    "StepResult",
    "Tolerances",
    "Trajectory",
    "__version__",
    "constant_alpha_chains",
    "constant_alpha_steps",
    "gait_view",
    "iterate",
    "step",
    "step_arrays",
    "sample_disk",
    "sweep",
    "trajectory",
]
