"""Tests of the window module: runs of successful grid angles, margins and refined edges."""

from __future__ import annotations

import numpy as np
import pytest

from slipgait import Params, Tolerances, step
from slipgait.analyses import windows

W_FIXED = (0.9762897750679743, 0.0)  # the stable walking fixed point at alpha = 70 deg

# ---------------------------------------------------------------------------------------------
# viability windows


def test_viability_window_of_known_pattern():
    alphas = 55.0 + 0.5 * np.arange(8)
    pattern = np.array(
        [
            [0, 1, 1, 0, 1, 1, 1, 0],  # runs of 2 and 3 points -> 3 points, (3 - 1) * 0.5
            [0, 0, 0, 0, 0, 0, 0, 0],  # nothing viable
            [0, 0, 0, 1, 0, 0, 0, 0],  # a single angle: width 0
            [1, 1, 0, 0, 0, 0, 1, 1],  # tie: the smaller angles win
            [1, 1, 1, 1, 1, 1, 1, 1],  # the whole grid
        ],
        dtype=bool,
    ).T
    width, amin, amax = windows.viability_windows(alphas, pattern)
    np.testing.assert_allclose(width, [1.0, np.nan, 0.0, 0.5, 3.5])
    np.testing.assert_allclose(amin, [57.0, np.nan, 56.5, 55.0, 55.0])
    np.testing.assert_allclose(amax, [58.0, np.nan, 56.5, 55.5, 58.5])


def test_viability_rejects_bad_grid():
    with pytest.raises(ValueError, match="increasing"):
        windows.viability_windows(np.array([55.0, 54.0]), np.ones((2, 3), bool))
    with pytest.raises(ValueError, match="shape"):
        windows.viability_windows(np.array([55.0, 56.0]), np.ones((3, 3), bool))


def test_longest_runs_matches_the_viability_window():
    ok = np.array([[0, 1, 1, 0, 1, 1, 1, 0], [0] * 8], dtype=bool).T
    start, length = windows.longest_runs(ok)
    np.testing.assert_array_equal(start, [4, -1])
    np.testing.assert_array_equal(length, [3, 0])


def test_grid_margins_are_distances_to_the_run_ends():
    alphas = 55.0 + 0.5 * np.arange(8)
    ok = np.array([[0, 1, 1, 1, 1, 0, 1, 1]], dtype=bool)
    m = windows.grid_margins(alphas, ok)
    np.testing.assert_allclose(m[0], [np.nan, 0.0, 0.5, 0.5, 0.0, np.nan, 0.0, 0.0])


def test_grid_windows_count_half_a_step_beyond_the_last_success():
    ok = np.array([[0, 1, 1, 1, 1, 0, 1, 1]], dtype=bool)
    width, margin = windows.grid_windows(ok, 0.5)
    np.testing.assert_allclose(width[0], [-1, 1.5, 1.5, 1.5, 1.5, -1, 0.5, 0.5])
    np.testing.assert_allclose(margin[0], [-1, 0.25, 0.75, 0.75, 0.25, -1, 0.25, 0.25])


def test_run_ends_of_the_run_through_an_index():
    ok = np.array([[0, 1, 1, 1, 0, 1], [1, 1, 0, 0, 1, 1]], dtype=bool)
    lo, hi = windows.run_ends(ok, np.array([2, 5]))
    np.testing.assert_array_equal(lo, [1, 4])
    np.testing.assert_array_equal(hi, [3, 5])


@pytest.fixture(scope="module")
def walking_window():
    params, tol = Params(), Tolerances()
    lo, hi = windows.window_around("W", *W_FIXED, 70.0, params, tol, (55.0, 90.0), 0.25, 1e-4)
    return params, tol, lo, hi


def test_window_around_brackets_the_edges(walking_window):
    params, tol, lo, hi = walking_window
    assert 55.0 <= lo < 70.0 < hi <= 90.0
    for end, outside in ((lo, lo - 1e-3), (hi, hi + 1e-3)):
        assert step("W", *W_FIXED, end, params, tol).ok
        if 55.0 < end < 90.0:
            assert not step("W", *W_FIXED, outside, params, tol).ok


def test_refined_windows_agree_with_the_scalar_walk(walking_window):
    params, tol, lo, hi = walking_window
    rlo, rhi = windows.refined_windows(
        ["W", "W"],
        np.array([W_FIXED[0]] * 2),
        np.array([W_FIXED[1]] * 2),
        np.array([70.0, 30.0]),  # 30 degree: the step itself fails
        params,
        tol,
        (55.0, 90.0),
        0.1,
        1e-4,
    )
    assert rlo[0] == pytest.approx(lo, abs=2e-4) and rhi[0] == pytest.approx(hi, abs=2e-4)
    assert np.isnan(rlo[1]) and np.isnan(rhi[1])


def test_bisect_edges_keeps_a_successful_range_end(walking_window):
    params, tol, lo, _ = walking_window
    r, vy = np.array([W_FIXED[0]] * 2), np.array([W_FIXED[1]] * 2)
    inner, outer = np.array([70.0, 70.0]), np.array([lo - 0.5, 55.0])
    edge = windows.bisect_edges("W", r, vy, inner, outer, params, tol, (55.0, 90.0), 1e-4)
    assert edge[0] == pytest.approx(lo, abs=2e-4)
    assert edge[1] == (
        55.0 if step("W", *W_FIXED, 55.0, params, tol).ok else pytest.approx(lo, abs=2e-4)
    )
