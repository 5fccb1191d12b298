"""Maps datasets: angle grid and chunks, CF attributes, provenance, merging."""

import numpy as np
import pytest
import xarray as xr

from slipgait import OUTCOME_NAMES, Params, Tolerances
from slipgait.analyses.terms import STABLE_VY_TOL, VIABILITY_THRESHOLD
from slipgait.data import maps_by_gait, open_maps
from slipgait.data.attrs import (
    DATASET_VARIABLES,
    GAIT_DIM,
    PAIR_DIM,
    VARIABLE_ATTRS,
    apply_cf_attrs,
    cf_attrs,
)
from slipgait.data.datasets import (
    alpha_grid,
    chunk_alphas,
    chunk_bounds,
    maps_dataset,
    merge_maps,
    read_chunks,
    sweep_maps,
)
from slipgait.data.io import open_dataset, write_netcdf
from slipgait.data.provenance import params_from_attrs, tolerances_from_attrs, with_provenance
from slipgait.mesh import disk_mesh
from slipgait.vocabulary import GAITS, TRANSITION_PAIRS, Family, Gait, Outcome, is_success

P = Params()
TOL = Tolerances()
ALPHAS = alpha_grid(55.0, 90.0, 8)


@pytest.fixture(scope="module")
def mesh():
    return disk_mesh(P, 200)


@pytest.fixture(scope="module")
def maps(mesh):
    return sweep_maps(mesh, ALPHAS, P, TOL, threads=1)


# --- angle grid and chunks -------------------------------------------------------------


def test_alpha_grid():
    np.testing.assert_array_equal(alpha_grid(55.0, 90.0, 400), np.linspace(55.0, 90.0, 400))
    np.testing.assert_array_equal(alpha_grid(70.0, 70.0, 1), [70.0])


@pytest.mark.parametrize(
    "args, match",
    [
        ((0.0, 90.0, 5), "alpha_min"),
        ((55.0, 91.0, 5), "alpha_max"),
        ((80.0, 60.0, 5), "exceed"),
        ((60.0, 60.0, 3), "exceed"),
        ((55.0, 90.0, 0), "count"),
        ((55.0, 90.0, 2.5), "count"),
    ],
)
def test_alpha_grid_rejects(args, match):
    with pytest.raises(ValueError, match=match):
        alpha_grid(*args)


@pytest.mark.parametrize("count, n", [(1, 1), (7, 3), (100, 8), (400, 40), (5, 5)])
def test_chunks_cover_grid_once(count, n):
    bounds = chunk_bounds(count, n)
    assert len(bounds) == n
    assert bounds[0][0] == 0 and bounds[-1][1] == count
    assert all(a[1] == b[0] for a, b in zip(bounds[:-1], bounds[1:], strict=True))
    sizes = [b - a for a, b in bounds]
    assert min(sizes) >= 1 and max(sizes) - min(sizes) <= 1
    pieces = [chunk_alphas(55.0, 90.0, count, i, n) for i in range(n)]
    # interleaved: every n-th angle, the sizes of chunk_bounds, the grid once bit for bit
    grid = alpha_grid(55.0, 90.0, count)
    assert sorted(p.size for p in pieces) == sorted(sizes)
    for i, piece in enumerate(pieces):
        np.testing.assert_array_equal(piece, grid[i::n])
    np.testing.assert_array_equal(np.sort(np.concatenate(pieces)), grid)


def test_chunk_rejects():
    with pytest.raises(ValueError, match="chunks"):
        chunk_bounds(5, 6)
    with pytest.raises(ValueError, match="chunk index"):
        chunk_alphas(55.0, 90.0, 5, 5, 5)


# --- maps dataset ------------------------------------------------------------------------


def test_maps_dataset_layout(maps, mesh):
    assert dict(maps.sizes) == {"alpha": ALPHAS.size, "point": mesh.sizes["point"]}
    np.testing.assert_array_equal(maps["alpha"].values, ALPHAS)
    for name in ("r", "vy", "r_hat", "vy_hat"):
        np.testing.assert_array_equal(maps[name].values, mesh[name].values)
        assert maps[name].dims == ("point",)
    expected = {
        "R_r",
        "R_vy",
        "R_outcome",
        "R_step_time",
        "R_step_length",
        "R_energy_error",
        "D_r",
        "D_vy",
        "D_outcome",
        "D_gait",
        "D_step_time",
        "D_step_length",
        "D_energy_error",
    }
    assert expected <= set(maps.data_vars)
    assert set(maps.data_vars) <= set(DATASET_VARIABLES["maps"])
    for name, var in maps.data_vars.items():
        assert var.dims == ("alpha", "point")
        assert "long_name" in var.attrs, name
    assert maps["R_outcome"].dtype == np.int8 and maps["D_gait"].dtype == np.int8
    assert maps["R_r"].dtype == np.float64


def test_maps_content(maps):
    for fam in (f.prefix for f in Family):
        outcome = maps[f"{fam}_outcome"].values
        assert outcome.min() >= 0 and outcome.max() < len(OUTCOME_NAMES)
        ok = is_success(outcome)
        assert ok.any(), f"no successful {fam} step"
        # successes have finite images on the disk, failures NaN
        r, vy = maps[f"{fam}_r"].values, maps[f"{fam}_vy"].values
        assert np.all(np.isfinite(r[ok])) and np.all(np.isnan(r[~ok]))
        assert bool(np.all(P.on_disk(r[ok], vy[ok])))
        assert np.all(maps[f"{fam}_step_time"].values[ok] > 0)
        assert np.all(maps[f"{fam}_energy_error"].values[ok] < 1e-6)
    gait = maps["D_gait"].values[is_success(maps["D_outcome"].values)]
    assert set(np.unique(gait)) <= {Gait.W.code, Gait.GR.code}
    # points with r >= r0 are outside the stance domain
    outside = maps["r"].values >= P.r0
    assert outside.any()
    assert np.all(maps["R_outcome"].values[:, outside] == Outcome.OUTSIDE_STANCE_DOMAIN)


def test_cf_attributes(maps):
    flags = maps["R_outcome"].attrs
    assert flags["flag_meanings"].split() == list(OUTCOME_NAMES)
    np.testing.assert_array_equal(flags["flag_values"], np.arange(len(OUTCOME_NAMES)))
    assert flags["flag_values"].dtype == np.int8
    assert maps["D_gait"].attrs["flag_meanings"] == "none R W GR"
    assert maps["alpha"].attrs["units"] == "degree"
    assert maps["R_vy"].attrs["units"] == "m s-1"
    assert maps["D_step_time"].attrs["units"] == "s"
    assert maps["D_energy_error"].attrs["units"] == "J"


def test_provenance_recorded(maps):
    assert params_from_attrs(maps) == P
    assert tolerances_from_attrs(maps) == TOL
    for key in ("slipgait_version", "git_commit", "created", "Conventions"):
        assert key in maps.attrs


def test_file_round_trip_keeps_everything(maps, tmp_path):
    path = write_netcdf(maps, tmp_path / "maps.nc")
    back = open_dataset(path)
    xr.testing.assert_identical(back, maps)
    assert back["R_outcome"].attrs["flag_values"].dtype == np.int8
    assert params_from_attrs(back) == P


def test_maps_dataset_rejects_bad_shape(mesh):
    with pytest.raises(ValueError, match="shape"):
        maps_dataset({"R_r": np.zeros((2, 3))}, mesh, ALPHAS, P, TOL)


def test_unregistered_variable_rejected(mesh):
    out = {
        "R_r": np.zeros((ALPHAS.size, mesh.sizes["point"])),
        "R_mystery": np.zeros((ALPHAS.size, mesh.sizes["point"])),
    }
    with pytest.raises(ValueError, match="R_mystery"):
        maps_dataset(out, mesh, ALPHAS, P, TOL)


def test_sweep_maps_rejects_other_energy(mesh):
    with pytest.raises(ValueError, match="mesh was built"):
        sweep_maps(mesh, ALPHAS[:1], P.with_energy(830.0), TOL)


# --- merging chunks ----------------------------------------------------------------------


def _chunks(mesh, n):
    return [
        sweep_maps(mesh, chunk_alphas(55.0, 90.0, ALPHAS.size, i, n), P, TOL, threads=1)
        for i in range(n)
    ]


def test_merge_equals_single_sweep(mesh, maps):
    chunks = _chunks(mesh, 3)
    merged = merge_maps(chunks[::-1], expected_alphas=ALPHAS)
    for name in maps.data_vars:
        np.testing.assert_array_equal(merged[name].values, maps[name].values, err_msg=name)
    np.testing.assert_array_equal(merged["alpha"].values, ALPHAS)
    assert merged.attrs["n_chunks"] == 3
    assert params_from_attrs(merged) == P
    assert merged["R_outcome"].attrs["flag_meanings"] == maps["R_outcome"].attrs["flag_meanings"]


def test_merge_of_contiguous_chunks_equals_single_sweep(mesh, maps):
    # chunks of any layout: here contiguous blocks, given in reverse order
    blocks = [ALPHAS[:2], ALPHAS[2:5], ALPHAS[5:]]
    chunks = [sweep_maps(mesh, b, P, TOL, threads=1) for b in blocks if b.size]
    merged = merge_maps(chunks[::-1], expected_alphas=ALPHAS)
    for name in maps.data_vars:
        np.testing.assert_array_equal(merged[name].values, maps[name].values, err_msg=name)
        assert merged[name].dtype == maps[name].dtype, name
    for name in ("r", "vy", "r_hat", "vy_hat"):
        np.testing.assert_array_equal(merged[name].values, maps[name].values)


def test_read_chunks_equals_the_merged_file(mesh, maps, tmp_path):
    # what the workflow's analyses read: the chunk files, some variables, as one dataset
    paths = []
    for i, chunk in enumerate(_chunks(mesh, 3)):
        paths.append(write_netcdf(chunk, tmp_path / f"maps_{i:03d}.nc"))
    some = ["R_r", "D_outcome", "D_gait"]
    joined = read_chunks(paths[::-1], only=some)
    assert sorted(joined.data_vars) == sorted(some)
    for name in some:
        np.testing.assert_array_equal(joined[name].values, maps[name].values, err_msg=name)
    np.testing.assert_array_equal(joined["vy_hat"].values, maps["vy_hat"].values)
    grid = read_chunks(paths, only=[])
    assert not grid.data_vars and np.array_equal(grid["alpha"].values, ALPHAS)
    with pytest.raises(ValueError, match="lacks the variables"):
        read_chunks(paths, only=["R_speed"])


def test_merge_detects_missing_and_repeated_chunks(mesh):
    chunks = _chunks(mesh, 3)
    with pytest.raises(ValueError, match="angles"):
        merge_maps(chunks[:2], expected_alphas=ALPHAS)
    with pytest.raises(ValueError, match="more than once"):
        merge_maps([chunks[0], chunks[0]])


def test_merge_detects_other_settings(mesh):
    a = sweep_maps(mesh, ALPHAS[:2], P, TOL)
    b = sweep_maps(mesh, ALPHAS[2:4], P, Tolerances(rtol=1e-9))
    with pytest.raises(ValueError, match="tolerance_rtol"):
        merge_maps([a, b])
    other_mesh = disk_mesh(P, 201)
    c = sweep_maps(other_mesh, ALPHAS[2:4], P, TOL)
    with pytest.raises(ValueError):
        merge_maps([a, c])
    with pytest.raises(ValueError, match="no chunks"):
        merge_maps([])


# --- attributes registry -----------------------------------------------------------------


def test_registry_covers_every_dataset():
    regions = {
        "steps",
        "steps_interp",
        "viability",
        "viability_alpha_min",
        "viability_alpha_max",
        "alpha_to_stable",
        "vy_after_stable_step",
        "transition_alpha",
    }
    assert set(DATASET_VARIABLES["regions"]) == regions
    assert {"r_star", "vy_star", "eig_re", "eig_im", "stable", "n_fixed_points"} == set(
        DATASET_VARIABLES["fixed_points"]
    )
    for name, attrs in VARIABLE_ATTRS.items():
        assert attrs["long_name"], name
        if "flag_values" in attrs:
            assert len(attrs["flag_values"]) == len(attrs["flag_meanings"].split()), name
        elif name not in ("gait", "pair"):
            assert "units" in attrs, name
    assert cf_attrs("stable")["flag_meanings"] == "unstable stable"
    assert cf_attrs("viability")["units"] == "degree"
    assert cf_attrs("transition_alpha")["units"] == "degree"
    with pytest.raises(ValueError, match="nope"):
        cf_attrs("nope")


def test_apply_cf_attrs_does_not_touch_input():
    ds = xr.Dataset(
        {"steps": (("gait", "point"), np.zeros((3, 2), dtype=np.int16))},
        coords={"gait": list(GAITS)},
    )
    ds["steps"].attrs["comment"] = "kept"
    out = apply_cf_attrs(ds)
    assert out["steps"].attrs["units"] == "1" and out["steps"].attrs["comment"] == "kept"
    assert "units" not in ds["steps"].attrs
    assert "long_name" in out["gait"].attrs


def test_descriptions_quote_the_shared_constants():
    assert "|vy| < 1e-3 m s-1" in cf_attrs("alpha_to_stable")["description"]
    assert STABLE_VY_TOL == 1e-3 and VIABILITY_THRESHOLD == 2.0
    assert "V(2 degree)" in cf_attrs("transition_alpha")["description"]
    assert "at least 2 degree (V(2 degree))" in cf_attrs("frac_viable_2deg")["description"]
    assert cf_attrs("frac_viable_2deg")["long_name"] == "disk fraction viable (V(2 degree))"
    assert GAIT_DIM == GAITS and PAIR_DIM == tuple(p.label for p in TRANSITION_PAIRS)
    outcome = cf_attrs("R_outcome")
    assert outcome["flag_values"] == [int(o) for o in Outcome]
    assert outcome["flag_meanings"].split() == [o.label for o in Outcome]


def test_mesh_file_gets_cf_attrs(mesh, tmp_path):
    # the public layer returns the bare mesh; the writer adds the attributes
    assert mesh["r"].attrs == {} and mesh["triangles"].attrs == {}
    path = write_netcdf(with_provenance(mesh, P, TOL), tmp_path / "mesh.nc")
    back = open_dataset(path)
    assert back["r"].attrs["units"] == "m"
    assert back["vy"].attrs["units"] == "m s-1"
    assert back["r_hat"].attrs["units"] == "m"
    assert "long_name" in back["triangles"].attrs
    assert back.attrs["L"] == pytest.approx(P.L) and params_from_attrs(back) == P


# --- the maps per gait, as regions.nc reads ------------------------------------------------


def test_open_maps_per_gait_like_regions(maps, tmp_path):
    import slipgait

    path = write_netcdf(maps, tmp_path / "maps.nc")
    every = open_maps(path)
    assert every.sizes == {"gait": 3, "alpha": ALPHAS.size, "point": maps.sizes["point"]}
    assert tuple(every["gait"].values) == GAIT_DIM  # the vocabulary of regions.nc
    names = {"r_after", "vy_after", "vx_after", "outcome", "step_time", "step_length"}
    assert names | {"energy_error"} == set(every.data_vars)
    for name, var in every.data_vars.items():
        assert var.dims == ("gait", "alpha", "point"), name
        assert var.attrs["long_name"] and var.attrs["description"], name
    assert params_from_attrs(every) == P  # the provenance travels with it
    r, vy = maps["r"].values, maps["vy"].values
    for gait in GAITS:
        one = open_maps(path, gait=gait)
        assert one["outcome"].dims == ("alpha", "point") and str(one["gait"].values) == gait
        xr.testing.assert_equal(one.drop_vars("gait"), every.sel(gait=gait, drop=True))
        assert one["r_after"].attrs == every["r_after"].attrs
        # against the public API, one step at a time, at the middle angle
        k = ALPHAS.size // 2
        for i in range(0, r.size, 37):
            res = slipgait.step(gait, float(r[i]), float(vy[i]), float(ALPHAS[k]), P, TOL)
            assert int(one["outcome"][k, i]) == res.outcome, (gait, i)
            if res.ok:
                assert float(one["r_after"][k, i]) == res.r
                assert float(one["vy_after"][k, i]) == res.vy
            else:
                assert np.isnan(float(one["r_after"][k, i]))
    # W and GR split the double-support steps: a success is one or the other
    d_ok = maps["D_outcome"].values == Outcome.SUCCESS
    w_ok = every["outcome"].sel(gait="W").values == Outcome.SUCCESS
    gr_ok = every["outcome"].sel(gait="GR").values == Outcome.SUCCESS
    np.testing.assert_array_equal(w_ok | gr_ok, d_ok)
    assert not (w_ok & gr_ok).any() and w_ok.any()


def test_maps_by_gait_refuses_what_it_cannot_give(maps):
    with pytest.raises(ValueError, match="'Q'"):
        maps_by_gait(maps, "Q")
    with pytest.raises(ValueError, match="no R map"):
        maps_by_gait(maps.drop_vars([v for v in maps.data_vars if v.startswith("R_")]), "R")
    walk = maps_by_gait(maps.drop_vars([v for v in maps.data_vars if v.startswith("R_")]), "W")
    assert walk["outcome"].dims == ("alpha", "point")


def test_open_maps_writes_and_removes_nothing(maps, tmp_path):
    path = write_netcdf(maps, tmp_path / "maps.nc")
    before = sorted(tmp_path.iterdir())
    open_maps(path, gait="R")
    assert sorted(tmp_path.iterdir()) == before
    with pytest.raises(FileNotFoundError):
        open_maps(tmp_path / "missing.nc")
