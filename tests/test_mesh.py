"""Delaunay mesh of the energy disk: topology, geometry, determinism, the paper's counts."""

import math

import numpy as np
import pytest

from slipgait import Params
from slipgait.mesh import BOUNDARY_RATIO, boundary_count, disk_mesh, disk_points, triangulate

P = Params()


def _triangle_angles(x, y, tri):
    pts = np.column_stack([x, y])[tri]  # (T, 3, 2)
    angles = []
    for i in range(3):
        u = pts[:, (i + 1) % 3] - pts[:, i]
        v = pts[:, (i + 2) % 3] - pts[:, i]
        cos = np.sum(u * v, axis=1) / (np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1))
        angles.append(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))
    return np.stack(angles, axis=1)


def _signed_area(x, y, tri):
    a, b, c = (np.column_stack([x, y])[tri[:, i]] for i in range(3))
    return 0.5 * (
        (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    )


@pytest.mark.parametrize("n", [12, 50, 300, 3000])
def test_euler_formula_and_quality(n):
    mesh = disk_mesh(P, n)
    x, y = mesh["r_hat"].values, mesh["vy_hat"].values
    tri = mesh["triangles"].values
    h = int(mesh.attrs["n_boundary"])
    assert mesh.sizes["point"] == n
    assert tri.dtype == np.int32 and tri.shape[1] == 3
    # Euler's formula for a triangulated disk with h hull vertices
    assert tri.shape[0] == 2 * n - h - 2
    # every vertex is used, every triangle has three distinct vertices
    assert np.array_equal(np.unique(tri), np.arange(n))
    assert np.all((tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2]))
    # inside the closed disk, the first h vertices on its boundary
    radius = np.hypot(x, y)
    assert np.all(radius <= P.L * (1 + 1e-15))
    np.testing.assert_allclose(radius[:h], P.L, rtol=1e-15)
    assert np.all(radius[h:] < P.L * (1 - 1e-3))
    # counter-clockwise, no degenerate triangle, well shaped
    area = _signed_area(x, y, tri)
    assert np.all(area > 1e-6 * math.pi * P.L**2 / n)
    np.testing.assert_allclose(area.sum(), 0.5 * h * P.L**2 * math.sin(2 * math.pi / h), rtol=1e-12)
    assert _triangle_angles(x, y, tri).min() > 20.0


def test_every_edge_is_shared_by_at_most_two_triangles_and_boundary_is_the_circle():
    mesh = disk_mesh(P, 300)
    tri = mesh["triangles"].values
    h = int(mesh.attrs["n_boundary"])
    edges = np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    uniq, counts = np.unique(edges, axis=0, return_counts=True)
    assert counts.max() == 2
    boundary_edges = uniq[counts == 1]
    # the hull is exactly the ring of boundary vertices 0..h-1, consecutive neighbours
    assert len(boundary_edges) == h
    assert np.all(boundary_edges < h)
    gaps = np.abs(boundary_edges[:, 1] - boundary_edges[:, 0])
    assert np.all((gaps == 1) | (gaps == h - 1))


def test_paper_counts():
    # the paper's mesh: 65896 vertices, 131245 triangles -> 545 boundary vertices
    assert boundary_count(65896) == 545
    assert 2 * 65896 - boundary_count(65896) - 2 == 131245
    x, y, h = disk_points(1.0, 65896)
    tri = triangulate(x, y)
    assert h == 545
    assert tri.shape == (131245, 3)


def test_boundary_count_grows_like_sqrt():
    for n in (100, 1000, 10000):
        assert boundary_count(n) == round(BOUNDARY_RATIO * math.sqrt(n))


def test_coordinates_and_attrs():
    mesh = disk_mesh(P, 200)
    r, vy = P.from_hat(mesh["r_hat"].values, mesh["vy_hat"].values)
    np.testing.assert_allclose(mesh["r"].values, r, rtol=0, atol=1e-15)
    np.testing.assert_allclose(mesh["vy"].values, vy, rtol=0, atol=1e-15)
    assert bool(np.all(P.on_disk(mesh["r"].values, mesh["vy"].values)))
    # CF attributes are added when the file is written (tests/data/test_datasets.py)
    assert mesh["triangles"].dtype == np.int32 and mesh["triangles"].dims == ("triangle", "corner")
    assert mesh.attrs["L"] == pytest.approx(P.L)
    assert mesh.attrs["energy"] == 820.0


def test_deterministic():
    a, b = disk_mesh(P, 500), disk_mesh(P, 500)
    assert np.array_equal(a["triangles"].values, b["triangles"].values)
    assert np.array_equal(a["r_hat"].values, b["r_hat"].values)


def test_radius_follows_energy():
    low = disk_mesh(P.with_energy(790.0), 100)
    assert np.hypot(low["r_hat"], low["vy_hat"]).max() == pytest.approx(
        P.with_energy(790.0).L, rel=1e-15
    )


@pytest.mark.parametrize("n", [0, 11, 12.5, -3])
def test_bad_vertex_count(n):
    with pytest.raises(ValueError, match="n_vertices"):
        disk_mesh(P, n)


def test_bad_radius():
    with pytest.raises(ValueError, match="radius"):
        disk_points(-1.0, 100)


def test_duplicate_points_rejected():
    with pytest.raises(ValueError, match="not mesh vertices"):
        triangulate(np.array([0.0, 1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0, 0.0]))


@pytest.mark.parametrize("bad", [11, 0, -5, 12.5, True, "20", None, float("nan"), float("inf")])
def test_bad_vertex_counts_are_one_value_error(bad):
    with pytest.raises(ValueError, match=r"n_vertices must be an integer >= 12, got"):
        disk_points(1.0, bad)


def test_integral_float_vertex_count_accepted():
    x, _, _ = disk_points(1.0, 20.0)
    assert x.size == 20
