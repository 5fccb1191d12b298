"""The notebook API: forces and energies of a Trajectory, reprs, to_xarray, sample_disk.

The forces are checked against physics the code does not use to compute them: Newton's
second law by finite differences of the sampled velocities, and the impulse of a periodic
walking stride (the vertical impulse of one period equals m g T).
"""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest

import slipgait
from slipgait import Params, StepResult, Trajectory
from slipgait.mesh import sample_disk
from slipgait.vocabulary import Outcome

P = Params()

#: The symmetric walking fixed point at alpha = 70 degrees, E = 820 J
#: (``slipgait fixed-points W --alpha 70``: r* = 0.976289775 m, vy* = 0, period 0.419200 s).
W_FIXED = (0.976289775, 0.0, 70.0)
W_PERIOD = 0.419200


@pytest.fixture(scope="module")
def walk() -> Trajectory:
    r, vy, alpha = W_FIXED
    return slipgait.trajectory(r, vy, [alpha] * 3, "W", P, dt=0.0005)


@pytest.fixture(scope="module")
def run() -> Trajectory:
    return slipgait.trajectory(0.8825, 0.0, [81.25] * 4, "R", P, dt=0.001)


@pytest.fixture(scope="module")
def grounded() -> Trajectory:
    return slipgait.trajectory(0.97, 0.0, [63.45], "GR", P, dt=0.001)


def test_the_fixtures_cover_every_chart(walk, run, grounded):
    assert walk.n_completed == 3 and walk.failure is None
    assert set(np.unique(walk.chart)) == {1, 2}
    assert set(np.unique(run.chart)) == {0, 1}
    assert run.failure == Outcome.MOVED_BACKWARDS.label
    assert grounded.steps[0].ok and set(np.unique(grounded.chart)) == {1, 2}


@pytest.mark.parametrize("name", ["walk", "run", "grounded"])
def test_energy_components_sum_to_the_constant_energy(name, request):
    tr = request.getfixturevalue(name)
    total = tr.total_energy
    np.testing.assert_allclose(total, P.energy, rtol=1e-9, atol=0.0)
    np.testing.assert_allclose(total, tr.energy, rtol=1e-12)
    # the components are what they say: none negative, elastic energy only on the ground
    for part in ("kinetic_energy", "potential_energy", "elastic_energy_front"):
        assert np.all(getattr(tr, part) >= 0.0)
    assert np.all(tr.elastic_energy_front[tr.chart == 0] == 0.0)
    assert np.all(tr.elastic_energy_back[tr.chart != 2] == 0.0)
    assert np.all(tr.potential_energy == pytest.approx(P.m * P.g * tr.y))


def _newton_residual(tr: Trajectory) -> tuple[np.ndarray, np.ndarray]:
    """m a - (F + m g) by central differences, on samples whose neighbours share the chart."""
    t, vx, vy = tr.t, tr.vx, tr.vy
    i = np.arange(1, t.size - 1)
    same = (tr.chart[i - 1] == tr.chart[i]) & (tr.chart[i + 1] == tr.chart[i])
    # chart switches and section crossings repeat or insert samples: skip uneven spacing
    h1, h2 = t[i] - t[i - 1], t[i + 1] - t[i]
    even = np.abs(h1 - h2) < 1e-9 * max(h1.max(), 1e-12)
    even &= h1 > 0
    i = i[same & even]
    ax = (vx[i + 1] - vx[i - 1]) / (t[i + 1] - t[i - 1])
    ay = (vy[i + 1] - vy[i - 1]) / (t[i + 1] - t[i - 1])
    return P.m * ax - tr.grf_x[i], P.m * ay - (tr.grf_y[i] - P.m * P.g)


@pytest.mark.parametrize("name", ["walk", "run", "grounded"])
def test_forces_satisfy_newtons_law_along_the_samples(name, request):
    tr = request.getfixturevalue(name)
    rx, ry = _newton_residual(tr)
    assert rx.size > 100
    weight = P.m * P.g
    # central differences at dt <= 1 ms: error O(dt^2 |da/dt|), far below 1e-4 body weights
    assert np.max(np.abs(rx)) < 1e-4 * weight
    assert np.max(np.abs(ry)) < 1e-4 * weight
    # and the law is not trivially satisfied: the forces are of the order of the weight
    assert np.max(np.abs(tr.grf_y)) > 0.5 * weight


def _integral(t: np.ndarray, f: np.ndarray) -> float:
    keep = np.concatenate([[True], np.diff(t) > 0])  # drop repeated switch samples
    return float(np.trapezoid(f[keep], t[keep]))


def test_vertical_impulse_of_a_periodic_walking_stride_is_the_weight_times_the_period(walk):
    stride = slice(walk.section_index[1], walk.section_index[3] + 1)  # two steps = one stride
    t = walk.t[stride]
    period = t[-1] - t[0]
    assert period == pytest.approx(2 * W_PERIOD, abs=2e-6)
    weight = P.m * P.g
    assert _integral(t, walk.grf_y[stride]) == pytest.approx(weight * period, rel=1e-5)
    # periodic: no net horizontal impulse either
    assert abs(_integral(t, walk.grf_x[stride])) < 1e-5 * weight * period


def test_forces_per_leg_follow_the_charts(walk, run):
    # flight: no force at all
    fl = run.chart == 0
    assert fl.any()
    for key in ("grf_front_x", "grf_front_y", "grf_back_x", "grf_back_y"):
        assert np.all(getattr(run, key)[fl] == 0.0)
    assert np.all(np.isnan(run.front_leg_length[fl]))
    # single stance: the back leg carries nothing; double stance: both legs push up
    single, double = walk.chart == 1, walk.chart == 2
    assert np.all(walk.grf_back_y[single] == 0.0)
    inner = double & (walk.back_leg_length < P.r0 - 1e-6) & (walk.front_leg_length < P.r0 - 1e-6)
    assert inner.sum() > 20
    assert np.all(walk.grf_back_y[inner] > 0.0) and np.all(walk.grf_front_y[inner] > 0.0)
    # the back leg pushes forward, the front leg brakes (feet behind / ahead of the body)
    assert np.all(walk.grf_back_x[inner] > 0.0) and np.all(walk.grf_front_x[inner] < 0.0)
    # magnitude is the spring law k (r0 - l) along the leg
    mag = np.hypot(walk.grf_front_x, walk.grf_front_y)
    np.testing.assert_allclose(mag[single], P.k * (P.r0 - walk.front_leg_length[single]))


def test_forces_in_body_weights(walk):
    newtons = walk.ground_reaction_forces()
    bw = walk.ground_reaction_forces(unit="body weights")
    assert set(newtons) == {"front_x", "front_y", "back_x", "back_y", "x", "y"}
    assert walk.body_weight == pytest.approx(P.m * P.g)
    for key in newtons:
        np.testing.assert_allclose(bw[key] * P.m * P.g, newtons[key])
    np.testing.assert_allclose(walk.ground_reaction_forces("bw")["y"], bw["y"])
    # walking's vertical force peaks between 1 and 2 body weights
    assert 1.0 < bw["y"].max() < 2.0
    with pytest.raises(ValueError, match="unit"):
        walk.ground_reaction_forces(unit="kN")


def test_step_index_of_every_sample(walk):
    assert walk.step.shape == walk.t.shape
    assert walk.step[0] == 0 and walk.step[-1] == 2
    assert np.all(np.diff(walk.step) >= 0)
    assert walk.step[walk.section_index[1] - 1] == 0 and walk.step[walk.section_index[1]] == 1


def test_trajectory_repr_is_one_short_line(walk, run):
    text = repr(walk)
    assert "\n" not in text and len(text) < 130
    assert text.startswith("Trajectory(W,W,W: 3 of 3 steps;")
    assert "E = 820 J" in text and "failed" not in text
    bad = repr(run)
    assert "step 4 failed (moved_backwards)" in bad and "3 of 4 steps" in bad


def test_step_result_repr_and_dict():
    r, vy, alpha = W_FIXED
    ok = slipgait.step("W", r, vy, alpha, P)
    text = repr(ok)
    assert "\n" not in text and len(text) < 130
    assert re.match(r"StepResult\(W success: r = 0\.9762\d m, vy = .* m/s, vx = 1\.1135", text)
    assert "T = 0.4192 s" in text
    fail = slipgait.step("R", r, vy, alpha, P)
    assert repr(fail) == f"StepResult(- failed: {fail.outcome_name})"
    assert fail.description == Outcome(fail.outcome).description
    assert ok.to_dict() == ok.as_dict()
    assert fail.as_dict()["r"] is None and fail.as_dict()["outcome"] == fail.outcome_name


def test_to_xarray_has_every_quantity_with_units(walk):
    ds = walk.to_xarray()
    assert tuple(ds.sizes) == ("time",) and ds.sizes["time"] == walk.t.size
    np.testing.assert_array_equal(ds["time"].values, walk.t)
    assert ds["time"].attrs["units"] == "s"
    for name in ("x", "vy", "grf_front_y", "grf_back_x", "elastic_energy_back", "total_energy"):
        np.testing.assert_array_equal(ds[name].values, getattr(walk, name))
    np.testing.assert_allclose(ds["grf_y_bw"].values, walk.grf_y / walk.body_weight)
    for name, var in ds.data_vars.items():
        assert var.attrs.get("units"), name
        assert 0 < len(var.attrs["long_name"]) <= 40, name
    assert ds["grf_y"].attrs["units"] == "N" and ds["kinetic_energy"].attrs["units"] == "J"
    assert ds.attrs["gaits"] == "W W W" and ds.attrs["completed_steps"] == 3
    np.testing.assert_array_equal(ds.attrs["section_index"], walk.section_index)
    assert list(ds["chart"].attrs["flag_values"]) == [0, 1, 2]
    frame = ds.to_dataframe()
    assert frame.shape[0] == walk.t.size and "grf_front_y_bw" in frame.columns


def _documented(cls) -> str:
    return cls.__doc__ or ""


@pytest.mark.parametrize("cls", [StepResult, Trajectory])
def test_every_attribute_is_documented_with_units(cls):
    doc = _documented(cls)
    attributes = doc.split("Attributes\n    ----------\n", 1)[1]
    entries = dict(
        re.findall(r"^    (\w[\w, ]*) :[^\n]*\n((?:        [^\n]*\n)+)", attributes, re.M)
    )
    names = {n.strip(): text for key, text in entries.items() for n in key.split(",")}
    unitless = {"ok", "outcome", "outcome_name", "gait", "steps", "chart", "gaits", "chart_names"}
    unitless |= {"section_index", "params"}
    for f in dataclasses.fields(cls):
        assert f.name in names, f"{cls.__name__}.{f.name} is not documented"
        if f.name not in unitless:
            assert re.search(r"\[[^\]]+\]", names[f.name]), f"{f.name} has no unit"
    # the derived quantities have docstrings with units too
    if cls is Trajectory:
        for name in ("grf_front_x", "grf_back_y", "kinetic_energy", "elastic_energy_back"):
            assert re.search(r"\[(N|J)\]", getattr(cls, name).__doc__), name


def test_trajectory_built_the_old_way_still_works(walk):
    # positional construction with the original eleven fields keeps working (default params)
    old = Trajectory(
        walk.t,
        walk.x,
        walk.y,
        walk.vx,
        walk.vy,
        walk.chart,
        walk.energy,
        walk.foot,
        walk.back_foot,
        walk.steps,
        walk.section_index,
    )
    np.testing.assert_allclose(old.grf_y, walk.grf_y)
    assert old.params == P and old.gaits == ()
    assert repr(old).startswith("Trajectory(?: 3 of 3 steps")


# --- sample_disk ---------------------------------------------------------------------------


@pytest.mark.parametrize("method", ["uniform", "sunflower"])
def test_sample_disk_points_lie_on_the_energy_disk(method):
    r, vy = sample_disk(P, 2000, seed=3, method=method)
    assert r.shape == vy.shape == (2000,)
    assert np.all(P.on_disk(r, vy))
    # they fill it: points reach close to the boundary in every direction
    rh, vh = P.to_hat(r, vy)
    rho = np.hypot(rh, vh) / P.L
    assert rho.max() > 0.98
    for angle in np.linspace(0, 2 * np.pi, 8, endpoint=False):
        assert np.max(np.cos(angle) * rh + np.sin(angle) * vh) > 0.95 * P.L


@pytest.mark.parametrize("method", ["uniform", "sunflower"])
def test_sample_disk_is_uniform_in_area_in_hat_coordinates(method):
    n = 20000
    r, vy = sample_disk(P, n, seed=11, method=method)
    rh, vh = P.to_hat(r, vy)
    rho2 = (rh**2 + vh**2) / P.L**2
    sigma = 0.5 / np.sqrt(n)  # binomial standard deviation of a fraction near 1/2
    # area fraction inside radius L sqrt(q) is q; uniform in the physical vy would fail:
    # vy = omega vy_hat stretches the disk, but the hat disk is what must be uniform
    for q in (0.1, 0.5, 0.9):
        assert np.mean(rho2 < q) == pytest.approx(q, abs=5 * sigma)
    assert np.mean(rh > 0) == pytest.approx(0.5, abs=5 * sigma)
    assert np.mean(vh > 0) == pytest.approx(0.5, abs=5 * sigma)


def test_sample_disk_seed_and_methods():
    a = sample_disk(P, 50, seed=7)
    b = sample_disk(P, 50, seed=7)
    c = sample_disk(P, 50, seed=8)
    np.testing.assert_array_equal(a[0], b[0])
    assert not np.array_equal(a[0], c[0])
    s1 = sample_disk(P, 50, method="sunflower", seed=1)
    s2 = sample_disk(P, 50, method="sunflower", seed=2)
    np.testing.assert_array_equal(s1[1], s2[1])  # deterministic
    rng = np.random.default_rng(0)
    assert sample_disk(P, 5, seed=rng)[0].shape == (5,)
    assert slipgait.sample_disk is sample_disk
    with pytest.raises(ValueError, match="method"):
        sample_disk(P, 5, method="grid")
    with pytest.raises(ValueError, match="positive integer"):
        sample_disk(P, 0)
    with pytest.raises(ValueError, match="positive integer"):
        sample_disk(P, 2.5)


def test_sample_disk_feeds_the_maps():
    r, vy = sample_disk(P, 16, seed=0)
    out = slipgait.step_arrays("W", r, vy, 70.0, P)
    assert not np.any(out["outcome"] == Outcome.INVALID_STATE)
