"""Constant-angle chains: consecutive steps of one gait under one angle of attack.

The finite-stability count of the paper's Results (its sets E_n): from a point of S,
steps of one gait are taken with the same angle until one fails or a cap is reached.
Every step is a direct simulation (:func:`slipgait.core.maps.gait_map`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .core import maps as kernels
from .maps import _alphas_rad, _as_1d, gait_code
from .params import Params, Tolerances

__all__ = ["constant_alpha_chains", "constant_alpha_steps"]


def constant_alpha_steps(
    gait: str,
    r: ArrayLike,
    vy: ArrayLike,
    alphas_deg: ArrayLike,
    max_steps: int,
    params: Params | None = None,
    tol: Tolerances | None = None,
) -> NDArray[np.int16]:
    """Consecutive successful steps of ``gait`` under each constant angle, by simulation.

    Every point with every angle: :func:`constant_alpha_chains` on the grid of pairs. The
    parameters are those of :func:`constant_alpha_chains`, except that ``r``, ``vy`` have
    shape (n_point,) and ``alphas_deg`` shape (n_alpha,), and ``max_steps`` is at least 1.

    Returns
    -------
    ndarray of int16, shape (n_alpha, n_point)
        Steps before the first failure, capped at ``max_steps``.
    """
    if int(max_steps) != max_steps or max_steps < 1:
        raise ValueError(f"max_steps must be a positive integer, got {max_steps!r}")
    rr, vv = _as_1d("r", r), _as_1d("vy", vy)
    alphas = _as_1d("alphas_deg", alphas_deg)
    shape = (alphas.size, rr.size)
    steps = constant_alpha_chains(
        gait,
        np.broadcast_to(rr, shape).ravel(),
        np.broadcast_to(vv, shape).ravel(),
        np.repeat(alphas, rr.size),
        max_steps,
        params,
        tol,
    )
    return steps.reshape(shape)


def constant_alpha_chains(
    gait: str,
    r: ArrayLike,
    vy: ArrayLike,
    alphas_deg: ArrayLike,
    max_steps: int,
    params: Params | None = None,
    tol: Tolerances | None = None,
) -> NDArray[np.int16]:
    """Consecutive successful steps of ``gait`` from each point under its own constant angle.

    Chain ``i`` starts at ``(r[i], vy[i])`` and keeps the angle ``alphas_deg[i]`` at every
    step; :func:`constant_alpha_steps` is the grid of every point with every angle.

    Parameters
    ----------
    gait : str
        "R", "W" or "GR".
    r, vy, alphas_deg : array_like
        Start points on S and their angles, same shape (n,) [m, m/s, degree].
    max_steps : int
        Cap of every count (0 simulates nothing) [-].
    params, tol : Params, Tolerances, optional
        Model and integrator (defaults: the paper's).

    Returns
    -------
    ndarray of int16, shape (n,)
        Steps before the first failure, capped at ``max_steps``.
    """
    params = params or Params()
    tol = tol or Tolerances()
    if int(max_steps) != max_steps or max_steps < 0:
        raise ValueError(f"max_steps must be a non-negative integer, got {max_steps!r}")
    rr, vv = _as_1d("r", r), _as_1d("vy", vy)
    alphas = _alphas_rad(alphas_deg)
    if not rr.size == vv.size == alphas.size:
        raise ValueError(
            f"r, vy and alphas_deg must have one value per chain, got sizes "
            f"{rr.size}, {vv.size} and {alphas.size}"
        )
    steps = np.zeros(rr.size, dtype=np.int16)
    kernels.constant_alpha_chains(
        gait_code(gait),
        rr,
        vv,
        alphas,
        params.model_array(),
        tol.tol_array(),
        int(max_steps),
        steps,
    )
    return steps
