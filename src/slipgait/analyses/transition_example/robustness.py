"""Open-loop robustness of a fixed angle sequence: noise on every angle."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from slipgait.analyses.transition_example.replay import simulate_rows
from slipgait.analyses.transition_example.sequence import gait_labels
from slipgait.params import Params, Tolerances
from slipgait.vocabulary import Gait

__all__ = ["ROBUSTNESS_SIGMAS", "open_loop_robustness"]

#: Angle-noise levels of the records' robustness entries [degree].
ROBUSTNESS_SIGMAS: tuple[float, ...] = (0.1, 0.25, 0.5)
_ALPHA_CLIP = (1e-6, 90.0)  # noisy angles stay in the model's (0, 90] [degree]


def open_loop_robustness(
    r0: float,
    vy0: float,
    alphas_deg: Sequence[float],
    gaits: Sequence[str],
    params: Params,
    tol: Tolerances,
    sigma: float = 0.25,
    trials: int = 200,
    seed: int = 7,
) -> dict[str, Any]:
    """Fraction of trials completing the sequence when every angle gets N(0, sigma^2) noise.

    Parameters
    ----------
    r0, vy0 : float
        Initial condition [m, m/s].
    alphas_deg, gaits : sequence
        Angle [degree] and gait of each step.
    params, tol : Params, Tolerances
        Model and integrator.
    sigma : float
        Standard deviation of the angle noise [degree].
    trials : int
        Number of trials [-].
    seed : int
        Random seed.

    Returns
    -------
    dict
        ``sigma``, ``trials``, ``completed_fraction``, ``mean_steps``, ``median_steps`` and
        ``completed_steps_histogram`` (trials per number of completed steps).
    """
    rng = np.random.default_rng(seed)
    alphas = np.asarray(alphas_deg, dtype=np.float64)
    noisy = np.clip(
        alphas[None, :] + sigma * rng.standard_normal((trials, alphas.size)), *_ALPHA_CLIP
    )
    codes = np.array([[Gait.parse(g).code for g in gait_labels(gaits)]] * trials, dtype=np.int8)
    done = simulate_rows(
        np.full(trials, float(r0)), np.full(trials, float(vy0)), noisy, codes, params, tol
    )
    return {
        "sigma": float(sigma),
        "trials": int(trials),
        "completed_fraction": float(np.mean(done == alphas.size)),
        "mean_steps": float(np.mean(done)),
        "median_steps": float(np.median(done)),
        "completed_steps_histogram": np.bincount(done, minlength=alphas.size + 1).tolist(),
    }
