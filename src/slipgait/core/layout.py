"""Index layout of the float arrays passed between kernels.

Kernels take plain float64 arrays, never Python objects. This module names the
slots so that every kernel reads them the same way.

``model`` (length :data:`N_MODEL`): the physical parameters and the energy.
``chart`` parameters (length :data:`N_CHART`): what a chart's right-hand side
and guards need, including the angle of attack and the distance between feet.
``tol`` (length :data:`N_TOL`): integrator tolerances, the time limit, and the
integration method and event rule as integer codes (``METHOD_*``, ``EVENTS_*``).
``step`` results (length :data:`N_OUT`): what a one-step map returns.
"""

# model parameters
M_MASS = 0  # [kg]
M_STIFFNESS = 1  # [N/m]
M_REST_LENGTH = 2  # [m]
M_GRAVITY = 3  # [m/s^2]
M_ENERGY = 4  # [J]
N_MODEL = 5

# chart parameters
P_MASS = 0  # [kg]
P_STIFFNESS = 1  # [N/m]
P_REST_LENGTH = 2  # [m]
P_GRAVITY = 3  # [m/s^2]
P_SIN_ALPHA = 4  # sine of the angle of attack [1]
P_COS_ALPHA = 5  # cosine of the angle of attack [1]
P_FEET_DISTANCE = 6  # x_TO: horizontal distance from the back foot to the front foot [m]
N_CHART = 7

# tolerances
T_RTOL = 0
T_ATOL = 1
T_MAX_CHART_TIME = 2  # [s]
T_MAX_STEPS = 3  # integrator steps per chart
T_METHOD = 4  # integration method: METHOD_DOP853 or METHOD_RK45
T_EVENTS = 5  # event rule: EVENTS_DENSE or EVENTS_STEP_ENDS
N_TOL = 6

# integration methods (slot T_METHOD)
METHOD_DOP853 = 0  # Dormand-Prince 8(5,3) with 7th-order dense output (the default)
METHOD_RK45 = 1  # Dormand-Prince 5(4) with Shampine's 4th-order dense output (MATLAB's ode45)

# event rules (slot T_EVENTS)
EVENTS_DENSE = 0  # sign changes at step ends, and excursions seen in the guard's rate
EVENTS_STEP_ENDS = 1  # sign changes at step ends only (ode45, solve_ivp)

# one-step results
OUT_R = 0  # [m]
OUT_VY = 1  # [m/s]
OUT_VX = 2  # [m/s]
OUT_STEP_TIME = 3  # [s]
OUT_STEP_LENGTH = 4  # [m]
OUT_ENERGY_ERROR = 5  # |E_after - E| [J]
OUT_GAIT = 6  # gait label (float holding an int)
N_OUT = 7

# trajectory sample columns
S_TIME = 0  # [s]
S_X = 1  # [m]
S_Y = 2  # [m]
S_VX = 3  # [m/s]
S_VY = 4  # [m/s]
S_CHART = 5  # chart id
S_ENERGY = 6  # [J]
S_FOOT = 7  # x of the (front) stance foot, NaN in flight [m]
S_BACK_FOOT = 8  # x of the back foot in double stance, NaN otherwise [m]
N_SAMPLE = 9
