"""Tests of the search module: steps to go by backward induction, and the beam driver."""

from __future__ import annotations

import numpy as np

from slipgait.analyses import search


def test_steps_to_go_on_a_chain():
    # 0 -> 1 -> 2 -> 3 (goal), 4 isolated; dense images of two angles
    img = np.array([[1, 2, 3, -1, -1], [-1, -1, -1, 3, -1]])
    src, dst = search.image_edges([img])
    level0 = np.array([np.inf, np.inf, np.inf, 0.0, np.inf])
    np.testing.assert_array_equal(search.steps_to_go(level0, src, dst, 10), [3, 2, 1, 0, np.inf])
    # the iteration count bounds the levels added
    np.testing.assert_array_equal(
        search.steps_to_go(level0, src, dst, 1), [np.inf, np.inf, 1, 0, np.inf]
    )


def test_image_edges_of_several_gaits():
    a = np.array([[1, -1]])
    b = np.array([[-1, 0]])
    src, dst = search.image_edges([a, b])
    assert sorted(zip(src.tolist(), dst.tolist(), strict=True)) == [(0, 1), (1, 0)]
    src, dst = search.image_edges([])
    assert src.size == 0 and dst.size == 0


def test_beam_search_reasons():
    # nodes are integers; each has children n + 1 and n + 2; the beam keeps the two largest
    def expand(frontier, depth):
        return [n + d for n in frontier for d in (1, 2)]

    def select(children, depth):
        return sorted(set(children))[-2:]

    res = search.beam_search([0], expand, select, 3)
    assert res.reason == "depth" and res.depth == 3 and res.frontier == [5, 6]
    res = search.beam_search([0], expand, select, 5, stop=lambda d, c: max(c) >= 4)
    assert res.reason == "stopped" and res.depth == 2
    res = search.beam_search([0], lambda f, d: [] if d == 2 else f, select, 5)
    assert res.reason == "empty" and res.depth == 2


def test_first_unique_and_farthest_point_fill():
    keys = ["a", "a", "b", "c"]
    assert search.first_unique([0, 1, 2, 3], keys, 2) == [0, 2]
    pts = np.array([[0.0, 0.0], [0.01, 0.0], [1.0, 0.0], [0.5, 0.0]])
    assert search.farthest_point_fill(pts, [0], 3, 0.02) == [0, 2, 3]
    # points within min_distance of the chosen ones are never added
    assert search.farthest_point_fill(pts[:2], [0], 2, 0.02) == [0]
