"""The stereographic chart of the energy hemisphere, in which the Jacobian is taken.

The section point (r, vy) is the point (r_hat, vy_hat, vx_hat) of the hemisphere of radius L
with vx_hat >= 0. The hat coordinates have a square-root singularity at the rim of the disk
(vx = 0); the stereographic projection from the pole vx_hat = -L onto the disk of radius L,
(u, w) = L (r_hat, vy_hat) / (L + vx_hat), is smooth on the closed hemisphere.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from slipgait.params import Params

__all__ = ["section_from_stereo", "stereo_derivative", "stereo_from_section"]


def stereo_from_section(
    params: Params, r: NDArray | float, vy: NDArray | float
) -> tuple[NDArray, NDArray]:
    """Stereographic coordinates (u, w) [m] of section points (r [m], vy [m/s]).

    The section point is the point (r_hat, vy_hat, vx_hat) of the hemisphere of radius L with
    vx_hat >= 0; it is projected from the pole vx_hat = -L onto the disk of radius L:
    (u, w) = L (r_hat, vy_hat) / (L + vx_hat). The chart is smooth on the closed hemisphere.
    """
    r_hat, vy_hat = params.to_hat(r, vy)
    big_l = params.L
    q = np.sqrt(np.maximum(big_l**2 - r_hat**2 - vy_hat**2, 0.0))
    return big_l * r_hat / (big_l + q), big_l * vy_hat / (big_l + q)


def section_from_stereo(
    params: Params, u: NDArray | float, w: NDArray | float
) -> tuple[NDArray, NDArray]:
    """Section point (r [m], vy [m/s]) of the stereographic coordinates (u, w) [m]."""
    u = np.asarray(u, dtype=float)
    w = np.asarray(w, dtype=float)
    big_l2 = params.L**2
    s = u * u + w * w
    r_hat = 2.0 * big_l2 * u / (big_l2 + s)
    vy_hat = 2.0 * big_l2 * w / (big_l2 + s)
    return params.from_hat(r_hat, vy_hat)


def stereo_derivative(params: Params, r: float, vy: float) -> NDArray:
    """d(u, w)/d(r, vy) at a section point, 2 x 2 [-, s] (inf/NaN on the rim)."""
    r_hat, vy_hat = params.to_hat(r, vy)
    big_l = params.L
    q = math.sqrt(max(big_l**2 - float(r_hat) ** 2 - float(vy_hat) ** 2, 0.0))
    v = np.array([float(r_hat), float(vy_hat)])
    with np.errstate(divide="ignore", invalid="ignore"):
        a = big_l / (big_l + q) * np.eye(2) + big_l / (q * (big_l + q) ** 2) * np.outer(v, v)
    return a @ np.diag([1.0, 1.0 / params.omega])
