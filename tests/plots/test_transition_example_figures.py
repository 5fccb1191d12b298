"""The transition example's figures and its GIF: words in titles, frames evenly timed."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")  # tests only: the library never selects a backend

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from PIL import Image  # noqa: E402
from test_figure_text import example_records  # noqa: E402
from test_region_figures import synthetic_regions  # noqa: E402

import slipgait  # noqa: E402
from slipgait.mesh import disk_mesh  # noqa: E402
from slipgait.plots.style import label  # noqa: E402
from slipgait.plots.trajectory import frame_times  # noqa: E402
from slipgait.plots.transition_example import (  # noqa: E402
    GIF_FPS,
    animate_transition,
    plot_transition_sequence,
    plot_transition_timeseries,
    transition_animation,
)

P = slipgait.Params()
TOL = slipgait.Tolerances()


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def test_gif_plays_in_real_time_at_an_even_frame_rate(tmp_path):
    rec = example_records()[0]
    out = animate_transition(rec, P, TOL, tmp_path / "transition.gif", dpi=40)
    tr = slipgait.trajectory(rec["r0"], rec["vy0"], rec["alphas"], rec["gaits"], P, TOL)
    times = frame_times(tr, GIF_FPS)
    with Image.open(out) as gif:
        assert gif.format == "GIF"
        durations = []
        for k in range(gif.n_frames):
            gif.seek(k)
            durations.append(gif.info["duration"])
        # Pillow may merge identical frames; every frame left lasts a multiple of 1/25 s
        assert sum(durations) == pytest.approx(1000.0 * times.size / GIF_FPS, abs=1.0)
        assert all(d % (1000 / GIF_FPS) == 0 for d in durations)
        assert gif.n_frames > 0.8 * times.size
    # real time: the frames span the simulated path
    assert times.size / GIF_FPS == pytest.approx(tr.t[-1], abs=1.0 / GIF_FPS)
    assert not list(tmp_path.glob("*.tmp*"))  # written atomically


def test_animation_axes_have_units_equal_scale_and_a_ground_line():
    anim = transition_animation(example_records()[0], P, TOL, fps=GIF_FPS)
    ax = anim._fig.axes[0]
    assert ax.get_xlabel() == label("x") and ax.get_ylabel() == label("y")
    assert ax.get_aspect() == 1.0
    assert ax.get_title() == "A constructed example"
    frames = anim._func
    np.testing.assert_allclose(np.diff(frames.times), 1.0 / GIF_FPS, rtol=1e-12, atol=0.0)
    # in single stance the front leg runs from the foot on the ground to the body
    j = int(np.flatnonzero(frames.tr.chart[frames.i] == 1)[0])
    frames(j)
    (fx0, fx1), (fy0, fy1) = frames.front.get_data()
    assert fy0 == 0.0 and fx0 == frames.tr.foot[frames.i[j]]
    assert (fx1, fy1) == (frames.x[j], frames.y[j])
    assert len(frames.back.get_xdata()) == 0
    anim._init_draw()  # marks the animation as drawn: no warning when it is discarded
    anim._fig.canvas.draw()


def test_sequence_and_timeseries_pngs(tmp_path):
    mesh = disk_mesh(P, 400)
    records = example_records()
    seq = plot_transition_sequence(records, synthetic_regions(mesh), mesh, P, tmp_path / "s.png")
    ts = plot_transition_timeseries(records, P, TOL, tmp_path / "t.png")
    for path in (seq, ts):
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 20_000
    assert not plt.get_fignums()  # the writers release their figures
