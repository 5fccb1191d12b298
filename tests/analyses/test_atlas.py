"""The atlas of self-stable gaits: values against the SciPy reference, a tiny atlas as written."""

import json

import numpy as np
import pytest
from reference import as_ref_params, reference_gait_step

from slipgait import Params, Tolerances
from slipgait.analyses.atlas import (
    AtlasRow,
    atlas_dataset,
    atlas_slice,
    coexistence,
    slice_variables,
)
from slipgait.data.attrs import DATASET_VARIABLES
from slipgait.data.io import open_dataset, write_netcdf
from slipgait.data.provenance import with_provenance

# a 2 x 3 grid in each plane: W is stable at 70 deg at 816 J and 15 kN/m, R at 65 deg at 1600 J
ALPHAS = [65.0, 70.0, 75.0]
K_VALUES = [15000.0, 20000.0]
ENERGIES = [816.0, 1600.0]
N_GRID = 301


@pytest.fixture(scope="module")
def atlas():
    return atlas_dataset(ALPHAS, K_VALUES, ENERGIES, Params(), 816.0, 15000.0, n_grid=N_GRID)


def _params_at(ds, axis, value):
    if axis == "k":
        return Params(k=value, energy=ds.attrs["k_plane_energy"])
    return Params(k=ds.attrs["energy_plane_k"], energy=value)


def _reference_jacobian(gait, r, alpha, ref, h=1e-6):
    """Central differences of the independent Cartesian solve_ivp reference, in (r, vy)."""
    jac = np.zeros((2, 2))
    for col, (dr, dv) in enumerate(((h, 0.0), (0.0, h * ref.omega))):
        code_p, plus = reference_gait_step(gait, r + dr, dv, alpha, ref)
        code_m, minus = reference_gait_step(gait, r - dr, -dv, alpha, ref)
        assert code_p == 0 and code_m == 0
        jac[:, col] = [(plus.r - minus.r) / (2 * h), (plus.vy - minus.vy) / (2 * h)]
    jac[:, 1] /= ref.omega
    return jac


def _points(ds):
    """(axis, value, gait, alpha, r*, rho, stable) of every fixed point of the tiny atlas."""
    out = []
    for axis in ("k", "energy"):
        names = slice_variables(axis)
        for g in ds["gait"].values:
            for value in ds[axis].values:
                for alpha in ds["alpha"].values:
                    at = {"gait": g, axis: value, "alpha": alpha}
                    r = float(ds[names["r_star"]].sel(at))
                    if np.isfinite(r):
                        rho = float(ds[names["spectral_radius"]].sel(at))
                        stable = int(ds[names["stable"]].sel(at))
                        out.append((axis, float(value), str(g), float(alpha), r, rho, stable))
    return out


CHECKED = [
    ("k", 15000.0, "W", 70.0),  # stable walking, Geyer's energy
    ("energy", 1600.0, "R", 65.0),  # stable running at a high energy
    ("k", 20000.0, "W", 70.0),  # walking on stiffer legs, unstable (rho about 1.16)
]


def _checked_points(ds):
    pts = _points(ds)
    chosen = [p for p in pts if p[:4] in CHECKED]
    assert len(chosen) == len(CHECKED)
    # and one unstable fixed point of the atlas, the first one
    chosen.append(next(p for p in pts if not p[6]))
    return chosen


def test_tiny_atlas_values_against_reference(atlas):
    for axis, value, gait, alpha, r, rho, stable in _checked_points(atlas):
        ref = as_ref_params(_params_at(atlas, axis, value))
        code, img = reference_gait_step(gait, r, 0.0, alpha, ref)
        assert code == 0
        # the fixed point maps to itself in the independent reference
        assert abs(img.r - r) < 1e-8 and abs(img.vy) < 1e-8, (axis, value, gait, alpha)
        ev = np.linalg.eigvals(_reference_jacobian(gait, r, alpha, ref))
        rho_ref = float(np.max(np.abs(ev)))
        assert abs(rho_ref - rho) < 1e-5, (axis, value, gait, alpha, rho_ref, rho)
        assert bool(stable) == (rho_ref < 1.0)
    assert atlas["stable_k"].sel(gait="W", k=15000.0, alpha=70.0) == 1
    assert atlas["stable_energy"].sel(gait="R", energy=1600.0, alpha=65.0) == 1


def test_tiny_atlas_writes_a_valid_dataset(atlas, tmp_path):
    sizes = dict(atlas.sizes)
    assert sizes.pop("stable_range") >= 1
    assert sizes == {"gait": 3, "k": 2, "energy": 2, "alpha": 3}
    assert set(atlas.data_vars) == set(DATASET_VARIABLES["atlas"])
    assert atlas["r_star_k"].dims == ("gait", "k", "alpha")
    assert atlas["r_star_energy"].dims == ("gait", "energy", "alpha")
    ds = with_provenance(atlas, Params(energy=816.0), Tolerances())
    path = write_netcdf(ds, tmp_path / "atlas.nc")
    back = open_dataset(path)
    for name in ("stable_k", "stable_energy"):
        assert list(back[name].attrs["flag_values"]) == [0, 1]
        assert back[name].attrs["flag_meanings"] == "unstable stable"
        assert back[name].dtype == np.int8
    assert back["k"].attrs["units"] == "N m-1"
    assert back["energy"].attrs["units"] == "J"
    assert back["spectral_radius_k"].attrs["units"] == "1"
    assert back["r_star_energy"].attrs["units"] == "m"
    assert back.attrs["param_energy"] == 816.0
    np.testing.assert_array_equal(back["r_star_k"].values, atlas["r_star_k"].values)
    summary = json.loads(back.attrs["coexistence"])
    assert summary == coexistence(back)
    # stable flags agree with the refined ranges: a stable grid angle lies in a range
    for axis in ("k", "energy"):
        names = slice_variables(axis)
        st = back[names["stable"]].values.astype(bool)
        lo, hi = back[names["stable_alpha_min"]].values, back[names["stable_alpha_max"]].values
        alpha = back["alpha"].values
        inside = (alpha[None, None, :, None] >= lo[:, :, None, :] - 1e-9) & (
            alpha[None, None, :, None] <= hi[:, :, None, :] + 1e-9
        )
        assert np.array_equal(st, inside.any(axis=-1))


def test_coexistence_reports_overlap():
    ds = atlas_slice("energy", [816.0], [69.0, 70.0, 71.0], Params(), gaits=("W",), n_grid=N_GRID)
    # make R's range a copy of W's: same parameters, same angles
    both = ds.reindex(gait=["W", "R"])
    for name in ("stable_alpha_min_energy", "stable_alpha_max_energy", "stable_width_energy"):
        both[name].loc[{"gait": "R"}] = both[name].sel(gait="W").values
    out = coexistence(both)["energy"]
    assert out["both_stable"] == [816.0]
    assert out["same_alpha"][0][0] == 816.0 and out["same_alpha"][0][1] > 0


def test_bad_input():
    with pytest.raises(ValueError, match="axis"):
        slice_variables("m")
    with pytest.raises(ValueError, match="increasing"):
        atlas_slice("k", [20000.0, 15000.0], ALPHAS, Params())
    with pytest.raises(ValueError, match="too low"):
        atlas_slice("energy", [700.0], ALPHAS, Params())


def test_planes_with_different_numbers_of_ranges_merge():
    def fake_map(function, jobs):
        # rows without simulation: two ranges per row in the k plane, one in the energy plane
        for alphas, params, *_ in jobs:
            nan = np.full((1, alphas.size), np.nan)
            two = params.k == 20000.0  # the k plane's row (the energy plane is at 15 kN/m)
            rg = [[(60.0, 61.0), (70.0, 71.5)]] if two else [[(65.0, 66.0)]]
            yield AtlasRow(nan, nan, np.zeros((1, alphas.size), bool), np.zeros_like(nan), rg)

    ds = atlas_dataset(
        [60.0, 70.0], [20000.0], [900.0], Params(), 816.0, 15000.0, gaits=("W",), map_rows=fake_map
    )
    assert ds.sizes["stable_range"] == 2
    assert ds["stable_width_k"].sel(gait="W", k=20000.0) == 2.5
    np.testing.assert_array_equal(ds["stable_alpha_max_energy"].values[0, 0], [66.0, np.nan])
    assert "coexistence" not in ds.attrs  # it needs both W and R
