"""The 2-D orbit search: fixed points off the diameter, period-2 orbits, and the case the
symmetric search misses; every orbit re-simulated with the independent SciPy reference."""

import json

import numpy as np
import pytest
from reference import reference_gait_step

from slipgait import Params, Tolerances
from slipgait.analyses.fixed_points import find_fixed_points, map_jacobian
from slipgait.analyses.fixed_points.orbits import (
    ORBIT_KINDS,
    ORBIT_SAME_TOL,
    orbit_search,
    search_orbits,
)
from slipgait.data.io import write_json

P = Params()
TOL = Tolerances()


@pytest.fixture(scope="module")
def gr62():
    return search_orbits("GR", 62.0, P, TOL)


@pytest.fixture(scope="module")
def w73():
    return search_orbits("W", 73.0, P, TOL, periods=(1,))


def _reference_residual(orbit) -> float:
    """|P^p(x) - x| in (r [m], vy [m/s]) by the Cartesian solve_ivp reference."""
    r, vy = orbit.r[0], orbit.vy[0]
    for _ in range(orbit.period):
        code, res = reference_gait_step(orbit.gait, r, vy, orbit.alpha)
        assert code == 0, "the reference step fails"
        r, vy = res.r, res.vy
    return float(np.hypot(r - orbit.r[0], vy - orbit.vy[0]))


def test_symmetric_search_misses_the_gr_fixed_point_at_62_degree(gr62):
    # vy'(r, 0) only touches zero there (next to a period-2 root): no sign change to refine
    assert find_fixed_points("GR", 62.0) == []
    sym = [o for o in gr62 if o.kind == "symmetric"]
    assert len(sym) == 1
    fp = sym[0]
    assert fp.period == 1 and fp.vy == (0.0,) and fp.on_diameter
    assert fp.r[0] == pytest.approx(0.98484, abs=1e-4)
    assert fp.residual < 1e-9
    assert _reference_residual(fp) < 1e-8
    # its eigenvalues are those of the (r, vy) Jacobian of the symmetric search's module
    _, eig = map_jacobian("GR", fp.r[0], 0.0, 62.0, P)
    assert np.allclose(np.sort_complex(fp.eigenvalues), np.sort_complex(eig), atol=1e-4)
    assert fp.spectral_radius > 1.0 and not fp.stable


def test_period_two_orbit_is_periodic_under_the_reference(gr62):
    two = [o for o in gr62 if o.kind == "period-2"]
    assert len(two) == 1
    orbit = two[0]
    assert orbit.period == 2 and len(orbit.r) == 2
    # two distinct points, not a fixed point counted twice
    assert np.hypot(orbit.r[1] - orbit.r[0], orbit.vy[1] - orbit.vy[0]) > 1e-3
    assert orbit.residual < 1e-8
    assert _reference_residual(orbit) < 1e-8
    assert np.isfinite(orbit.spectral_radius)


def test_asymmetric_fixed_points_are_found_and_confirmed(w73):
    kinds = sorted(o.kind for o in w73)
    assert kinds == ["asymmetric", "symmetric", "symmetric"]
    # the two symmetric ones are those of the sign-change search
    sym = sorted(o.r[0] for o in w73 if o.kind == "symmetric")
    ref = sorted(fp.r for fp in find_fixed_points("W", 73.0))
    assert np.allclose(sym, ref, atol=1e-8)
    asym = next(o for o in w73 if o.kind == "asymmetric")
    assert abs(asym.vy[0]) > 0.1 and not asym.on_diameter
    assert _reference_residual(asym) < 1e-8
    for o in w73:
        assert o.residual < 1e-8
        assert o.stable == (o.spectral_radius < 1.0)


def test_orbits_are_distinct(gr62, w73):
    for found in (gr62, w73):
        for i, a in enumerate(found):
            assert a.kind in ORBIT_KINDS and a.n_starts >= 1
            for b in found[i + 1 :]:
                if a.period == b.period:
                    gap = min(np.hypot(np.subtract(a.r, br), np.subtract(a.vy, bv)).min()
                              for br, bv in zip(b.r, b.vy, strict=True))  # fmt: skip
                    assert gap > ORBIT_SAME_TOL


def test_orbit_search_over_angles_is_json_ready(tmp_path):
    search = orbit_search([61.0, 62.0], P, TOL, gaits=("GR",), periods=(1,))
    assert search.alphas.tolist() == [61.0, 62.0]
    assert {o.alpha for o in search.orbits} == {61.0, 62.0}
    summary = search.summary()["GR"]
    assert summary["n_orbits"] == len(search.orbits)
    assert summary["n_orbits_by_kind"]["period-2"] == 0
    assert summary["n_stable"] == sum(o.stable for o in search.orbits)
    assert summary["min_spectral_radius"] == min(o.spectral_radius for o in search.orbits)
    doc = search.as_dict()
    assert doc["n_alpha"] == 2 and doc["settings"]["periods"] == [1]
    path = write_json(doc, tmp_path / "orbits.json")
    back = json.loads(path.read_text())
    assert back["orbits"][0]["gait"] == "GR" and len(back["orbits"]) == len(search.orbits)


def test_orbit_search_rejects_bad_arguments():
    with pytest.raises(ValueError, match="periods"):
        search_orbits("W", 70.0, periods=(3,))
    with pytest.raises(ValueError):
        search_orbits("X", 70.0)
    with pytest.raises(ValueError):
        search_orbits("W", 95.0)
    with pytest.raises(ValueError, match="n_starts"):
        search_orbits("W", 70.0, n_starts=0)
