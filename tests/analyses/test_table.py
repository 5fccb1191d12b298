"""Tests of the one-step table: from a maps dataset, a sweep and a set of states agree."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from slipgait import Params, Tolerances, step_arrays, sweep
from slipgait.analyses.table import OneStepTable, gait_tables, mesh_tables, table_variables
from slipgait.vocabulary import GAITS, Gait, Outcome


@pytest.fixture(scope="module")
def small():
    params, tol = Params(), Tolerances()
    rng = np.random.default_rng(3)
    r = rng.uniform(0.9, 0.99, 12)
    vy = rng.uniform(-0.3, 0.3, 12)
    alphas = np.array([62.0, 68.0, 74.0, 80.0])
    out = sweep(r, vy, alphas, params, tol)
    maps = xr.Dataset(
        {k: (("alpha", "point"), np.asarray(v)) for k, v in out.items()},
        coords={"alpha": alphas, "r": ("point", r), "vy": ("point", vy)},
    )
    return params, tol, r, vy, alphas, out, maps


@pytest.mark.parametrize("gait", GAITS)
def test_maps_sweep_and_states_agree(small, gait):
    params, tol, r, vy, alphas, out, maps = small
    a = OneStepTable.from_maps(maps.transpose("point", "alpha"), gait)
    b = OneStepTable.from_sweep(out, gait, alphas, r, vy)
    c = OneStepTable.from_states(gait, r, vy, alphas, params, tol)
    for t in (a, b, c):
        assert t.gait == gait and t.success.shape == (alphas.size, r.size)
        np.testing.assert_array_equal(t.success, a.success)
        np.testing.assert_allclose(t.r, a.r, rtol=0, atol=1e-12)
        np.testing.assert_allclose(t.vy, a.vy, rtol=0, atol=1e-12)
        # images exactly where the step succeeded
        assert np.all(np.isfinite(t.r) == t.success) and np.all(np.isfinite(t.vx) == t.success)
    np.testing.assert_array_equal(a.r0, r)
    assert a.success.any()


def test_double_support_label_is_the_gait(small):
    _, _, _, _, _, out, maps = small
    w, gr = OneStepTable.from_maps(maps, "W"), OneStepTable.from_maps(maps, "GR")
    d_ok = np.asarray(out["D_outcome"]) == Outcome.SUCCESS
    np.testing.assert_array_equal(w.success | gr.success, d_ok)
    assert not np.any(w.success & gr.success)
    np.testing.assert_array_equal(w.success, d_ok & (np.asarray(out["D_gait"]) == Gait.W.code))
    assert np.all(gr.outcome[w.success] == Outcome.WRONG_GAIT)


def test_states_table_matches_single_steps(small):
    params, tol, r, vy, alphas, _, _ = small
    t = OneStepTable.from_states("R", r[:3], vy[:3], alphas, params, tol)
    res = step_arrays("R", r[1], vy[1], alphas[2], params, tol)
    assert bool(t.success[2, 1]) == (int(res["outcome"]) == Outcome.SUCCESS)
    if t.success[2, 1]:
        assert t.r[2, 1] == float(res["r"]) and t.vy[2, 1] == float(res["vy"])
    rh, vyh = t.hat_images(params)
    assert np.all(np.isfinite(rh) == t.success)


def test_legacy_gait_tables_and_errors(small):
    _, _, _, _, _, _, maps = small
    success, r_img, vy_img = gait_tables(maps, "W")
    t = OneStepTable.from_maps(maps, "W")
    np.testing.assert_array_equal(success, t.success)
    np.testing.assert_array_equal(r_img, t.r)
    with pytest.raises(ValueError, match="gait"):
        OneStepTable.from_maps(maps, "X")
    with pytest.raises(ValueError, match="D_gait"):
        OneStepTable.from_maps(maps.drop_vars("D_gait"), "GR")


def test_mesh_tables_are_sweep_tables(small):
    params, tol, r, vy, alphas, out, _ = small
    mesh = xr.Dataset({"r": ("point", r), "vy": ("point", vy)})
    tables = mesh_tables(mesh, alphas, params, tol)
    assert tuple(tables) == GAITS
    for g, t in tables.items():
        ref = OneStepTable.from_sweep(out, g, alphas, r, vy)
        np.testing.assert_array_equal(t.success, ref.success)
        np.testing.assert_array_equal(t.r, ref.r)


@pytest.mark.parametrize("gait", GAITS)
def test_table_from_its_variables_only(small, gait):
    # what the regions read from a maps file: the table is the same without the others
    params, tol, r, vy, alphas, out, maps = small
    names = table_variables([gait])
    assert set(names) <= set(maps.data_vars) and f"{names[0][0]}_step_time" not in names
    full = OneStepTable.from_maps(maps, gait)
    part = OneStepTable.from_maps(maps[names], gait)
    for key in ("success", "r", "vy", "outcome"):
        np.testing.assert_array_equal(getattr(part, key), getattr(full, key))
    # without vx in the source, vx is NaN everywhere (a read-only view, not an array)
    assert part.vx.shape == full.vx.shape and np.isnan(part.vx).all()
    assert table_variables() == [*table_variables(["R"]), *table_variables(["W", "GR"])]


def test_hat_images_are_computed_once_and_read_only(small):
    params, _, r, vy, alphas, out, _ = small
    table = OneStepTable.from_sweep(out, "R", alphas, r, vy)
    rh, vyh = table.hat_images(params)
    assert table.hat_images(params)[0] is rh
    expected = params.to_hat(table.r, table.vy)
    np.testing.assert_array_equal(rh, expected[0])
    np.testing.assert_array_equal(vyh, expected[1])
    with pytest.raises(ValueError, match="read-only"):
        rh[0, 0] = 0.0
    # another energy: its own images
    other = Params(energy=params.energy + 10.0)
    assert table.hat_images(other)[0] is not rh
