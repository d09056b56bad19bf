"""Lidar scan -> footprint rasterisation (pure geometry, no physics engine)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from matplotlib.path import Path

from bullet_search.backends.bullet.scan_footprint import (
    footprint_window,
    polygon_mask,
    scan_footprint,
)

CELL = 0.05
GRID = (120, 160)  # 6 m x 8 m


def beams(n: int = 144) -> np.ndarray:
    a = 2 * np.pi * np.arange(n) / n
    return np.stack([np.cos(a), np.sin(a)], axis=1)


def exact_centre_rule(polygon_m: np.ndarray, row0: int, col0: int, shape) -> np.ndarray:
    """Cells whose centre lies inside the polygon (matplotlib's point-in-polygon)."""
    rr, cc = np.mgrid[0 : shape[0], 0 : shape[1]]
    centres = np.stack([(col0 + cc + 0.5) * CELL, (row0 + rr + 0.5) * CELL], axis=-1)
    return Path(polygon_m).contains_points(centres.reshape(-1, 2)).reshape(shape)


def test_unobstructed_disk_is_pi_r_squared_within_one_percent():
    rng = np.random.default_rng(1)
    for _ in range(20):
        centre = rng.uniform(2.0, 4.0, 2)
        ends = centre + 1.0 * beams()
        fp = scan_footprint(centre, ends, np.zeros(144, bool), 1.0, CELL, GRID)
        assert not fp.occupied.any()
        assert fp.free.sum() == pytest.approx(math.pi * 20**2, rel=0.01)
        exact = exact_centre_rule(ends, fp.row0, fp.col0, fp.free.shape)
        assert (fp.free ^ exact).sum() <= 0.02 * exact.sum()  # only edge cells disagree


def test_occluded_polygons_follow_the_centre_rule():
    rng = np.random.default_rng(2)
    for _ in range(20):
        centre = rng.uniform(2.0, 4.0, 2)
        reach = np.full(144, 1.0)
        for _ in range(3):  # a few shadows of random depth
            k0, width = rng.integers(144), rng.integers(5, 40)
            reach[np.arange(k0, k0 + width) % 144] = rng.uniform(0.15, 1.0)
        ends = centre + reach[:, None] * beams()
        fp = scan_footprint(centre, ends, np.zeros(144, bool), 1.0, CELL, GRID)
        exact = exact_centre_rule(ends, fp.row0, fp.col0, fp.free.shape)
        assert (fp.free ^ exact).sum() <= 0.04 * exact.sum()
        assert fp.free.sum() == pytest.approx(exact.sum(), rel=0.03)


def test_bare_fill_overcounts_which_is_why_the_polygon_is_pulled_in():
    centre = np.array([3.01, 3.02])
    ends = centre + beams()
    row0, _, col0, _ = footprint_window(centre, 1.001, CELL, GRID)
    bare = polygon_mask(ends, CELL, row0, col0, (41, 41))
    pulled = scan_footprint(centre, ends, np.zeros(144, bool), 1.0, CELL, GRID).free
    assert bare.sum() > pulled.sum()
    assert (pulled & ~bare).sum() == 0


def test_hit_cells_are_occupied_and_not_free():
    centre = np.array([3.0, 3.0])
    reach = np.full(144, 1.0)
    reach[:10] = 0.5  # a wall face half a metre ahead (beams 0..9)
    ends = centre + reach[:, None] * beams()
    hits = reach < 1.0
    fp = scan_footprint(centre, ends, hits, 1.0, CELL, GRID)
    rows, cols = np.nonzero(fp.occupied)
    cells = set(zip(rows + fp.row0, cols + fp.col0, strict=True))
    expected = {(math.floor(y / CELL), math.floor(x / CELL)) for x, y in ends[hits]}
    assert cells == expected
    assert not (fp.free & fp.occupied).any()


def test_hit_on_a_cell_boundary_lands_in_the_obstacle_cell():
    centre = np.array([3.0 - 0.5, 3.025])
    ends = centre + beams()
    ends[0] = (3.0, 3.025)  # beam 0 hits a face at x = 3.0 exactly (a cell boundary)
    hits = np.zeros(144, bool)
    hits[0] = True
    fp = scan_footprint(centre, ends, hits, 1.0, CELL, GRID)
    rows, cols = np.nonzero(fp.occupied)
    assert list(cols + fp.col0) == [60]  # the obstacle's column, x in [3.00, 3.05)
    assert list(rows + fp.row0) == [60]


def test_window_is_clipped_to_the_grid():
    centre = np.array([0.3, 5.9])
    ends = centre + beams()
    fp = scan_footprint(centre, ends, np.zeros(144, bool), 1.0, CELL, GRID)
    assert fp.row0 >= 0 and fp.col0 == 0
    assert fp.row0 + fp.free.shape[0] == GRID[0]
    assert fp.free.shape == fp.occupied.shape
    assert fp.free[-1, 0]  # the corner cell next to the robot is seen
    off = scan_footprint(np.array([-5.0, -5.0]), -5 + beams(), np.zeros(144, bool), 1.0, CELL, GRID)
    assert off.free.size == 0 and off.occupied.size == 0
