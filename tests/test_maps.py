"""Public map API: consistency between step, step_arrays, sweep, iterate and trajectory."""

import numpy as np
import pytest

import slipgait
import slipgait.memory
from slipgait import OUTCOME_NAMES, Params
from slipgait.maps import MemoryRequestError, available_memory_bytes, estimate_sweep_bytes

P = Params()


@pytest.fixture(scope="module")
def grid():
    rng = np.random.default_rng(3)
    rho = P.L * np.sqrt(rng.uniform(0, 1, 300))
    phi = rng.uniform(0, 2 * np.pi, 300)
    r, vy = P.from_hat(rho * np.cos(phi), rho * np.sin(phi))
    alphas = np.linspace(55, 90, 15)
    return r, vy, alphas, slipgait.sweep(r, vy, alphas, P)


@pytest.mark.parametrize("gait", ["R", "W", "GR"])
def test_sweep_equals_elementwise_maps(grid, gait):
    # sweep shares the first stance across angles; step_arrays integrates each map alone
    r, vy, alphas, maps = grid
    view = slipgait.gait_view(maps, gait)
    pi, ai = np.meshgrid(np.arange(r.size), np.arange(alphas.size))
    single = slipgait.step_arrays(gait, r[pi], vy[pi], alphas[ai], P)
    np.testing.assert_array_equal(single["outcome"], view["outcome"])
    np.testing.assert_allclose(single["r"], view["r"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(single["vy"], view["vy"], rtol=0, atol=1e-12)
    assert (view["outcome"] == 0).any(), f"no successful {gait} step on the test grid"


def test_step_agrees_with_step_arrays(grid):
    r, vy, alphas, maps = grid
    view = slipgait.gait_view(maps, "W")
    i, j = np.argwhere(view["outcome"] == 0)[0]
    res = slipgait.step("W", r[j], vy[j], alphas[i], P)
    assert res.ok and res.gait == "W" and res.outcome_name == "success"
    assert res.r == pytest.approx(view["r"][i, j], abs=1e-12)
    assert res.vx == pytest.approx(float(P.vx_on_section(res.r, res.vy)), abs=1e-8)
    assert res.energy_error < 1e-9 * P.energy


def test_gait_view_turns_other_label_into_wrong_gait(grid):
    _, _, _, maps = grid
    w, gr = slipgait.gait_view(maps, "W"), slipgait.gait_view(maps, "GR")
    success_d = maps["D_outcome"] == 0
    assert np.array_equal((w["outcome"] == 0) | (gr["outcome"] == 0), success_d)
    assert not ((w["outcome"] == 0) & (gr["outcome"] == 0)).any()
    assert np.isnan(w["r"][gr["outcome"] == 0]).all()


@pytest.mark.parametrize("gait", ["R", "W", "GR"])
def test_gait_view_of_some_keys_needs_only_them(grid, gait):
    _, _, _, maps = grid
    full = slipgait.gait_view(maps, gait)
    prefix = "R" if gait == "R" else "D"
    # only the keys asked for (with the label and outcome of the double-support map)
    source = {f"{prefix}_{k}": maps[f"{prefix}_{k}"] for k in ("r", "outcome")}
    if prefix == "D":
        source["D_gait"] = maps["D_gait"]
    part = slipgait.gait_view(source, gait, keys=("r",))
    assert list(part) == ["r"]
    np.testing.assert_array_equal(part["r"], full["r"])
    with pytest.raises(ValueError, match="unknown step quantities \\['speed'\\]"):
        slipgait.gait_view(maps, gait, keys=("r", "speed"))


def test_wrong_gait_reports_what_happened():
    res = slipgait.step("GR", 0.98, 0.2, 68.0, P)
    assert not res.ok and res.outcome_name == "wrong_gait" and res.gait == "W"
    d = res.as_dict()
    assert d["ok"] is False and d["r"] is None and d["gait"] == "W"


def test_outside_stance_domain_is_its_own_outcome():
    r = P.r0 + 0.01  # on the disk (r_hat < L) but the spring would be in tension
    assert P.on_disk(r, 0.0)
    res = slipgait.step("R", r, 0.0, 70.0, P)
    assert res.outcome_name == "outside_stance_domain"


def test_invalid_points_in_arrays_are_flagged_not_raised():
    out = slipgait.step_arrays("R", [2.0, np.nan], [0.0, 0.0], [70.0, 70.0], P)
    assert [OUTCOME_NAMES[c] for c in out["outcome"]] == ["invalid_state", "invalid_state"]


def test_api_rejects_bad_input():
    with pytest.raises(ValueError, match="unknown gait"):
        slipgait.step("X", 0.95, 0.0, 70, P)
    with pytest.raises(ValueError, match="alpha"):
        slipgait.sweep([0.95], [0.0], [95.0], P)
    with pytest.raises(ValueError, match="same length"):
        slipgait.sweep([0.95, 0.96], [0.0], [70.0], P)
    with pytest.raises(ValueError, match="family"):
        slipgait.sweep([0.95], [0.0], [70.0], P, families=("Q",))


def test_iterate_and_trajectory_follow_the_same_steps():
    alphas = [68.0, 68.0, 70.0]
    steps = slipgait.iterate("W", 0.98, 0.2, alphas, P)
    assert [s.ok for s in steps] == [True, True, True]
    tr = slipgait.trajectory(0.98, 0.2, alphas, "W", P, dt=0.005)
    assert [s.r for s in tr.steps] == [s.r for s in steps]
    assert np.all(np.diff(tr.t) >= 0)
    # at every crossing of S the body is straight above the stance foot
    idx = tr.section_index
    np.testing.assert_allclose(tr.x[idx], tr.foot[idx], atol=1e-12)
    np.testing.assert_allclose(tr.t[idx[1:]], np.cumsum([s.step_time for s in steps]), atol=1e-12)
    assert set(np.unique(tr.chart)) == {1, 2}
    assert np.max(np.abs(tr.energy - P.energy)) < 1e-9 * P.energy


def test_constant_alpha_steps_matches_iterate():
    steps = slipgait.constant_alpha_steps("W", [0.98], [0.2], [68.0, 75.0], 6, P)
    for k, a in enumerate([68.0, 75.0]):
        run = slipgait.iterate("W", 0.98, 0.2, [a] * 6, P)
        assert steps[k, 0] == sum(s.ok for s in run)


def test_constant_alpha_chains_are_the_grid_count_pair_by_pair():
    r, vy, alphas = [0.98, 0.97, 0.99], [0.2, -0.1, 0.0], [62.0, 68.0, 75.0]
    grid = slipgait.constant_alpha_steps("W", r, vy, alphas, 5, P)
    a_idx, p_idx = np.meshgrid(range(3), range(3), indexing="ij")
    chains = slipgait.constant_alpha_chains(
        "W",
        np.take(r, p_idx.ravel()),
        np.take(vy, p_idx.ravel()),
        np.take(alphas, a_idx.ravel()),
        5,
        P,
    )
    np.testing.assert_array_equal(chains, grid.ravel())
    assert slipgait.constant_alpha_chains("W", r, vy, alphas, 0, P).tolist() == [0, 0, 0]
    with pytest.raises(ValueError, match="one value per chain"):
        slipgait.constant_alpha_chains("W", r, vy, alphas[:2], 5, P)


@pytest.mark.parametrize("chunk", [-1, 0, 1.5, True, "8", None])
def test_sweep_refuses_bad_chunk_sizes(chunk):
    # chunk_points=-1 skipped the kernels and returned uninitialised memory
    with pytest.raises(ValueError, match="chunk_points must be an integer >= 1"):
        slipgait.sweep([0.97], [0.0], [70.0], P, chunk_points=chunk)


def test_sweep_chunk_size_does_not_change_results(grid):
    r, vy, alphas, maps = grid
    small = slipgait.sweep(r[:20], vy[:20], alphas, P, chunk_points=np.int64(3))
    for key, value in small.items():
        np.testing.assert_array_equal(value, maps[key][:, :20], err_msg=key)


def test_sweep_and_step_arrays_refuse_more_than_the_machine(monkeypatch):
    need = estimate_sweep_bytes(100, 5)
    assert need == 2 * 5 * 100 * (7 * 8 + 8 + 2)
    monkeypatch.setattr(slipgait.memory, "available_memory_bytes", lambda: need // 2)
    monkeypatch.setattr(slipgait.memory, "SMALL_REQUEST", 0)
    r, vy = np.full(100, 0.97), np.zeros(100)
    with pytest.raises(MemoryRequestError, match=r"100 points x 5 angles needs ~.*GiB available"):
        slipgait.sweep(r, vy, np.linspace(60, 70, 5), P)
    with pytest.raises(MemoryRequestError, match=r"step_arrays of 5000 elements needs ~"):
        slipgait.step_arrays("W", r, vy, np.linspace(60, 70, 50)[:, None], P)
    # a smaller request still runs
    assert slipgait.sweep(r[:10], vy[:10], [70.0], P)["R_outcome"].shape == (1, 10)


def test_available_memory_is_positive():
    assert available_memory_bytes() > 2**20
