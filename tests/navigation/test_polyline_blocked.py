"""``navigation.cell_walks.polyline_blocked_m``: the one polyline-vs-mask check."""

from __future__ import annotations

import numpy as np

from bullet_search.navigation.cell_walks import polyline_blocked_m

CELL = 0.1


def test_a_polyline_round_a_block_is_clear_and_one_through_it_is_not():
    mask = np.zeros((50, 50), dtype=bool)
    mask[20:30, 20:30] = True  # x, y in [2, 3) m
    round_it = np.array([[1.0, 2.5], [1.5, 3.5], [3.5, 3.5], [4.0, 2.5]])
    assert not polyline_blocked_m(round_it, mask, CELL)
    through = np.array([[1.0, 2.5], [2.5, 2.5], [4.0, 2.5]])
    assert polyline_blocked_m(through, mask, CELL)
    # only the second leg enters the block, at its corner cell (2.95, 2.95)
    assert polyline_blocked_m(np.array([[1.0, 3.5], [2.5, 3.5], [2.95, 2.95]]), mask, CELL)


def test_single_points_and_legs_outside_the_grid():
    mask = np.ones((10, 10), dtype=bool)
    assert not polyline_blocked_m(np.array([[0.5, 0.5]]), mask, CELL)  # no leg at all
    assert not polyline_blocked_m(np.array([[-1.0, -1.0], [-1.0, 3.0]]), mask, CELL)  # outside
    assert polyline_blocked_m(np.array([[-1.0, 0.5], [0.5, 0.5]]), mask, CELL)
