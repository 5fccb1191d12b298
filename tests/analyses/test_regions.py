"""Tests of the region analyses: synthetic cases with known answers and a small real sweep."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

import slipgait
from slipgait.analyses import regions
from slipgait.analyses.interpolation import build_locator
from slipgait.analyses.regions import finite_stability, stable_step
from slipgait.analyses.table import OneStepTable
from slipgait.data.attrs import apply_cf_attrs
from slipgait.mesh import disk_mesh
from slipgait.vocabulary import GAITS

# ---------------------------------------------------------------------------------------------
# one step to the stable set


def test_stable_bracket_prefers_longest_run_then_largest_margin():
    alphas = np.arange(10, dtype=float)
    success = np.ones((10, 3), dtype=bool)
    vy = np.zeros((10, 3))
    # point 0: short run 0..2 with a root in (1, 2); long run 4..9 with a root in (5, 6)
    success[3, 0] = False
    vy[:, 0] = [1, 1, -1, 0.5, 1, 1, -1, -1, -1, -1]
    # point 1: one run, roots in (1, 2) and (4, 5): (4, 5) is farther from the ends (0 and 9)
    vy[:, 1] = [1, 1, -1, -1, -1, 1, 1, 1, 1, 1]
    # point 2: no sign change and no grid value inside the band
    vy[:, 2] = 0.5
    lo, hi = regions.select_stable_brackets(alphas, success, vy, tol=1e-3)
    assert (lo[0], hi[0]) == (5, 6)
    assert (lo[1], hi[1]) == (4, 5)
    assert (lo[2], hi[2]) == (-1, -1)


def test_stable_bracket_grid_hit_and_failed_angles():
    alphas = np.arange(5, dtype=float)
    success = np.array([[1, 1], [1, 0], [0, 1], [1, 1], [1, 1]], dtype=bool)
    vy = np.array([[0.5, 0.5], [-0.5, -0.5], [0.0, 1e-4], [0.3, 0.3], [0.3, 0.3]])
    lo, hi = regions.select_stable_brackets(alphas, success, vy, tol=1e-3)
    # point 0: sign change between angles 0 and 1, both successful
    assert (lo[0], hi[0]) == (0, 1)
    # point 1: angle 1 failed, the sign change 0 -> 1 does not count; angle 2 is a grid hit
    assert (lo[1], hi[1]) == (2, 2)


def _fake_step_arrays(root: float, fail_above: float | None = None):
    def fake(gait, r, vy, alpha, params, tol):
        alpha = np.asarray(alpha, dtype=float)
        vy_out = 0.01 * (alpha - root)
        outcome = np.zeros(alpha.shape, dtype=np.int8)
        if fail_above is not None:
            outcome[alpha > fail_above] = 1
            vy_out = np.where(alpha > fail_above, np.nan, vy_out)
        return {"vy": vy_out, "r": np.asarray(r) + 0 * alpha, "outcome": outcome}

    return fake


def test_refine_stable_alpha_converges(monkeypatch):
    monkeypatch.setattr(stable_step, "step_arrays", _fake_step_arrays(70.123456789))
    n = 4
    a_lo, a_hi = np.full(n, 70.0), np.full(n, 70.5)
    f = lambda a: 0.01 * (a - 70.123456789)  # noqa: E731
    alpha, vy_after = regions.refine_stable_alpha(
        "R", np.ones(n), np.zeros(n), a_lo, a_hi, f(a_lo), f(a_hi), None, None
    )
    np.testing.assert_allclose(alpha, 70.123456789, atol=1e-7)
    assert np.all(np.abs(vy_after) <= 1e-9)


def test_refine_stops_on_failure_inside_bracket(monkeypatch):
    # the step fails above 70.05 and the root 70.3 is in the failing part: the better end
    # (70.0, |vy'| = 3e-3) is outside the band, so no angle is reported
    monkeypatch.setattr(stable_step, "step_arrays", _fake_step_arrays(70.3, fail_above=70.05))
    alpha, vy_after = regions.refine_stable_alpha(
        "R",
        np.ones(1),
        np.zeros(1),
        np.array([70.0]),
        np.array([70.5]),
        np.array([-3e-3]),
        np.array([2e-3]),
        None,
        None,
    )
    assert np.isnan(alpha[0]) and np.isnan(vy_after[0])


# ---------------------------------------------------------------------------------------------
# finite stability (direct) and transitions


def test_direct_steps_take_the_best_angle_and_skip_capped_points(monkeypatch):
    table = np.array([[3, 0, 5], [1, 2, 5], [4, 1, 5]], dtype=np.int16)  # (alpha, point)
    calls = []

    def fake(gait, r, vy, alphas_deg, max_steps, params, tol):
        a = np.rint(np.asarray(alphas_deg)).astype(int)
        idx = np.asarray(r, dtype=int)
        calls.extend(zip(a.tolist(), idx.tolist(), strict=True))
        return np.minimum(table[a, idx], max_steps).astype(np.int16)

    monkeypatch.setattr(finite_stability, "constant_alpha_chains", fake)
    first = table > 0
    r = np.arange(3, dtype=float)
    best = regions.max_consecutive_steps_direct(
        "W", r, np.zeros(3), np.arange(3.0), first, 5, None, None
    )
    np.testing.assert_array_equal(best, [4, 2, 5])
    assert best.dtype == np.int16
    # point 2 reaches the cap at its first angle and is never simulated again
    assert sum(i == 2 for _, i in calls) == 1
    # pairs whose tabulated first step failed are never simulated
    assert all(first[a, i] for a, i in calls)


@pytest.mark.parametrize("gait", GAITS)
def test_direct_steps_from_the_tabulated_first_step_equal_full_chains(gait):
    # the sweep's first step is the same simulation as a chain's first step: starting the
    # chains at the tabulated images must not change a single count
    params, tol = slipgait.Params(), slipgait.Tolerances()
    mesh = disk_mesh(params, 150)
    r, vy = mesh["r"].values, mesh["vy"].values
    alphas = np.linspace(60.0, 80.0, 5)
    table = OneStepTable.from_sweep(slipgait.sweep(r, vy, alphas, params, tol), gait, alphas, r, vy)
    args = (gait, r, vy, alphas, table.success, 6, params, tol)
    full = regions.max_consecutive_steps_direct(*args)
    from_image = regions.max_consecutive_steps_direct(*args, first_image=(table.r, table.vy))
    np.testing.assert_array_equal(from_image, full)
    assert full.max() > 1  # some chains go beyond the tabulated step


def test_transition_angle_picks_the_most_viable_landing():
    xs, ys = np.meshgrid(np.linspace(0, 1, 11), np.linspace(0, 1, 11))
    x, y = xs.ravel(), ys.ravel()
    from scipy.spatial import Delaunay

    loc = build_locator(x, y, Delaunay(np.c_[x, y]).simplices)
    viability_j = 5.0 * x  # target gait's window grows with x: 0..5 degree
    n = x.size
    alphas = np.array([60.0, 70.0, 80.0])
    # angle 0 lands at x = 0.3 (1.5 deg), angle 1 at x = 0.9 (4.5 deg), angle 2 at x = 0.6 (3 deg)
    land_x = np.stack([np.full(n, 0.3), np.full(n, 0.9), np.full(n, 0.6)])
    land_y = np.full((3, n), 0.55)
    success = np.ones((3, n), dtype=bool)
    success[1, :5] = False  # the best angle fails for the first five points
    start_ok = np.ones(n, dtype=bool)
    start_ok[-1] = False  # not in the start gait's region
    alpha, landing, idx = regions.transition_angles(
        loc, start_ok, alphas, success, land_x, land_y, viability_j, threshold=2.0
    )
    assert np.all(alpha[5:-1] == 70.0) and np.allclose(landing[5:-1], 4.5)
    assert np.all(alpha[:5] == 80.0) and np.allclose(landing[:5], 3.0)
    assert np.isnan(alpha[-1]) and idx[-1] == -1
    # a stricter threshold leaves only the 4.5-degree landing
    alpha4, _, _ = regions.transition_angles(
        loc, start_ok, alphas, success, land_x, land_y, viability_j, threshold=4.0
    )
    assert np.all(np.isnan(alpha4[:5])) and np.all(alpha4[5:-1] == 70.0)


# ---------------------------------------------------------------------------------------------
# integration on a small real sweep


@pytest.fixture(scope="module")
def small_run():
    params = slipgait.Params()
    tol = slipgait.Tolerances()
    mesh = disk_mesh(params, 300)
    alphas = np.linspace(55.0, 90.0, 20)
    out = slipgait.sweep(mesh["r"].values, mesh["vy"].values, alphas, params=params, tol=tol)
    maps = xr.Dataset(
        {k: (("alpha", "point"), v) for k, v in out.items()},
        coords={
            "alpha": alphas,
            "r": ("point", mesh["r"].values),
            "vy": ("point", mesh["vy"].values),
        },
    )
    return params, tol, mesh, maps


def test_compute_regions_small_real_sweep(small_run):
    params, tol, mesh, maps = small_run
    cap = 6
    ds = regions.compute_regions(maps, mesh, params, tol, max_steps=cap, threads=2)
    assert list(ds["gait"].values) == ["R", "W", "GR"]
    assert list(ds["pair"].values) == ["R->GR", "GR->W", "W->GR", "W->R"]
    assert ds["steps"].dtype == np.int16 and ds["steps"].dims == ("gait", "point")
    # a bare dataset; the data layer adds the CF attributes when writing
    assert "units" not in ds["viability"].attrs
    assert apply_cf_attrs(ds)["viability"].attrs["units"] == "degree"
    for name in ("steps", "steps_interp"):
        v = ds[name].values
        assert v.min() >= 0 and v.max() <= cap
    # something walks and something runs on this mesh
    assert (ds["steps"].sel(gait="R") >= 1).any() and (ds["steps"].sel(gait="W") >= 1).any()
    # one step is possible exactly where some angle succeeds
    for g in GAITS:
        success = OneStepTable.from_maps(maps, g).success
        np.testing.assert_array_equal(ds["steps"].sel(gait=g).values >= 1, success.any(axis=0))
        np.testing.assert_array_equal(
            np.isfinite(ds["viability"].sel(gait=g).values), success.any(axis=0)
        )
    w = ds["viability"].values
    assert np.nanmin(w) >= 0 and np.nanmax(w) <= 35.0
    lo, hi = ds["viability_alpha_min"].values, ds["viability_alpha_max"].values
    np.testing.assert_allclose((hi - lo)[np.isfinite(w)], w[np.isfinite(w)])
    a = ds["alpha_to_stable"].values
    assert np.nanmin(a) >= 55.0 and np.nanmax(a) <= 90.0
    assert np.all(np.abs(ds["vy_after_stable_step"].values[np.isfinite(a)]) < 1e-3)
    t = ds["transition_alpha"].values
    assert np.all(np.isin(t[np.isfinite(t)], maps["alpha"].values))
    agreement = ds["steps_interp"].attrs["agreement_equal_fraction"]
    assert agreement.shape == (3,) and np.all((agreement >= 0) & (agreement <= 1))


def test_one_step_agreement_direct_vs_interpolated(small_run):
    """With a cap of one step both methods use only the simulated first step: they must agree."""
    params, tol, mesh, maps = small_run
    ds = regions.compute_regions(maps, mesh, params, tol, max_steps=1, threads=1)
    np.testing.assert_array_equal(ds["steps"].values, ds["steps_interp"].values)
    np.testing.assert_allclose(ds["steps_interp"].attrs["agreement_equal_fraction"], 1.0)


def test_alpha_to_stable_is_confirmed_by_a_direct_step(small_run):
    params, tol, mesh, maps = small_run
    ds = regions.compute_regions(maps, mesh, params, tol, max_steps=2, threads=2)
    checked = 0
    for g in GAITS:
        a = ds["alpha_to_stable"].sel(gait=g).values
        for p in np.flatnonzero(np.isfinite(a))[:3]:
            res = slipgait.step(g, mesh["r"].values[p], mesh["vy"].values[p], a[p], params, tol)
            assert res.ok and abs(res.vy) < 1e-3
            checked += 1
    assert checked > 0


def test_compute_regions_rejects_mismatched_inputs(small_run):
    params, tol, mesh, maps = small_run
    with pytest.raises(ValueError, match="points"):
        regions.compute_regions(maps.isel(point=slice(0, 10)), mesh, params, tol, 3, 1)
    with pytest.raises(ValueError, match="max_steps"):
        regions.compute_regions(maps, mesh, params, tol, 0, 1)
    with pytest.raises(ValueError, match="threads"):
        regions.compute_regions(maps, mesh, params, tol, 3, 0)
