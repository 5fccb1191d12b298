"""Finite stability: the largest number of constant-angle steps over the grid, per point.

See :mod:`slipgait.analyses.regions` for the definition (direct simulation, and the paper's
interpolation whose agreement with it is recorded).
"""

from __future__ import annotations

import numpy as np

from slipgait.chains import constant_alpha_chains
from slipgait.params import Params, Tolerances

__all__ = ["agreement", "max_consecutive_steps_direct"]


#: Chains simulated together in one parallel loop, at least (enough for the threads to share
#: the work evenly).
CHAINS_PER_BATCH = 20_000
#: Most angles in one parallel loop. The number of angles per loop starts at 1, doubles
#: while almost no chain reaches the cap (nothing to prune) and falls back to 1 when some
#: do (a capped point is then not simulated at the next angles).
MAX_ANGLES_PER_BATCH = 64
#: Fraction of a loop's chains reaching the cap below which the next loop takes more angles.
CAPPED_FRACTION_TO_GROW = 0.01


def max_consecutive_steps_direct(
    gait: str,
    r: np.ndarray,
    vy: np.ndarray,
    alphas_deg: np.ndarray,
    first_success: np.ndarray,
    max_steps: int,
    params: Params,
    tol: Tolerances,
    first_image: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """Largest number of constant-angle steps over the grid, by direct simulation.

    Every chain (angle, point) whose tabulated first step succeeded is simulated until it
    fails or reaches ``max_steps``, except for points already at ``max_steps`` (their maximum
    cannot grow). Angles are taken in order of decreasing first-step successes, so that the
    cap is reached early and prunes the later angles; the chains of a few angles at a time
    share one shuffled parallel loop (:func:`slipgait.constant_alpha_chains`). The result does
    not depend on how the angles are batched: pruning only skips chains of capped points.

    Parameters
    ----------
    gait : str
        "R", "W" or "GR".
    r, vy : numpy.ndarray
        Points on S, shape (n_point,) [m, m/s].
    alphas_deg : numpy.ndarray
        Angle grid, shape (n_alpha,) [degree].
    first_success : numpy.ndarray
        Tabulated one-step success, bool, shape (n_alpha, n_point).
    max_steps : int
        Cap [-].
    params : slipgait.Params
        Model parameters.
    tol : slipgait.Tolerances
        Integrator tolerances.
    first_image : tuple of numpy.ndarray, optional
        The tabulated images (r', vy') of the first step, each (n_alpha, n_point) [m, m/s],
        computed with the same model and tolerances. Given, every chain starts from its
        image and the first step is not simulated again (the tabulated step is the same
        simulation; the sweep shares its first stance between angles).

    Returns
    -------
    numpy.ndarray
        int16, shape (n_point,), in [0, max_steps].
    """
    r = np.asarray(r, dtype=np.float64)
    vy = np.asarray(vy, dtype=np.float64)
    alphas_deg = np.asarray(alphas_deg, dtype=np.float64)
    best = np.zeros(r.size, dtype=np.int16)
    if first_image is not None:
        best[first_success.any(axis=0)] = 1
    order = np.argsort(-first_success.sum(axis=1), kind="stable")
    pending = first_success.sum(axis=1)
    rng = np.random.default_rng(0)
    start, width = 0, 1
    while start < order.size:
        stop = start + 1
        # more angles while the loop is short of chains and within the current width
        while (
            stop < order.size
            and stop - start < width
            and pending[order[start:stop]].sum() < CHAINS_PER_BATCH
        ):
            stop += 1
        batch, start = order[start:stop], stop
        rows, idx = np.nonzero(first_success[batch] & (best < max_steps)[None, :])
        if idx.size == 0:
            continue
        # shuffled, so that long chains (plateaus, contiguous in the mesh's vertex order and
        # in the angle grid) are spread over the threads of the parallel loop
        perm = rng.permutation(idx.size)
        rows, idx = rows[perm], idx[perm]
        angles = batch[rows]
        if first_image is None:
            r0, vy0, cap, done = r[idx], vy[idx], max_steps, 0
        else:
            r0, vy0 = first_image[0][angles, idx], first_image[1][angles, idx]
            cap, done = max_steps - 1, 1
        n = constant_alpha_chains(gait, r0, vy0, alphas_deg[angles], cap, params, tol) + done
        np.maximum.at(best, idx, n.astype(np.int16))
        capped = np.count_nonzero(n >= max_steps) / n.size
        width = min(2 * width, MAX_ANGLES_PER_BATCH) if capped < CAPPED_FRACTION_TO_GROW else 1
    return best


def agreement(direct: np.ndarray, interp: np.ndarray) -> dict[str, float]:
    """Agreement of the interpolated step counts with the direct ones.

    Returns the fraction of points equal, within one step, and the mean signed difference
    ``interp - direct`` [-].
    """
    d = interp.astype(np.int32) - direct.astype(np.int32)
    return {
        "equal_fraction": float(np.mean(d == 0)),
        "within_one_fraction": float(np.mean(np.abs(d) <= 1)),
        "mean_difference": float(np.mean(d)),
    }
