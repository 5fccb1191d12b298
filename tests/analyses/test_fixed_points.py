"""Symmetric fixed points of the gait maps: roots, Jacobian, stability, continuation, dataset."""

import json

import numpy as np
import pytest
from reference import reference_gait_step

from slipgait import Params, Tolerances, step
from slipgait.analyses.fixed_points import (
    find_fixed_points,
    fixed_point_at_radius,
    fixed_point_curves,
    fixed_points_dataset,
    map_jacobian,
    section_from_stereo,
    stereo_from_section,
)
from slipgait.data.attrs import DATASET_VARIABLES
from slipgait.data.io import open_dataset, write_netcdf
from slipgait.data.provenance import with_provenance

P = Params()

# (gait, alpha [degree]): a stable walking fixed point, a running one (rank-1 map, saddle),
# grounded running (complex pair outside the unit circle), two walking fixed points at 73 deg
CASES = [("W", 70.0), ("R", 85.0), ("GR", 63.5), ("W", 73.0)]


@pytest.fixture(scope="module")
def found():
    return {case: find_fixed_points(*case) for case in CASES}


def test_fixed_points_exist_where_expected(found):
    assert len(found[("W", 70.0)]) == 1
    assert len(found[("R", 85.0)]) == 1
    assert len(found[("GR", 63.5)]) == 1
    assert len(found[("W", 73.0)]) == 2
    assert find_fixed_points("R", 60.0) == []  # running needs steep legs at 820 J


@pytest.mark.parametrize("case", CASES)
def test_fixed_point_is_returned_by_step(found, case):
    gait, alpha = case
    for fp in found[case]:
        res = step(gait, fp.r, fp.vy, alpha)
        assert res.ok and res.gait == gait
        assert abs(res.r - fp.r) < 1e-9
        assert abs(res.vy - fp.vy) < 1e-9
        assert fp.vy == 0.0
        assert fp.residual < 1e-9


def _reference_jacobian(gait, r, alpha, h=1e-6):
    """Central differences of the independent Cartesian solve_ivp reference, in (r, vy)."""
    jac = np.zeros((2, 2))
    for col, (dr, dv) in enumerate(((h, 0.0), (0.0, h * P.omega))):
        code_p, plus = reference_gait_step(gait, r + dr, dv, alpha)
        code_m, minus = reference_gait_step(gait, r - dr, -dv, alpha)
        assert code_p == 0 and code_m == 0
        jac[:, col] = [(plus.r - minus.r) / (2 * h), (plus.vy - minus.vy) / (2 * h)]
    jac[:, 1] /= P.omega
    return jac


@pytest.mark.parametrize("case", CASES)
def test_eigenvalues_agree_with_reference_jacobian(found, case):
    gait, alpha = case
    for fp in found[case]:
        ref = _reference_jacobian(gait, fp.r, alpha)
        ev = np.linalg.eigvals(ref)
        ev = ev[np.argsort(-np.abs(ev))]
        assert np.max(np.abs(ev - fp.eigenvalues)) < 1e-5
        # the (r, vy) Jacobian from the chain rule is the reference's
        assert np.allclose(fp.jacobian, ref, rtol=1e-4, atol=1e-4)


def test_stability_verdicts(found):
    (w70,) = found[("W", 70.0)]
    assert w70.stable and w70.spectral_radius < 0.95
    assert abs(w70.eigenvalues[0].imag) > 0.1  # a focus: complex pair
    (r85,) = found[("R", 85.0)]
    assert not r85.stable and r85.spectral_radius > 2.0
    # after a running step the state depends on one number only (the flight's vx): rank 1
    assert abs(r85.eigenvalues[1]) < 1e-5
    assert abs(np.linalg.det(r85.jacobian)) < 1e-4
    (gr,) = found[("GR", 63.5)]
    assert not gr.stable and 1.0 < gr.spectral_radius < 1.5


def test_stable_fixed_point_attracts(found):
    (w70,) = found[("W", 70.0)]
    r, vy = w70.r + 2e-3, 0.02
    d0 = np.hypot(r - w70.r, vy)
    for _ in range(40):
        res = step("W", r, vy, 70.0)
        assert res.ok
        r, vy = res.r, res.vy
    assert np.hypot(r - w70.r, vy) < 0.2 * d0


def test_jacobian_in_stereographic_chart_near_the_rim():
    # near alpha = 90 the running fixed point lies 8e-5 m from the rim of the disk (vx -> 0),
    # where derivatives in (r, vy) blow up; the stereographic chart stays smooth: the
    # eigenvalues hardly depend on the step, and the map keeps its rank 1
    (fp,) = find_fixed_points("R", 89.5)
    assert fp.vx < 0.06
    for h in (3e-5, 3e-6):
        _, ev = map_jacobian("R", fp.r, 0.0, 89.5, h=h)
        assert abs(fp.spectral_radius - abs(ev[0])) < 1e-3
        assert abs(ev[1]) < 1e-3
    assert 2.0 < fp.spectral_radius < 2.1


def test_stereographic_chart_round_trip():
    rng = np.random.default_rng(3)
    rho = P.L * np.sqrt(rng.uniform(0, 1, 200))
    phi = rng.uniform(0, 2 * np.pi, 200)
    r, vy = P.from_hat(rho * np.cos(phi), rho * np.sin(phi))
    u, w = stereo_from_section(P, r, vy)
    r2, vy2 = section_from_stereo(P, u, w)
    assert np.allclose(r2, r, atol=1e-13) and np.allclose(vy2, vy, atol=1e-11)


def test_fixed_point_at_radius_recovers_the_angle(found):
    (w70,) = found[("W", 70.0)]
    alpha = fixed_point_at_radius("W", w70.r, 69.5, 70.5)
    assert alpha == pytest.approx(70.0, abs=1e-8)
    assert fixed_point_at_radius("W", w70.r, 65.0, 66.0) is None


def test_continuation_refines_stable_range():
    alphas = np.arange(67.0, 72.51, 0.5)
    curves = fixed_point_curves(alphas, gaits=("W",), n_grid=401)
    (rng,) = curves.ranges["W"]
    assert rng.end_kinds == ("eigenvalue", "eigenvalue")
    assert 68.0 < rng.alpha_min < 68.5 and 71.0 < rng.alpha_max < 71.5
    # just inside the refined ends the fixed point is stable, just outside it is not
    for a, inside in (
        (rng.alpha_min + 1e-5, True),
        (rng.alpha_min - 1e-5, False),
        (rng.alpha_max - 1e-5, True),
        (rng.alpha_max + 1e-5, False),
    ):
        fps = [fp for fp in find_fixed_points("W", a, n_grid=401) if 0.97 < fp.r < 0.985]
        assert len(fps) == 1 and fps[0].stable == inside, a
    assert curves.min_spectral_radius["W"][0] < 0.9


def test_dataset_round_trip(tmp_path):
    alphas = np.arange(82.0, 84.1, 1.0)
    curves = fixed_point_curves(alphas, n_grid=301)
    ds = fixed_points_dataset(curves)
    for name in DATASET_VARIABLES["fixed_points"]:
        assert name in ds
    assert ds["r_star"].dims == ("gait", "branch", "alpha")
    assert ds["eig_re"].dims == ("gait", "branch", "alpha", "eig")
    # bare: the data layer adds the CF attributes and the provenance when it writes
    assert "units" not in ds["r_star"].attrs and "param_energy" not in ds.attrs
    path = write_netcdf(with_provenance(ds, P, Tolerances()), tmp_path / "fixed_points.nc")
    back = open_dataset(path)
    assert back["r_star"].attrs["units"] == "m"
    assert int(back["n_fixed_points"].sel(gait="R").sum()) == 3
    assert int(back["stable"].sel(gait="R").sum()) == 0
    assert json.loads(back.attrs["self_stable_ranges_R"]) == []
    r = back["r_star"].sel(gait="R").values
    assert np.isfinite(r).sum() == 3
    assert back.attrs["param_energy"] == 820.0
    assert back.attrs["self_stable_width_R"] == 0.0 and int(back.attrs["n_grid"]) == 301


def test_bad_input():
    with pytest.raises(ValueError, match="gait"):
        find_fixed_points("Q", 70.0)
    with pytest.raises(ValueError, match="alpha"):
        find_fixed_points("W", 95.0)
    with pytest.raises(ValueError, match="n_grid"):
        find_fixed_points("W", 70.0, n_grid=1)
    with pytest.raises(ValueError, match="increasing"):
        fixed_point_curves([70.0, 69.0], gaits=("W",))
