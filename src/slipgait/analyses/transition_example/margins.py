"""Viable windows and margins of the steps of a path.

An adapter of :mod:`slipgait.analyses.windows` with the example's range and resolution.

Viable window and margin
    For a step of gait g from state x with angle alpha: the interval of angles around alpha
    in :data:`~.sequence.ALPHA_RANGE` on which the step from x succeeds (a 0.1-degree grid,
    then bisection of both ends to 1e-4 degree,
    :func:`slipgait.analyses.windows.refined_windows`); the margin is the distance from alpha
    to the nearer end [degree].
"""

from __future__ import annotations

from collections.abc import Sequence

from numpy.typing import NDArray

from slipgait.analyses.transition_example.sequence import ALPHA_RANGE
from slipgait.analyses.windows import refined_windows
from slipgait.params import Params, Tolerances

__all__ = ["WINDOW_GRID_STEP", "WINDOW_TOL", "viable_windows"]

#: Grid step of the first scan of a window [degree].
WINDOW_GRID_STEP = 0.1
#: Bisection tolerance of a window end [degree].
WINDOW_TOL = 1e-4


def viable_windows(
    gaits: Sequence[str],
    r: NDArray,
    vy: NDArray,
    alphas_deg: NDArray,
    params: Params,
    tol: Tolerances,
) -> tuple[NDArray, NDArray]:
    """Viable window of each step (gait g from state (r, vy)) around its angle alpha.

    Parameters
    ----------
    gaits : sequence of str
        Gait of each step.
    r, vy : numpy.ndarray
        State before each step [m, m/s].
    alphas_deg : numpy.ndarray
        Angle of each step [degree]; the step must succeed at it.
    params, tol : Params, Tolerances
        Model and integrator.

    Returns
    -------
    lo, hi : numpy.ndarray
        Window ends [degree]; NaN where the step at alpha itself fails.
    """
    return refined_windows(
        gaits,
        r,
        vy,
        alphas_deg,
        params,
        tol,
        bounds=ALPHA_RANGE,
        grid_step=WINDOW_GRID_STEP,
        xtol=WINDOW_TOL,
    )
