"""slipgait: gait transitions of the bipedal spring-loaded inverted pendulum.

The bipedal SLIP as a hybrid dynamical system (flight, single stance and double
stance charts switched by event functions), observed on the section where the
stance leg is vertical; its one-step maps for running (R), walking (W) and
grounded running (GR) at constant energy, and the analyses built on them.
"""

from importlib.metadata import PackageNotFoundError, version

from .core.outcomes import GAIT_NAMES, OUTCOME_DESCRIPTIONS, OUTCOME_NAMES
from .maps import (
    StepResult,
    Trajectory,
    constant_alpha_steps,
    gait_view,
    iterate,
    step,
    step_arrays,
    sweep,
    trajectory,
)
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
    "constant_alpha_steps",
    "gait_view",
    "iterate",
    "step",
    "step_arrays",
    "sweep",
    "trajectory",
]
