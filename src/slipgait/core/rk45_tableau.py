"""Butcher tableau of RK45, the Dormand-Prince 5(4) pair with Shampine's 4th-order dense output.

The package's own copy of the coefficients of the pair behind MATLAB's ``ode45``
and SciPy's ``solve_ivp(method="RK45")``. Sources: J. R. Dormand and P. J.
Prince, "A family of embedded Runge-Kutta formulae", *J. Comput. Appl. Math.*
6 (1980) 19-26 (the pair: ``A``, ``B``, ``C`` and the 4th-order weights whose
difference from ``B`` is ``E``); L. F. Shampine, "Some practical Runge-Kutta
formulas", *Math. Comp.* 46 (1986) 135-150 (the continuous extension ``P``,
with the optimal free parameter); L. F. Shampine and M. W. Reichelt, "The
MATLAB ODE Suite", *SIAM J. Sci. Comput.* 18 (1997) 1-22 (ode45: this pair
with local extrapolation, FSAL, and the same continuous extension for output
and event location). The rational numbers are written as quotients of
integers, as in SciPy's ``scipy/integrate/_ivp/rk.py``; Python divides them to
the nearest float64, so the arrays equal SciPy's bit for bit
(``tests/core/test_rk45_tableau.py`` checks it).

Stage ``s`` of a step of size ``h`` from ``y`` evaluates
``K[s] = f(y + h * sum_j A[s, j] K[j])`` for s = 1..5; the 5th-order solution
is ``y + h * sum_j B[j] K[j]``, and stage 6 is ``f`` at the new point (first
same as last). The error estimate is ``h * sum_j E[j] K[j]`` over the seven
stages; the dense output at the step fraction ``theta`` is
``y + h * sum_j K[j] * sum_q P[j, q] theta**(q + 1)``.
"""

import numpy as np

#: Stages of the 5th-order solution.
N_STAGES = 6
#: Stages including the FSAL stage f(y_new).
N_STAGES_EXTENDED = 7
#: Degree of the dense-output polynomial (columns of ``P``: theta, ..., theta**4).
INTERPOLATOR_POWER = 4
#: Order of the error estimator: the error of a step scales as h**(ERROR_ESTIMATOR_ORDER + 1).
ERROR_ESTIMATOR_ORDER = 4

#: Nodes c_s [1] (step fractions of the stages; unused by autonomous charts).
C = np.array([0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1], dtype=np.float64)

#: Runge-Kutta matrix a_sj of the six stages, lower triangular.
A = np.array(
    [
        [0, 0, 0, 0, 0],
        [1 / 5, 0, 0, 0, 0],
        [3 / 40, 9 / 40, 0, 0, 0],
        [44 / 45, -56 / 15, 32 / 9, 0, 0],
        [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0],
        [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
    ],
    dtype=np.float64,
)

#: Weights of the 5th-order solution (the step is taken with them: local extrapolation).
B = np.array([35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84], dtype=np.float64)

#: Error weights: 5th-order minus 4th-order weights, over the seven stages (FSAL included).
E = np.array(
    [-71 / 57600, 0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40],
    dtype=np.float64,
)

#: Dense output: P[j, q] multiplies K[j] * theta**(q + 1) (Shampine 1986, optimal c_6).
P = np.array(
    [
        [1, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432],
        [0, 0, 0, 0],
        [0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799],
        [0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072],
        [
            0,
            127303824393 / 49829197408,
            -318862633887 / 49829197408,
            701980252875 / 199316789632,
        ],
        [0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
        [0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423],
    ],
    dtype=np.float64,
)
