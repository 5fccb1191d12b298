"""The paper's interpolated step on maps tabulated at the angles of a sequence."""

from __future__ import annotations

import numpy as np
import pytest

from slipgait import Params, Tolerances, step_arrays
from slipgait.analyses import transition_example as te
from slipgait.vocabulary import GAITS, Gait, Outcome

P = Params()
TOL = Tolerances()


@pytest.fixture(scope="module")
def small_maps() -> te.SectionMaps:
    return te.section_maps([72.0, 81.886], P, TOL, 2000)


def test_section_maps_layout(small_maps):
    m = small_maps
    assert m.alphas.tolist() == [72.0, 81.886]
    assert m.success.shape == (3, 2, 2000) and m.r_hat.shape == (3, 2, 2000)
    # W and GR are the two labels of one D step: never both at one vertex and angle
    w, gr = GAITS.index(Gait.W.name), GAITS.index(Gait.GR.name)
    assert not np.any(m.success[w] & m.success[gr])
    assert np.all(np.isnan(m.r_hat[~m.success]))
    assert m.alpha_index(81.886) == 1
    with pytest.raises(ValueError, match="not tabulated"):
        m.alpha_index(75.0)
    with pytest.raises(ValueError, match="at least one"):
        te.section_maps([], P, TOL, 100)


def test_interpolated_step_exact_at_vertices_and_conservative(small_maps):
    m = small_maps
    fn = te.interpolated_step_fn(m)
    tri = m.locator.triangles
    code = Gait.W.code  # W at 72 degree
    row = GAITS.index(Gait.W.name)
    ok_v = m.success[row, 0]
    # a vertex all of whose triangles succeed: the interpolated step is the tabulated one
    bad_tri = ~ok_v[tri].all(axis=1)
    touching_bad = np.zeros(m.n_vertices, dtype=bool)
    touching_bad[tri[bad_tri].ravel()] = True
    inner = np.flatnonzero(ok_v & ~touching_bad)[:50]
    assert inner.size > 10
    r, vy = P.from_hat(m.locator.x[inner], m.locator.y[inner])
    ok, r2, v2 = fn(code, np.asarray(r), np.asarray(vy), 1, np.full(inner.size, 72.0))
    assert ok.all()
    rt, vt = P.from_hat(m.r_hat[row, 0, inner], m.vy_hat[row, 0, inner])
    np.testing.assert_allclose(r2, rt, atol=1e-12)
    np.testing.assert_allclose(v2, vt, atol=1e-12)
    # the centroid of a triangle with a failed vertex fails (conservative rule)
    t = np.flatnonzero(bad_tri & ok_v[tri].any(axis=1))[:20]
    cx = m.locator.x[tri[t]].mean(axis=1)
    cy = m.locator.y[tri[t]].mean(axis=1)
    r, vy = P.from_hat(cx, cy)
    ok, r2, _ = fn(code, np.asarray(r), np.asarray(vy), 1, np.full(t.size, 72.0))
    assert not ok.any() and np.isnan(r2).all()
    with pytest.raises(ValueError, match="one tabulated angle"):
        fn(code, np.asarray(r), np.asarray(vy), 1, np.linspace(72.0, 81.886, t.size))


def test_interpolated_step_close_to_simulation_inside_triangles(small_maps):
    m = small_maps
    fn = te.interpolated_step_fn(m)
    rng = np.random.default_rng(3)
    rh = 0.5 * P.L * (rng.random(400) - 0.5)
    vh = 0.5 * P.L * (rng.random(400) - 0.5)
    r, vy = P.from_hat(rh, vh)
    r, vy = np.asarray(r), np.asarray(vy)
    ok, r2, v2 = fn(Gait.W.code, r, vy, 1, np.full(r.size, 72.0))
    d = step_arrays("W", r[ok], vy[ok], 72.0, P, TOL)
    assert ok.sum() > 50
    # every interpolated success is a true success, and the images agree to a fraction of L
    assert np.all(d["outcome"] == Outcome.SUCCESS)
    err = np.hypot(*(np.asarray(P.to_hat(d["r"], d["vy"])) - np.asarray(P.to_hat(r2[ok], v2[ok]))))
    assert np.median(err) < 0.01 * P.L
