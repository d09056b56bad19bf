"""Which remnant seeds are worth the trip (strategies/sos/remnants.py) on hand-made maps."""

from __future__ import annotations

import numpy as np
import pytest

from bullet_search.maps.cells import FREE, OCCUPIED, UNKNOWN
from bullet_search.navigation.planner import NavGrid
from bullet_search.strategies.sos.region import Region
from bullet_search.strategies.sos.remnants import pocket_cells, trip_lengths_m, worth_the_trip

CELL = 0.05


def _map() -> tuple[Region, np.ndarray]:
    cells = np.full((200, 200), UNKNOWN, dtype=np.uint8)  # 10 m x 10 m
    region = Region(1.0, 1.0, 6.0, 6.0)
    cells[20:140, 20:140] = FREE  # the region explored ...
    cells[60:80, 60:80] = UNKNOWN  # ... but a 1 m x 1 m pocket (400 cells)
    cells[20:24, 136:140] = UNKNOWN  # and a 4 x 4 cell sliver at its edge, open to the east
    return region, cells


def test_pocket_cells_counts_the_unknown_component_inside_the_region_only():
    region, cells = _map()
    pts = np.array([[3.5, 3.5], [6.9, 1.1], [2.0, 2.0], [9.0, 9.0]])
    # the pocket; the sliver (its unknown neighbours east of the region do not count); a
    # known cell; a point outside the region's window
    assert pocket_cells(region, cells, pts, CELL).tolist() == [400, 16, 0, 0]


def test_worth_the_trip_weighs_the_pocket_against_what_the_trip_could_sense():
    # r = 1 m = 20 cells, gamma = 1: a step could sense 2 gamma r = 40 cells
    pockets = np.array([400, 400, 16, 16])
    dist = np.array([1.0 + 0.05 * 20, 1.0 + 0.05 * 21, 1.0, 1.0 + 0.05 * 2])
    keep = worth_the_trip(pockets, dist, 1.0, 20.0, 1.0, CELL, share=0.5)
    # 400 >= 0.5 * 40 * 20 steps; not 21 steps; within r: always; 16 < 0.5 * 40 * 2 steps
    assert keep.tolist() == [True, False, True, False]
    assert worth_the_trip(pockets, dist, 1.0, 20.0, 1.0, CELL, share=0.0).all()


def test_pocket_cells_of_no_points_and_a_region_off_the_grid():
    region, cells = _map()
    assert pocket_cells(region, cells, np.zeros((0, 2)), CELL).shape == (0,)
    off = Region(20.0, 20.0, 2.0, 2.0)
    assert pocket_cells(off, cells, np.array([[21.0, 21.0]]), CELL).tolist() == [0]


def test_the_trip_to_a_seed_behind_a_wall_is_the_way_round_it():
    cells = np.full((200, 200), FREE, dtype=np.uint8)  # 10 m x 10 m, known free
    cells[0:160, 98:102] = OCCUPIED  # a wall at x = 5 m from the south edge to y = 8 m
    cells[196:200, 196:200] = UNKNOWN
    grid = NavGrid.from_map(cells, CELL, 4)
    start = np.array([4.0, 1.0])
    points = np.array([[6.0, 1.0], [4.0, 5.0], [9.0, 1.0]])
    way = trip_lengths_m(grid, start, points)
    # east of the wall: up past its end at y = 8 m and down again (>= 2 x 7 m); west of it:
    # the straight line (4 m, give or take the 0.2 m blocks' diagonal moves)
    assert way[0] > 14.0 and way[2] > 15.0
    assert way[1] == pytest.approx(4.0, abs=0.2)
    # the straight line is the floor; without points, nothing
    assert (way >= np.hypot(*(points - start).T) - 1e-9).all()
    assert trip_lengths_m(grid, start, np.zeros((0, 2))).shape == (0,)
    # the trip decides: a 3,000-cell pocket 2 m off in a straight line is worth it; the way
    # round the wall (>= 14 m) could sense more than twice that (r = 20 cells, gamma = 1)
    pocket = np.array([3000])
    assert worth_the_trip(pocket, np.array([2.0]), 1.0, 20.0, 1.0, CELL).tolist() == [True]
    assert worth_the_trip(pocket, way[:1], 1.0, 20.0, 1.0, CELL).tolist() == [False]


def test_remnant_seeds_returns_the_unexplored_seeds_outside_z_when_worth_it():
    """The III-B decision on a hand-made map: the 1 m pocket of a 6 m region holds 1/36 of
    it; seeds there are returned while the time left makes it worth it (U >= 0.1 * min(A,
    2r step t)), dropped when they lie in Z, and none at all for a fully explored region."""
    from bullet_search.maps.occupancy import OccupancyMap
    from bullet_search.strategies.base import RobotView
    from bullet_search.strategies.sos.remnants import remnant_seeds

    region, cells = _map()
    cells[20:24, 136:140] = FREE  # only the 1 m x 1 m pocket is left
    grid = OccupancyMap(cells.shape, CELL)
    grid.cells[:] = cells
    view = RobotView(0, 100, np.array([2.0, 2.0, 0.0]), grid)
    args = dict(seeds=2000, lane_m=2.0, step_m=0.05, fresh_overhead_steps=20.0)
    no_z = np.zeros(cells.shape, bool)
    late = dict(min_fraction=0.1, time_left=60)
    pts = remnant_seeds(region, view, np.random.default_rng(1), no_z, **late, **args)
    assert pts is not None and len(pts) > 0
    assert np.all((pts >= 3.0) & (pts <= 4.0))  # every seed returned lies in the pocket
    # the pocket (1 m^2, about 56 of the 2000 seeds) against 0.1 * min(36 m^2, 2 * 0.05 * 5000
    # m^2) = 3.6 m^2 early on: not worth it; late, 0.1 * 2 * 0.05 * 60 = 0.6 m^2: worth it
    early = dict(min_fraction=0.1, time_left=5000)
    assert remnant_seeds(region, view, np.random.default_rng(1), no_z, **early, **args) is None
    assert remnant_seeds(region, view, np.random.default_rng(1), no_z, **late, **args) is not None
    z = no_z.copy()
    z[60:80, 60:80] = True  # the pocket is another robot's region: nothing left to visit
    assert remnant_seeds(region, view, np.random.default_rng(1), z, **late, **args) is None
    grid.cells[60:80, 60:80] = FREE
    assert remnant_seeds(region, view, np.random.default_rng(1), no_z, **late, **args) is None
