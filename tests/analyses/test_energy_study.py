"""Tests of the energy study: synthetic regions with known answers and a small real sweep."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr
from scipy.integrate import quad

import slipgait
from slipgait.analyses import energy_study, terms
from slipgait.analyses.regions import compute_regions
from slipgait.data.attrs import apply_cf_attrs
from slipgait.data.datasets import sweep_maps
from slipgait.data.paths import ENERGY_STUDY_FIGURES
from slipgait.mesh import disk_mesh
from slipgait.plots.energy_study import write_energy_figures
from slipgait.vocabulary import GAITS, TRANSITION_PAIRS

PAIRS = tuple(p.label for p in TRANSITION_PAIRS)


def _weights(mesh: xr.Dataset) -> np.ndarray:
    return terms.vertex_areas(mesh["r_hat"].values, mesh["vy_hat"].values, mesh["triangles"].values)


# ---------------------------------------------------------------------------------------------
# synthetic inputs


def _square_mesh() -> xr.Dataset:
    """Unit square, two triangles sharing the diagonal 0-2: weights 1/3, 1/6, 1/3, 1/6."""
    return xr.Dataset(
        {"triangles": (("triangle", "corner"), np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int32))},
        coords={
            "r_hat": ("point", np.array([0.0, 1.0, 1.0, 0.0])),
            "vy_hat": ("point", np.array([0.0, 0.0, 1.0, 1.0])),
        },
    )


def _regions(
    steps: dict[str, list[int]],
    viability: dict[str, list[float]],
    alpha_to_stable: dict[str, list[float]],
    transition: dict[str, list[float]],
    mesh: xr.Dataset,
    max_steps: int = 25,
) -> xr.Dataset:
    n = mesh.sizes["point"]
    nan_g = {g: [np.nan] * n for g in GAITS}
    return xr.Dataset(
        {
            "steps": (("gait", "point"), np.array([steps.get(g, [0] * n) for g in GAITS])),
            "viability": (
                ("gait", "point"),
                np.array([viability.get(g, nan_g[g]) for g in GAITS], dtype=float),
            ),
            "alpha_to_stable": (
                ("gait", "point"),
                np.array([alpha_to_stable.get(g, nan_g[g]) for g in GAITS], dtype=float),
            ),
            "transition_alpha": (
                ("pair", "point"),
                np.array([transition.get(p, [np.nan] * n) for p in PAIRS], dtype=float),
            ),
        },
        coords={
            "gait": ("gait", list(GAITS)),
            "pair": ("pair", list(PAIRS)),
            "r_hat": ("point", mesh["r_hat"].values),
            "vy_hat": ("point", mesh["vy_hat"].values),
        },
        attrs={"max_steps": np.int32(max_steps)},
    )


def test_vertex_areas_of_two_triangles():
    w = _weights(_square_mesh())
    np.testing.assert_allclose(w, [1 / 3, 1 / 6, 1 / 3, 1 / 6], rtol=0, atol=1e-15)


def test_vertex_areas_integrate_linear_fields_on_the_disk():
    p = slipgait.Params()
    mesh = disk_mesh(p, 400)
    w = _weights(mesh)
    # the meshed polygon is inscribed in the circle: its area is just below pi L^2
    n_b = int(mesh.attrs["n_boundary"])
    polygon = 0.5 * n_b * p.L**2 * math.sin(2.0 * math.pi / n_b)
    assert w.sum() == pytest.approx(polygon, rel=1e-12)
    # the lumped weights integrate a linear field exactly: x over a symmetric polygon is 0
    x = mesh["r_hat"].values
    assert abs(np.sum(w * x)) < 1e-12 * p.L * w.sum()


def test_vertex_areas_rejects_bad_triangles():
    mesh = _square_mesh()
    mesh["triangles"].values[0, 0] = 7
    with pytest.raises(ValueError, match="vertex index"):
        _weights(mesh)
    with pytest.raises(ValueError, match="vertex index"):
        energy_study.region_sizes(_regions({}, {}, {}, {}, mesh), mesh)


def test_region_sizes_of_known_regions():
    mesh = _square_mesh()
    nan = np.nan
    regions = _regions(
        steps={"R": [25, 0, 0, 0], "W": [1, 25, 3, 0], "GR": [0, 0, 0, 0]},
        viability={"R": [2.0, 1.9, nan, 5.0], "W": [nan, nan, nan, nan]},
        alpha_to_stable={"W": [70.0, nan, 71.0, nan]},
        transition={"W->R": [nan, 60.0, nan, 80.0], "GR->W": [61.0, nan, nan, nan]},
        mesh=mesh,
    )
    sizes = energy_study.region_sizes(regions, mesh)
    assert sizes["frac_finite_stable"] == pytest.approx({"R": 1 / 3, "W": 1 / 6, "GR": 0.0})
    assert sizes["frac_at_least_one_step"] == pytest.approx({"R": 1 / 3, "W": 5 / 6, "GR": 0.0})
    # V(2 degree) includes the threshold (2.0) and excludes 1.9 and NaN
    assert sizes["frac_viable_2deg"] == pytest.approx({"R": 1 / 3 + 1 / 6, "W": 0.0, "GR": 0.0})
    assert sizes["frac_one_step_to_stable"] == pytest.approx({"R": 0.0, "W": 2 / 3, "GR": 0.0})
    # area-weighted mean over the vertices with at least one step
    assert sizes["mean_steps"]["R"] == pytest.approx(25.0)
    assert sizes["mean_steps"]["W"] == pytest.approx((1 / 3 * 1 + 1 / 6 * 25 + 1 / 3 * 3) / (5 / 6))
    assert math.isnan(sizes["mean_steps"]["GR"])
    assert sizes["frac_transition"] == pytest.approx(
        {"R->GR": 0.0, "GR->W": 1 / 3, "W->GR": 0.0, "W->R": 1 / 3}
    )
    assert sizes["n_transition_points"] == {"R->GR": 0, "GR->W": 1, "W->GR": 0, "W->R": 2}


def test_region_sizes_cap_argument_overrides_the_attribute():
    mesh = _square_mesh()
    regions = _regions({"W": [3, 2, 3, 0]}, {}, {}, {}, mesh, max_steps=25)
    assert energy_study.region_sizes(regions, mesh)["frac_finite_stable"]["W"] == 0.0
    sizes = energy_study.region_sizes(regions, mesh, max_steps=3)
    assert sizes["frac_finite_stable"]["W"] == pytest.approx(2 / 3)


def test_region_sizes_of_half_the_disk():
    p = slipgait.Params()
    mesh = disk_mesh(p, 2000)
    left = (mesh["r_hat"].values < 0.0).astype(int) * 25
    regions = _regions({"W": left}, {}, {}, {}, mesh)
    frac = energy_study.region_sizes(regions, mesh)["frac_finite_stable"]["W"]
    # the indicator's interpolant is exact except in the triangles across the diameter
    assert frac == pytest.approx(0.5, abs=0.02)


def test_region_sizes_rejects_mismatched_inputs():
    mesh = _square_mesh()
    regions = _regions({}, {}, {}, {}, mesh).drop_vars("transition_alpha")
    with pytest.raises(ValueError, match="transition_alpha"):
        energy_study.region_sizes(regions, mesh)
    regions = _regions({}, {}, {}, {}, mesh).assign_coords(r_hat=("point", [0.0, 1, 1, 0.5]))
    with pytest.raises(ValueError, match="r_hat"):
        energy_study.region_sizes(regions, mesh)
    regions = _regions({}, {}, {}, {}, mesh).drop_attrs()
    with pytest.raises(ValueError, match="max_steps"):
        energy_study.region_sizes(regions, mesh)


@pytest.mark.parametrize("d_over_l", [-1.5, -1.0, -0.6, 0.0, 0.3, 0.607, 1.0, 2.0])
def test_disk_fraction_below_matches_quadrature(d_over_l):
    L = 0.0862
    d = d_over_l * L
    upper = min(max(d, -L), L)
    area, _ = quad(lambda x: 2.0 * math.sqrt(max(L * L - x * x, 0.0)), -L, upper)
    expected = area / (math.pi * L * L)
    assert terms.disk_fraction_below(L, d) == pytest.approx(expected, abs=1e-10)


def test_disk_fraction_below_rejects_bad_radius():
    with pytest.raises(ValueError, match="radius"):
        terms.disk_fraction_below(0.0, 0.1)


def test_flagged_intervals_and_angle_range():
    alphas = np.array([55.0, 60.0, 65.0, 70.0, 75.0, 80.0])
    runs = energy_study.flagged_intervals(alphas, [1, 1, 0, 1, 0, 1])
    assert runs == [(55.0, 60.0), (70.0, 70.0), (80.0, 80.0)]
    # isolated angles have no length, as the regions' viability windows
    assert energy_study.angle_range(runs) == (55.0, 80.0, 5.0)
    whole = energy_study.flagged_intervals(alphas, np.ones(6, bool))
    assert energy_study.angle_range(whole) == (55.0, 80.0, 25.0)
    assert energy_study.flagged_intervals(alphas, np.zeros(6, bool)) == []
    assert all(math.isnan(v) for v in energy_study.angle_range([]))
    assert energy_study.angle_range([(62.5, 63.0), (70.0, 71.25)]) == (62.5, 71.25, 1.75)
    with pytest.raises(ValueError, match="shape"):
        energy_study.flagged_intervals(alphas, [1, 0])
    with pytest.raises(ValueError, match="increasing"):
        energy_study.flagged_intervals(alphas[::-1], np.ones(6, bool))
    with pytest.raises(ValueError, match="lo <= hi"):
        energy_study.angle_range([(70.0, 60.0)])


def test_self_stable_angles_any_branch_counts():
    alphas = np.array([60.0, 65.0, 70.0, 75.0])
    stable = np.zeros((3, 4, 2))  # gait, alpha, branch
    stable[1, 1, 0] = 1  # W stable at 65 on branch 0
    stable[1, 3, 1] = 1  # W stable at 75 on branch 1
    stable[0, 2, :] = np.nan  # R: no fixed point found at 70
    stable[2, 0, 1] = 1  # GR stable at 60
    fp = xr.Dataset(
        {"stable": (("gait", "alpha", "branch"), stable)},
        coords={"gait": ("gait", ["R", "W", "GR"]), "alpha": ("alpha", alphas)},
    )
    got_alphas, flags = energy_study.self_stable_angles(fp)
    np.testing.assert_array_equal(got_alphas, alphas)
    np.testing.assert_array_equal(
        flags, [[False] * 4, [False, True, False, True], [True, False, False, False]]
    )
    # a dataset with the gaits in another order gives the same result
    _, flags2 = energy_study.self_stable_angles(fp.isel(gait=[2, 0, 1]))
    np.testing.assert_array_equal(flags2, flags)
    with pytest.raises(ValueError, match="stable"):
        energy_study.self_stable_angles(fp.drop_vars("stable"))
    # without refined ranges in the attributes, the runs of grid angles
    assert energy_study.self_stable_ranges(fp) == {
        "R": [],
        "W": [(65.0, 65.0), (75.0, 75.0)],
        "GR": [(60.0, 60.0)],
    }


def test_self_stable_ranges_prefer_the_refined_attributes():
    fp = xr.Dataset(
        {"stable": (("gait", "alpha"), np.zeros((3, 2), np.int8))},
        coords={"gait": ("gait", list(GAITS)), "alpha": ("alpha", [60.0, 70.0])},
        attrs={
            "self_stable_ranges_R": "[]",
            "self_stable_ranges_W": "[[66.25, 71.5], [80.0, 80.5]]",
            "self_stable_ranges_GR": "[[58.0, 59.0]]",
        },
    )
    ranges = energy_study.self_stable_ranges(fp)
    assert ranges == {"R": [], "W": [(66.25, 71.5), (80.0, 80.5)], "GR": [(58.0, 59.0)]}
    fp.attrs["self_stable_ranges_W"] = "66.25 to 71.5"
    with pytest.raises(ValueError, match="self_stable_ranges_W"):
        energy_study.self_stable_ranges(fp)


# ---------------------------------------------------------------------------------------------
# summaries and the study, synthetic


def _synthetic_summary(energy: float, w_steps: list[int], w_r_transition: bool, fixed=None):
    """Summary on the square mesh; no vertex reaches the cap, so nothing is simulated."""
    p = slipgait.Params(energy=energy)
    tol = slipgait.Tolerances()
    mesh = _square_mesh()
    mesh.attrs["energy"] = energy
    nan = np.nan
    regions = _regions(
        {"W": w_steps},
        {},
        {},
        {"W->R": [60.0, nan, nan, nan] if w_r_transition else [nan] * 4},
        mesh,
        max_steps=25,
    )
    maps = xr.Dataset(
        coords={
            "alpha": ("alpha", np.array([60.0, 70.0])),
            "r": ("point", np.array([0.95, 0.97, 0.99, 0.96])),
            "vy": ("point", np.zeros(4)),
        }
    )
    return energy_study.summarize_energy(regions, mesh, maps, p, tol, fixed_points=fixed)


def test_summary_without_plateau_or_fixed_points():
    s = _synthetic_summary(820.0, [3, 0, 1, 0], True)
    assert float(s["energy"]) == 820.0
    assert int(s["has_fixed_points"]) == 0
    assert s["plateau"].dims == ("gait", "alpha") and not s["plateau"].values.any()
    assert np.isnan(s["plateau_alpha_min"].values).all()
    assert np.isnan(s["self_stable_alpha_width"].values).all()
    assert float(s["frac_at_least_one_step"].sel(gait="W")) == pytest.approx(2 / 3)
    assert int(s["n_transition_points"].sel(pair="W->R")) == 1
    p = slipgait.Params(energy=820.0)
    assert float(s["L"]) == pytest.approx(p.L)
    assert float(s["frac_stance_domain"]) == pytest.approx(
        terms.disk_fraction_below(p.L, p.m * p.g / p.k)
    )
    # bare: every variable is registered, so the data layer can describe it when it writes
    assert "units" not in s["frac_finite_stable"].attrs and "param_energy" not in s.attrs
    assert apply_cf_attrs(s)["frac_finite_stable"].attrs["units"] == "1"
    assert int(s.attrs["max_steps"]) == 25 and s.attrs["viability_threshold"] == 2.0


def test_summary_rejects_inputs_of_another_energy():
    p = slipgait.Params(energy=820.0)
    mesh = _square_mesh()
    mesh.attrs["energy"] = 840.0
    regions = _regions({}, {}, {}, {}, mesh)
    maps = xr.Dataset(
        coords={
            "alpha": ("alpha", [60.0]),
            "r": ("point", np.ones(4) * 0.95),
            "vy": ("point", np.zeros(4)),
        }
    )
    with pytest.raises(ValueError, match="mesh is at E = 840"):
        energy_study.summarize_energy(regions, mesh, maps, p, slipgait.Tolerances())


def test_summary_takes_stable_angles_from_fixed_points():
    fp = xr.Dataset(
        {"stable": (("gait", "alpha"), np.array([[0, 0, 0], [0, 1, 1], [0, 0, 0]], np.int8))},
        coords={"gait": ("gait", list(GAITS)), "alpha": ("alpha", [66.0, 68.0, 70.0])},
    )
    s = _synthetic_summary(820.0, [0, 0, 0, 0], False, fixed=fp)
    assert int(s["has_fixed_points"]) == 1
    assert float(s["self_stable_alpha_min"].sel(gait="W")) == 68.0
    assert float(s["self_stable_alpha_max"].sel(gait="W")) == 70.0
    assert float(s["self_stable_alpha_width"].sel(gait="W")) == 2.0
    assert np.isnan(float(s["self_stable_alpha_min"].sel(gait="R")))
    # the refined intervals of the attributes win over the grid
    fp.attrs.update(
        self_stable_ranges_R="[[85.0, 86.0]]",
        self_stable_ranges_W="[[67.2, 69.0], [69.5, 70.4]]",
        self_stable_ranges_GR="[]",
    )
    s = _synthetic_summary(820.0, [0, 0, 0, 0], False, fixed=fp)
    np.testing.assert_allclose(
        s["self_stable_alpha_min"].values, [85.0, 67.2, np.nan], rtol=0, atol=1e-12
    )
    np.testing.assert_allclose(
        s["self_stable_alpha_width"].values, [1.0, 2.7, np.nan], rtol=0, atol=1e-12
    )


def test_collect_sorts_energies_and_checks_the_analysis_settings():
    a = _synthetic_summary(840.0, [24, 0, 0, 0], False)
    b = _synthetic_summary(800.0, [0, 0, 0, 0], True)
    study = energy_study.collect_energy_study([a, b])
    np.testing.assert_array_equal(study["energy"].values, [800.0, 840.0])
    assert study["frac_finite_stable"].dims == ("energy", "gait")
    assert study["plateau"].dims == ("energy", "gait", "alpha")
    np.testing.assert_allclose(study["frac_at_least_one_step"].sel(gait="W").values, [0.0, 1 / 3])
    np.testing.assert_array_equal(study["n_transition_points"].sel(pair="W->R").values, [1, 0])
    assert int(study.attrs["max_steps"]) == 25 and int(study.attrs["n_point"]) == 4
    with pytest.raises(ValueError, match="more than once"):
        energy_study.collect_energy_study([a, a])
    with pytest.raises(ValueError, match="no energy summaries"):
        energy_study.collect_energy_study([])
    other = a.copy()
    other.attrs = {**a.attrs, "max_steps": np.int32(10)}
    with pytest.raises(ValueError, match="max_steps"):
        energy_study.collect_energy_study([b, other])
    shifted = a.assign_coords(alpha=a["alpha"].values + 1.0)
    with pytest.raises(ValueError, match="alpha"):
        energy_study.collect_energy_study([b, shifted])


def test_collect_study_over_two_axes_fills_the_grid():
    # four sets of a 2 x 2 grid (energy, k), given out of order; the energy is an axis
    summaries = {
        (800.0, 12000.0): _synthetic_summary(800.0, [24, 0, 0, 0], False),
        (840.0, 12000.0): _synthetic_summary(840.0, [0, 0, 0, 0], True),
        (800.0, 15000.0): _synthetic_summary(800.0, [3, 3, 0, 0], False),
        (840.0, 15000.0): _synthetic_summary(840.0, [1, 1, 1, 1], True),
    }
    points = list(summaries)[::-1]
    study = energy_study.collect_study([summaries[p] for p in points], ("energy", "k"), points)
    assert study["frac_at_least_one_step"].dims == ("energy", "k", "gait")
    assert study["plateau"].dims == ("energy", "k", "gait", "alpha")
    np.testing.assert_array_equal(study["energy"].values, [800.0, 840.0])
    np.testing.assert_array_equal(study["k"].values, [12000.0, 15000.0])
    for (e, k), summary in summaries.items():
        got = study.sel(energy=e, k=k)
        for name in ("frac_at_least_one_step", "n_transition_points", "plateau"):
            np.testing.assert_array_equal(got[name].values, summary[name].values, err_msg=name)
    assert "parameter study" in study.attrs["title"] and int(study.attrs["max_steps"]) == 25
    # a study over k alone: the summaries' energy is held, not a coordinate
    ks = [(12000.0,), (15000.0,)]
    one = energy_study.collect_study(
        [summaries[(800.0, 12000.0)], summaries[(800.0, 15000.0)]], ["k"], ks
    )
    assert energy_study.study_axes(one) == ("k",) and "energy" not in one.coords
    # vertex weights 1/3, 1/6, 1/3, 1/6 of the square mesh
    np.testing.assert_allclose(one["frac_at_least_one_step"].sel(gait="W").values, [1 / 3, 1 / 2])
    with pytest.raises(ValueError, match="do not fill the grid.*energy = 840, k = 15000"):
        energy_study.collect_study([summaries[p] for p in points[1:]], ("energy", "k"), points[1:])
    with pytest.raises(ValueError, match="more than once"):
        energy_study.collect_study([summaries[(800.0, 12000.0)]] * 2, ["k"], [ks[0]] * 2)
    with pytest.raises(ValueError, match="one or two distinct axes"):
        energy_study.collect_study([summaries[(800.0, 12000.0)]], ("k", "k"), [(1.0, 1.0)])
    with pytest.raises(ValueError, match="summary at energy = 800"):
        energy_study.collect_study([summaries[(800.0, 12000.0)]], ["energy"], [(820.0,)])


def _study(**variables) -> xr.Dataset:
    energies = [780.0, 800.0, 820.0]
    n = len(energies)
    data = {
        "frac_finite_stable": (("energy", "gait"), np.zeros((n, 3))),
        "frac_viable_2deg": (("energy", "gait"), np.zeros((n, 3))),
        "self_stable_alpha_min": (("energy", "gait"), np.full((n, 3), np.nan)),
        "has_fixed_points": ("energy", np.zeros(n, np.int8)),
        "n_transition_points": (("energy", "pair"), np.zeros((n, 4), np.int32)),
    }
    for name, values in variables.items():
        data[name] = (data[name][0], np.asarray(values))
    return xr.Dataset(
        data,
        coords={"energy": energies, "gait": list(GAITS), "pair": list(PAIRS)},
    )


def test_coexistence_summary_of_known_study():
    study = _study(
        # gaits R, W, GR per energy
        frac_finite_stable=[[0.0, 0.2, 0.0], [0.1, 0.3, 0.0], [0.2, 0.0, 0.1]],
        frac_viable_2deg=[[0.0, 0.5, 0.1], [0.3, 0.4, 0.1], [0.5, 0.2, 0.0]],
        self_stable_alpha_min=[[70.0, 68.0, np.nan], [71.0, 69.0, 60.0], [72.0, np.nan, 61.0]],
        has_fixed_points=[0, 1, 1],
        # pairs R->GR, GR->W, W->GR, W->R per energy
        n_transition_points=[[0, 3, 0, 5], [2, 1, 0, 0], [4, 0, 0, 1]],
    )
    out = energy_study.coexistence_summary(study)
    assert out["axes"] == ("energy",)
    assert out["points"] == [780.0, 800.0, 820.0]
    assert out["plateau"] == {"R": [800.0, 820.0], "W": [780.0, 800.0], "GR": [820.0]}
    assert out["coexist_plateau"] == [800.0]
    assert out["viable"] == {"R": [800.0, 820.0], "W": [780.0, 800.0, 820.0], "GR": [780.0, 800.0]}
    assert out["coexist_viable"] == [800.0, 820.0]
    # 780 J has numbers but no fixed-points dataset: they do not count
    assert out["fixed_points_at"] == [800.0, 820.0]
    assert out["self_stable"] == {"R": [800.0, 820.0], "W": [800.0], "GR": [800.0, 820.0]}
    assert out["coexist_self_stable"] == [800.0]
    assert out["walk_to_run"] == [780.0, 820.0]
    assert out["run_to_walk"] == [800.0]
    assert out["transition"]["GR->W"] == [780.0, 800.0]


def test_coexistence_summary_of_a_two_axis_study():
    # the study above, its three energies laid out as (energy, k) = (800, 12e3), (800, 15e3),
    # (820, 12e3); and a fourth set (820, 15e3) where nothing holds
    flat = _study(
        frac_finite_stable=[[0.0, 0.2, 0.0], [0.1, 0.3, 0.0], [0.2, 0.0, 0.1]],
        has_fixed_points=[0, 1, 1],
        self_stable_alpha_min=[[70.0, 68.0, np.nan], [71.0, 69.0, 60.0], [72.0, np.nan, 61.0]],
        n_transition_points=[[0, 3, 0, 5], [2, 1, 0, 0], [4, 0, 0, 1]],
    )
    grid = {}
    for name, var in flat.data_vars.items():
        rows = np.concatenate([var.values, np.zeros_like(var.values[:1])])
        if name == "self_stable_alpha_min":
            rows[-1] = np.nan
        grid[name] = (("energy", "k", *var.dims[1:]), rows.reshape(2, 2, *var.shape[1:]))
    study = xr.Dataset(
        grid,
        coords={
            "energy": [800.0, 820.0],
            "k": [12000.0, 15000.0],
            "gait": list(GAITS),
            "pair": list(PAIRS),
        },
    )
    assert energy_study.study_axes(study) == ("energy", "k")
    out = energy_study.coexistence_summary(study)
    a, b, c, d = (800.0, 12000.0), (800.0, 15000.0), (820.0, 12000.0), (820.0, 15000.0)
    assert out["axes"] == ("energy", "k") and out["points"] == [a, b, c, d]
    assert out["plateau"] == {"R": [b, c], "W": [a, b], "GR": [c]}
    assert out["coexist_plateau"] == [b]
    assert out["fixed_points_at"] == [b, c]
    assert out["coexist_self_stable"] == [b]
    assert out["walk_to_run"] == [a, c] and out["run_to_walk"] == [b]


def test_coexistence_summary_needs_the_variables():
    with pytest.raises(ValueError, match="n_transition_points"):
        energy_study.coexistence_summary(_study().drop_vars("n_transition_points"))


# ---------------------------------------------------------------------------------------------
# a small real sweep


@pytest.fixture(scope="module")
def real_energy():
    p = slipgait.Params(energy=820.0)
    tol = slipgait.Tolerances()
    mesh = disk_mesh(p, 150)
    maps = sweep_maps(mesh, np.linspace(58.0, 88.0, 11), p, tol, threads=1)
    regions = compute_regions(maps, mesh, p, tol, max_steps=4, threads=1)
    return p, tol, mesh, maps, regions


def test_plateau_angles_equal_brute_force(real_energy):
    p, tol, mesh, maps, regions = real_energy
    flags = energy_study.plateau_angles(regions, maps, p, tol, first_batch=1)
    alphas = maps["alpha"].values
    r, vy = mesh["r"].values, mesh["vy"].values
    for g, gait in enumerate(GAITS):
        counts = slipgait.constant_alpha_steps(gait, r, vy, alphas, 4, p, tol)
        np.testing.assert_array_equal(flags[g], (counts >= 4).any(axis=1), err_msg=gait)
        # a gait has plateau angles iff it has plateau vertices
        assert flags[g].any() == bool((regions["steps"].sel(gait=gait) >= 4).any())
    assert flags.any(), "the check needs at least one gait with a plateau"


def test_real_summary_and_study(real_energy, tmp_path):
    p, tol, mesh, maps, regions = real_energy
    s = energy_study.summarize_energy(regions, mesh, maps, p, tol, threads=1)
    steps = regions["steps"].transpose("gait", "point").values
    w = _weights(mesh)
    for g, gait in enumerate(GAITS):
        expected = w[steps[g] >= 4].sum() / w.sum()
        assert float(s["frac_finite_stable"].sel(gait=gait)) == pytest.approx(expected)
        on = s["plateau"].sel(gait=gait).values == 1
        if on.any():
            assert float(s["plateau_alpha_min"].sel(gait=gait)) == maps["alpha"].values[on][0]
    study = energy_study.collect_energy_study([s])
    assert study.sizes["energy"] == 1
    written = write_energy_figures(apply_cf_attrs(study), tmp_path / "figures")
    assert [f.name for f in written] == list(ENERGY_STUDY_FIGURES)
    assert all(f.stat().st_size > 10_000 for f in written)
