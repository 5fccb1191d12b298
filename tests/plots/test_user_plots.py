"""The public plotting helpers for a user's own data: section fields, iterates, trajectories."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")  # tests only: the library never selects a backend

import matplotlib.animation as mpl_animation  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import xarray as xr  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402
from matplotlib.colors import to_rgba  # noqa: E402

import slipgait  # noqa: E402
from slipgait.mesh import disk_mesh  # noqa: E402
from slipgait.plots.section import draw_disk, plot_iterates, plot_region  # noqa: E402
from slipgait.plots.style import LABELS, SEQUENTIAL_CMAP, gait_color, label  # noqa: E402
from slipgait.plots.trajectory import (  # noqa: E402
    CHART_STYLE,
    animate,
    frame_times,
    plot_com_path,
    plot_energy,
    plot_forces,
)

# the tests inspect animations frame by frame without rendering them all
pytestmark = pytest.mark.filterwarnings("ignore:Animation was deleted without rendering")

P = slipgait.Params()
W_FIXED = (0.976289775, 0.0, 70.0)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def mesh() -> xr.Dataset:
    return disk_mesh(P, 300)


@pytest.fixture(scope="module")
def walk() -> slipgait.Trajectory:
    r, vy, alpha = W_FIXED
    return slipgait.trajectory(r, vy, [alpha] * 3, "W", P, dt=0.002)


@pytest.fixture(scope="module")
def run() -> slipgait.Trajectory:
    return slipgait.trajectory(0.8825, 0.0, [81.25] * 4, "R", P, dt=0.002)


def _regions(mesh: xr.Dataset) -> xr.Dataset:
    rho = np.hypot(mesh["r_hat"].values, mesh["vy_hat"].values) / P.L
    steps = np.stack([np.round(10 * (1 - rho)), np.round(20 * (1 - rho)), np.zeros_like(rho)])
    steps[1, rho > 0.8] = np.nan
    return xr.Dataset(
        {"steps": (("gait", "point"), steps), "transition_alpha": (("pair", "point"), steps[:2])},
        coords={"gait": ["R", "W", "GR"], "pair": ["W->R", "R->GR"]},
    )


# --- section ---------------------------------------------------------------------------------


def test_plot_region_draws_a_per_vertex_array_into_given_axes(mesh):
    values = mesh["r_hat"].values.copy()
    fig, ax = plt.subplots()
    out = plot_region(values, mesh, ax=ax, colorbar=True)
    assert out is ax
    (faces,) = [c for c in ax.collections if isinstance(c, PolyCollection)]
    face = faces.get_array()
    assert face.size == mesh.sizes["triangle"]
    expected = values[mesh["triangles"].values].mean(axis=1)
    np.testing.assert_allclose(np.asarray(face), expected)
    assert faces.get_cmap().name == SEQUENTIAL_CMAP
    assert ax.get_xlabel() == label("r") and ax.get_ylabel() == label("vy")
    # the disk outline: one boundary edge per boundary vertex of the mesh
    (outline,) = [c for c in ax.collections if isinstance(c, LineCollection)]
    assert len(outline.get_segments()) == int(mesh.attrs["n_boundary"])
    assert len(fig.axes) == 2  # the colour bar


def test_plot_region_selects_a_regions_variable_by_gait_and_pair(mesh):
    regions = _regions(mesh)
    ax = plot_region(regions, mesh, variable="steps", gait="W")
    (faces,) = [c for c in ax.collections if isinstance(c, PolyCollection)]
    w = regions["steps"].sel(gait="W").values[mesh["triangles"].values].mean(axis=1)
    # NaN triangles are masked (left empty), the others carry the W row
    assert 0 < np.isfinite(w).sum() < w.size
    np.testing.assert_allclose(np.asarray(faces.get_array()), w[np.isfinite(w)])
    assert ax.get_title() == "walking (W)"
    cbar = ax.figure.axes[-1]
    assert cbar.get_ylabel() == LABELS["steps"]
    ax = plot_region(regions, mesh, variable="transition_alpha", pair="W->R", hat=True)
    assert ax.get_xlabel() == label("r_hat")
    with pytest.raises(ValueError, match="per gait"):
        plot_region(regions, mesh, variable="steps")
    with pytest.raises(ValueError, match="variable"):
        plot_region(regions, mesh)
    with pytest.raises(ValueError, match="mesh"):
        plot_region(regions, variable="steps", gait="R")
    with pytest.raises(ValueError, match="values for a mesh"):
        plot_region(np.zeros(5), mesh)


def test_colorbar_label_from_dataarray_attributes(mesh):
    da = xr.DataArray(
        np.ones(mesh.sizes["point"]), dims="point", attrs={"long_name": "step time", "units": "s"}
    )
    ax = plot_region(da, mesh, params=P)
    assert ax.figure.axes[-1].get_ylabel() == "step time [s]"
    # with params the exact boundary and r = r0 are drawn as lines
    assert len(ax.lines) >= 1


def test_plot_iterates_arrows_follow_the_steps_in_gait_colours():
    r0, vy0 = 0.98, 0.2
    steps = slipgait.iterate("W", r0, vy0, [70.0] * 4 + [60.0], P)
    assert not steps[-1].ok  # the last step fails: named in the legend
    ax = plot_iterates(steps, start=(r0, vy0), params=P)
    arrows = [c for c in ax.texts if getattr(c, "arrow_patch", None) is not None]
    ok = [s for s in steps if s.ok]
    assert len(arrows) == len(ok)
    assert arrows[0].xy == (ok[0].r, ok[0].vy) and arrows[0].xyann == (r0, vy0)
    assert to_rgba(arrows[0].arrow_patch.get_edgecolor()) == to_rgba(gait_color("W"))
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "walking (W)" in legend and "start" in legend
    # the failure in words, not its code name
    assert any(steps[-1].outcome_name.replace("_", " ") in t for t in legend)
    assert not any("_" in t for t in legend)


def test_plot_iterates_takes_arrays_and_hat_coordinates():
    r = np.array([0.95, 0.96, 0.97])
    vy = np.array([0.1, 0.0, -0.1])
    fig, ax = plt.subplots()
    assert plot_iterates((r, vy), gait="GR", ax=ax) is ax
    assert len(ax.texts) == 2
    ax2 = plot_iterates(np.column_stack([r, vy]), params=P, hat=True)
    offsets = ax2.collections[0].get_offsets()
    np.testing.assert_allclose(offsets[:, 0], r - P.r_offset)
    with pytest.raises(ValueError, match="hat=True needs params"):
        plot_iterates((r, vy), hat=True)


def test_draw_disk_boundary_is_the_energy_ellipse():
    fig, ax = plt.subplots()
    draw_disk(ax, params=P)
    x, y = ax.lines[0].get_data()
    rh, vh = P.to_hat(x, y)
    np.testing.assert_allclose(np.hypot(rh, vh), P.L, rtol=1e-12)


# --- trajectory ------------------------------------------------------------------------------


def test_plot_com_path_colours_by_chart_and_marks_feet(run):
    fig, ax = plt.subplots()
    assert plot_com_path(run, ax=ax) is ax
    (path,) = [c for c in ax.collections if isinstance(c, LineCollection)]
    segs = path.get_segments()
    assert len(segs) == run.t.size - 1
    colors = path.get_colors()
    flight = np.flatnonzero(run.chart[1:] == 0)
    assert flight.size
    assert tuple(colors[flight[0]]) == to_rgba(CHART_STYLE[0][0])
    feet = [ln for ln in ax.lines if ln.get_marker() == "^"]
    holds = np.unique(run.foot[np.isfinite(run.foot)])
    np.testing.assert_allclose(feet[0].get_xdata(), holds)
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "flight" in legend and "single stance" in legend and "double stance" not in legend
    assert ax.get_xlabel() == label("x") and ax.get_ylabel() == label("y")


def test_plot_forces_per_leg_in_body_weights(walk):
    ax = plot_forces(walk, components=("y",))
    lines = {ln.get_label(): ln for ln in ax.lines}
    leg1, leg2, both = (lines[f"{n}, vertical"] for n in ("leg 1", "leg 2", "both legs"))
    np.testing.assert_allclose(leg1.get_ydata() + leg2.get_ydata(), both.get_ydata(), atol=1e-12)
    np.testing.assert_allclose(both.get_ydata(), walk.grf_y / (P.m * P.g))
    assert "[body weights]" in ax.get_ylabel() and ax.get_xlabel() == label("t")
    # per physical leg the force is continuous: no jump at a touchdown (roles do jump)
    jump_leg = np.max(np.abs(np.diff(leg1.get_ydata())))
    role = walk.ground_reaction_forces("bw")
    jump_role = np.max(np.abs(np.diff(role["back_y"])))
    assert jump_leg < 0.05 < jump_role
    # double stance is shaded
    assert len(ax.patches) == 3
    ax = plot_forces(walk, unit="N", by="role")
    assert "front leg, horizontal" in [ln.get_label() for ln in ax.lines]
    assert ax.get_ylabel().endswith("[N]")


def test_leg_identity_alternates_between_footholds(walk):
    holds = np.unique(walk.foot[np.isfinite(walk.foot)])
    assert holds.size == 4
    # the front leg of one step is the back leg of the next double stance
    ds = walk.chart == 2
    assert np.all(walk.front_leg[ds] != walk.back_leg[ds])
    assert set(np.unique(walk.front_leg)) == {0, 1}
    forces = walk.ground_reaction_forces(by="leg")
    np.testing.assert_allclose(forces["leg1_y"] + forces["leg2_y"], walk.grf_y)
    with pytest.raises(ValueError, match="by"):
        walk.ground_reaction_forces(by="side")


def test_plot_energy_components(walk):
    ax = plot_energy(walk)
    labels = [ln.get_label() for ln in ax.lines]
    assert labels[0] == "kinetic" and "elastic, leg 1" in labels
    total = [ln for ln in ax.lines if ln.get_label().startswith("total")][0]
    assert np.ptp(total.get_ydata()) < 1e-6  # conserved
    assert ax.get_ylabel() == label("energy")


def test_animate_interpolates_to_a_fixed_frame_rate(run, tmp_path):
    fig, ax = plt.subplots()
    anim = animate(run, fps=20, speed=0.5, ax=ax)
    assert isinstance(anim, mpl_animation.FuncAnimation)
    frames = anim._func
    # every frame one interval of simulated time after the last, the end within one interval
    np.testing.assert_allclose(np.diff(frames.times), 0.5 / 20, rtol=1e-12, atol=0.0)
    assert frames.times[0] == run.t[0] and 0.0 <= run.t[-1] - frames.times[-1] < 0.025
    assert anim._interval == pytest.approx(1000.0 / 20)  # 20 frames per second of animation
    # the trajectory's samples are not evenly spaced (chart switches are sampled exactly)
    assert np.ptp(np.diff(run.t)) > 1e-6
    assert ax.get_xlabel() == label("x") and ax.get_ylabel() == label("y")
    assert ax.get_xlabel().endswith("[m]") and ax.get_ylabel().endswith("[m]")
    assert ax.get_aspect() == 1.0  # equal scale in x and y
    # the ground: a line across the axes (axes coordinates 0 to 1) at y = 0
    ground = [ln for ln in ax.lines if [list(d) for d in ln.get_data()] == [[0, 1], [0, 0]]]
    assert ground, "the ground line y = 0 is drawn"
    # in flight no leg is on the ground, the swing leg is held at the angle of attack
    j = int(np.flatnonzero(run.chart[frames.i] == 0)[0])
    frames(j)
    assert len(frames.front.get_xdata()) == 0 and len(frames.back.get_xdata()) == 0
    sx, sy = frames.swing.get_data()
    angle = np.degrees(np.arctan2(sy[0] - sy[1], sx[1] - sx[0]))
    assert angle == pytest.approx(81.25)
    assert np.hypot(sx[1] - sx[0], sy[1] - sy[0]) == pytest.approx(P.r0)
    assert frames.body.get_xdata()[0] == pytest.approx(np.interp(frames.times[j], run.t, run.x))
    out = tmp_path / "run.gif"
    small = animate(slipgait.trajectory(*W_FIXED[:2], [70.0], "W", P), fps=10)
    small.save(str(out), writer="pillow", dpi=40)
    assert out.read_bytes()[:4] == b"GIF8"


def test_animate_in_double_stance_draws_both_legs_to_the_feet(walk):
    anim = animate(walk, fps=30, window=None)
    frames = anim._func
    j = int(np.flatnonzero(walk.chart[frames.i] == 2)[0])
    frames(j)
    i = frames.i[j]
    assert frames.front.get_xdata()[0] == walk.foot[i]
    assert frames.back.get_xdata()[0] == walk.back_foot[i]
    assert len(frames.swing.get_xdata()) == 0
    lo, hi = frames.ax.get_xlim()
    assert lo < walk.x.min() and hi > walk.x.max()  # window=None shows the whole path
    with pytest.raises(ValueError, match="positive"):
        animate(walk, fps=0)
    with pytest.raises(ValueError, match="duration"):
        animate(walk, duration=-1.0)


def test_frame_times_are_even_for_a_given_rate_or_duration(walk):
    times = frame_times(walk, fps=30)
    np.testing.assert_allclose(np.diff(times), 1 / 30, rtol=1e-12, atol=0.0)
    assert times[0] == walk.t[0] and 0.0 <= walk.t[-1] - times[-1] < 1 / 30
    # the whole path in 4 s of animation at 25 frames per second: 100 intervals
    times = frame_times(walk, fps=25, duration=4.0)
    assert times.size == 101 and times[-1] == pytest.approx(walk.t[-1])
    np.testing.assert_allclose(np.diff(times), walk.t[-1] / 100, rtol=1e-9)


def test_helpers_return_axes(walk, mesh):
    for ax in (plot_com_path(walk), plot_forces(walk), plot_region(mesh["r"].values, mesh)):
        assert isinstance(ax, Axes)
