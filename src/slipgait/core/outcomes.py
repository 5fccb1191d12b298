"""Integer outcome codes and gait labels shared by every kernel.

The codes are plain module-level integers so that numba kernels can return them
and compare against them; the Python layer turns them into names with
:data:`OUTCOME_NAMES` and :data:`GAIT_NAMES`.
"""

SUCCESS = 0
FELL = 1
MOVED_BACKWARDS = 2
LIFTOFF_BEFORE_TOUCHDOWN = 3
LIFTOFF_BEFORE_SECTION = 4
FRONT_LIFTOFF_IN_DOUBLE_STANCE = 5
SECTION_IN_DOUBLE_STANCE = 6
NO_TOUCHDOWN = 7
TIME_LIMIT = 8
WRONG_GAIT = 9
OUTSIDE_STANCE_DOMAIN = 10
INVALID_STATE = 11
INTEGRATOR_FAILURE = 12

#: Name of every outcome code; the tuple index is the code.
OUTCOME_NAMES = (
    "success",
    "fell",
    "moved_backwards",
    "liftoff_before_touchdown",
    "liftoff_before_section",
    "front_liftoff_in_double_stance",
    "section_in_double_stance",
    "no_touchdown",
    "time_limit",
    "wrong_gait",
    "outside_stance_domain",
    "invalid_state",
    "integrator_failure",
)

#: One sentence per outcome code, for dataset attributes and the book.
OUTCOME_DESCRIPTIONS = (
    "the step of the requested gait reached the section",
    "the body reached the ground (y <= 0)",
    "the body moved backwards (vx < 0)",
    "the stance leg reached its rest length before the swing foot touched down",
    "the stance leg reached its rest length after touchdown but before the section",
    "the front leg reached its rest length during double stance",
    "the front leg became vertical (the section) during double stance",
    "the flight apex stayed below the touchdown height",
    "a chart exceeded its time limit",
    "a double-support step happened with the other gait label (W asked, GR happened, or back)",
    "the start point has r >= r0: the spring would be in tension",
    "the start point is not on the energy disk or is not finite",
    "the integrator could not continue (step-size underflow or too many steps)",
)

GAIT_NONE = 0
GAIT_R = 1
GAIT_W = 2
GAIT_GR = 3

#: Name of every gait label; the tuple index is the label.
GAIT_NAMES = ("none", "R", "W", "GR")

#: Chart identifiers used by the integrator and the trajectory samples.
CHART_FLIGHT = 0
CHART_SINGLE_STANCE = 1
CHART_DOUBLE_STANCE = 2
CHART_NAMES = ("flight", "single_stance", "double_stance")
