"""Tests of the mesh locator, linear interpolation and the interpolated map iteration."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import Delaunay

from slipgait.analyses.interpolation import (
    build_locator,
    interpolate_vertex_field,
    iterate_constant_alpha,
    locate,
)


def _grid_mesh(nx: int = 21, ny: int = 11, dx: float = 0.1):
    """Structured mesh of [0, (nx-1) dx] x [0, (ny-1) dx], each square split in two."""
    xs, ys = np.meshgrid(np.arange(nx) * dx, np.arange(ny) * dx, indexing="xy")
    x, y = xs.ravel(), ys.ravel()
    tris = []
    for j in range(ny - 1):
        for i in range(nx - 1):
            a = j * nx + i
            b, c, d = a + 1, a + nx, a + nx + 1
            tris += [(a, b, d), (a, d, c)]
    return x, y, np.array(tris)


def _disk_mesh(n: int = 2000, seed: int = 1):
    rng = np.random.default_rng(seed)
    h = 120
    th = 2 * np.pi * np.arange(h) / h
    rho = np.sqrt(rng.uniform(0, 0.97**2, n - h))
    ph = rng.uniform(0, 2 * np.pi, n - h)
    x = np.concatenate([np.cos(th), rho * np.cos(ph)])
    y = np.concatenate([np.sin(th), rho * np.sin(ph)])
    return x, y, Delaunay(np.c_[x, y]).simplices


def test_locate_matches_scipy_inside_hull():
    x, y, tri = _disk_mesh()
    loc = build_locator(x, y, tri)
    rng = np.random.default_rng(2)
    q = rng.uniform(-1, 1, (2, 20000))
    t, lam = locate(loc, q[0], q[1])
    ref = Delaunay(np.c_[x, y]).find_simplex(q.T)
    inside = ref >= 0
    # same triangle (points on shared edges are measure zero for random queries)
    assert np.mean(t[inside] == ref[inside]) == 1.0
    np.testing.assert_allclose(lam[inside].sum(axis=1), 1.0, atol=1e-12)
    assert np.all(lam[inside] >= -1e-12)
    # far outside the disk: off the mesh
    assert np.all(t[np.hypot(q[0], q[1]) > 1.2] == -1)


def test_interpolation_exact_for_linear_field():
    x, y, tri = _disk_mesh()
    loc = build_locator(x, y, tri)
    rng = np.random.default_rng(3)
    rho, ph = np.sqrt(rng.uniform(0, 0.9, 5000)), rng.uniform(0, 2 * np.pi, 5000)
    qx, qy = rho * np.cos(ph), rho * np.sin(ph)
    values = np.stack([3.0 * x - 2.0 * y + 0.5, -x + 7.0 * y])
    got = interpolate_vertex_field(loc, values, qx, qy)
    np.testing.assert_allclose(got[0], 3.0 * qx - 2.0 * qy + 0.5, atol=1e-12)
    np.testing.assert_allclose(got[1], -qx + 7.0 * qy, atol=1e-12)


def test_sliver_between_polygon_and_circle_is_extrapolated():
    x, y, tri = _disk_mesh()
    loc = build_locator(x, y, tri)
    # midpoints of boundary edges pushed out onto the circle: outside the hull, inside the disk
    th = 2 * np.pi * (np.arange(120) + 0.5) / 120
    qx, qy = np.cos(th), np.sin(th)
    assert np.all(Delaunay(np.c_[x, y]).find_simplex(np.c_[qx, qy]) < 0)
    got = interpolate_vertex_field(loc, 2.0 * x + y, qx, qy)
    np.testing.assert_allclose(got, 2.0 * qx + qy, atol=1e-12)


def test_off_mesh_points_are_nan():
    x, y, tri = _grid_mesh()
    loc = build_locator(x, y, tri)
    got = interpolate_vertex_field(loc, x, np.array([-5.0, 0.55, np.nan]), np.array([0.5, 0.5, 0]))
    assert np.isnan(got[0]) and np.isnan(got[2])
    assert got[1] == pytest.approx(0.55, abs=1e-12)


def test_iterate_translation_with_failure_front():
    """x -> x + 0.13 on a 0.1-grid; steps fail where the triangle has a vertex with x > 1."""
    x, y, tri = _grid_mesh()
    loc = build_locator(x, y, tri)
    shift = 0.13
    ok = (x <= 1.0 + 1e-9)[None, :]
    cap = 30
    steps = iterate_constant_alpha(loc, (x + shift)[None, :], y[None, :], ok, cap)
    expected = np.zeros(x.size, dtype=int)
    for v, x0 in enumerate(x):
        if x0 > 1.0 + 1e-9:
            continue
        n = 1
        # the point x0 + 0.13 n lies strictly between grid lines for n < 10; its triangle has
        # only successful vertices iff it lies left of x = 1
        while n < cap and x0 + shift * n < 1.0:
            n += 1
        expected[v] = n
    np.testing.assert_array_equal(steps[0], expected)


def test_iterate_contraction_reaches_cap_and_respects_alpha_rows():
    x, y, tri = _disk_mesh()
    loc = build_locator(x, y, tri)
    ok = np.ones((2, x.size), dtype=bool)
    ok[1, :] = False  # second angle: every vertex fails its first step
    ix = np.stack([0.5 * x, 0.5 * x])
    iy = np.stack([0.5 * y, 0.5 * y])
    steps = iterate_constant_alpha(loc, ix, iy, ok, 12)
    assert steps.dtype == np.int16
    assert np.all(steps[0] == 12)
    assert np.all(steps[1] == 0)


def test_iterate_non_finite_image_counts_as_failure():
    x, y, tri = _grid_mesh()
    loc = build_locator(x, y, tri)
    # every vertex maps to (0.07, 0.02), inside the triangle (0, 0)-(0.1, 0)-(0.1, 0.1)
    ix = np.full((1, x.size), 0.07)
    iy = np.full((1, x.size), 0.02)
    ok = np.ones((1, x.size), bool)
    steps = iterate_constant_alpha(loc, ix, iy, ok, 5)
    assert np.all(steps == 5)
    ix[0, 0] = np.nan  # vertex 0, a corner of that triangle, has no image
    steps = iterate_constant_alpha(loc, ix, iy, ok, 5)
    assert steps[0, 0] == 0
    # the others take their tabulated first step, then land in a triangle with a failed vertex
    assert np.all(steps[0, 1:] == 1)


def test_bad_inputs_raise_value_error():
    x, y, tri = _grid_mesh()
    with pytest.raises(ValueError, match="triangles"):
        build_locator(x, y, tri[:, :2])
    with pytest.raises(ValueError, match="vertex indices"):
        build_locator(x, y, tri + x.size)
    loc = build_locator(x, y, tri)
    with pytest.raises(ValueError, match="max_steps"):
        iterate_constant_alpha(loc, x[None], y[None], np.ones((1, x.size), bool), 0)
    with pytest.raises(ValueError, match="values"):
        interpolate_vertex_field(loc, np.ones(3), np.zeros(1), np.zeros(1))
