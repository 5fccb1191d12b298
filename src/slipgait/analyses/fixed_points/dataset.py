"""The fixed-point curves as a dataset (dims gait, branch, alpha, eig).

The dataset is bare: the CF attributes of its variables are set by the data layer when it is
written (:func:`slipgait.data.io.write_netcdf`), and so is its provenance. Its global
attributes hold what the analysis found and how: the refined self-stable ranges, the
smallest spectral radius and the settings of the root search and of the Jacobian.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from slipgait.analyses.fixed_points.continuation import FixedPointCurves
from slipgait.analyses.fixed_points.jacobian import JACOBIAN_STEP, JACOBIAN_TOL

__all__ = ["fixed_points_dataset"]

_TITLE = "symmetric fixed points of the one-step maps R, W, GR and their stability"


def fixed_points_dataset(curves: FixedPointCurves) -> xr.Dataset:
    """The fixed-point curves as a dataset (dims gait, branch, alpha, eig).

    Variables ``r_star``, ``vy_star`` (gait, branch, alpha) [m, m/s], ``eig_re``, ``eig_im``
    (gait, branch, alpha, eig), ``stable`` (int8; 0 also where the branch has no fixed point,
    r_star NaN there) and ``n_fixed_points`` (gait, alpha). The self-stable ranges go into the
    global attributes ``self_stable_ranges_{gait}`` (JSON list of [alpha_min, alpha_max]
    [degree]) and ``self_stable_width_{gait}`` [degree], the smallest spectral radius into
    ``min_spectral_radius_{gait}`` and ``min_spectral_radius_alpha_{gait}`` (NaN where there is
    no fixed point). The full :meth:`FixedPointCurves.summary` is not in the dataset: it has
    NaN where JSON has none, so the writer adds it as the ``summary`` attribute.

    Parameters
    ----------
    curves : FixedPointCurves
        Result of :func:`slipgait.analyses.fixed_points.fixed_point_curves`.

    Returns
    -------
    xarray.Dataset
        Without CF variable attributes and without provenance (the data layer adds them).
    """
    dims3 = ("gait", "branch", "alpha")
    vy = np.where(np.isfinite(curves.r), 0.0, np.nan)
    ds = xr.Dataset(
        {
            "r_star": (dims3, curves.r),
            "vy_star": (dims3, vy),
            "eig_re": ((*dims3, "eig"), curves.eigenvalues.real),
            "eig_im": ((*dims3, "eig"), curves.eigenvalues.imag),
            "stable": (dims3, curves.stable.astype(np.int8)),
            "n_fixed_points": (("gait", "alpha"), curves.n_fixed_points.astype(np.int16)),
        },
        coords={
            "gait": ("gait", list(curves.gaits)),
            "alpha": ("alpha", curves.alphas),
            "eig": ("eig", np.arange(2, dtype=np.int8)),
        },
    )
    ds["stable"].attrs["comment"] = (
        "0 also where the branch has no fixed point at that angle (r_star is NaN there); "
        "eigenvalues largest modulus first"
    )
    attrs = {
        "title": _TITLE,
        "n_grid": int(curves.n_grid),
        "jacobian_step_relative": JACOBIAN_STEP,
        "jacobian_rtol": JACOBIAN_TOL.rtol,
        "jacobian_atol": JACOBIAN_TOL.atol,
    }
    for g in curves.gaits:
        ranges = curves.ranges[g]
        rho, at = curves.min_spectral_radius[g]
        attrs[f"self_stable_ranges_{g}"] = json.dumps([[x.alpha_min, x.alpha_max] for x in ranges])
        attrs[f"self_stable_width_{g}"] = float(sum(x.width for x in ranges))
        attrs[f"min_spectral_radius_{g}"] = float(rho)
        attrs[f"min_spectral_radius_alpha_{g}"] = float(at)
    ds.attrs = attrs
    return ds
