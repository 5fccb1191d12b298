"""The shared terms: plateau, fraction of the disk, stable set, V(2 degree)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from slipgait.analyses import terms


def test_at_cap_and_plateau_triangles():
    steps = np.array([25, 25, 25, 3, 30])
    on = terms.at_cap(steps, 25)
    np.testing.assert_array_equal(on, [True, True, True, False, True])
    triangles = np.array([[0, 1, 2], [0, 2, 3], [1, 2, 4]])
    np.testing.assert_array_equal(terms.plateau_triangles(on, triangles), [True, False, True])
    # isolated vertices at the cap are a plateau of positive size but not an area
    lonely = terms.at_cap(np.array([25, 0, 0, 0, 0]), 25)
    assert not terms.plateau_triangles(lonely, triangles).any()


def test_disk_fraction_is_area_weighted():
    # unit square of two triangles sharing the diagonal 0-2: weights 1/3, 1/6, 1/3, 1/6
    w = terms.vertex_areas([0.0, 1.0, 1.0, 0.0], [0.0, 0.0, 1.0, 1.0], [[0, 1, 2], [0, 2, 3]])
    assert terms.disk_fraction([True, False, False, False], w) == pytest.approx(1 / 3)
    assert terms.disk_fraction([False, True, False, False], w) == pytest.approx(1 / 6)
    assert terms.disk_fraction(np.ones(4, bool), w) == 1.0
    assert math.isnan(terms.disk_fraction(np.zeros(0, bool), np.zeros(0)))
    with pytest.raises(ValueError, match="shape"):
        terms.disk_fraction([True], w)


def test_stable_set_and_viability():
    np.testing.assert_array_equal(terms.in_stable_set([0.0, -9e-4, 1e-3]), [True, True, False])
    assert terms.STABLE_SET_TEXT == "|vy| < 1e-3 m/s"
    np.testing.assert_array_equal(terms.is_viable([2.0, 1.99, np.nan]), [True, False, False])
