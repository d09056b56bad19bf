"""Distance Bug on grids: boxes, U traps, soft obstacles and the paper's bound (eq. 4)."""

import math

import numpy as np
import pytest
import shapely.geometry

from bullet_search.navigation.bug_bounds import (
    bug1_bound_m,
    bug2_bound_m,
    distance_bug_bound_m,
    line_crossings,
)
from bullet_search.navigation.cell_walks import polyline_blocked_m
from bullet_search.navigation.distance_bug import distance_bug_path
from bullet_search.navigation.soft_bug import soft_aware_path

CELL = 0.05


def _blocked(shape, *boxes):
    """A bool grid with the given (x1, y1, x2, y2) boxes (metres) blocked."""
    grid = np.zeros(shape, bool)
    for x1, y1, x2, y2 in boxes:
        grid[round(y1 / CELL) : round(y2 / CELL), round(x1 / CELL) : round(x2 / CELL)] = True
    return grid


def _assert_clear(path, blocked):
    assert not polyline_blocked_m(path, blocked, CELL)


@pytest.mark.parametrize("side", ["auto", "left", "right"])
@pytest.mark.parametrize("sensor_range_m", [None, 1.0])
def test_box_between_start_and_goal_within_the_papers_bound(side, sensor_range_m):
    box = (4.0, 2.0, 6.0, 8.0)  # 2 m x 6 m, perimeter 16 m
    blocked = _blocked((200, 240), box)
    start, goal = (1.0, 5.1), (10.0, 5.1)
    res = distance_bug_path(start, goal, blocked, CELL, side=side, sensor_range_m=sensor_range_m)
    assert res.reached and res.hits >= 1
    assert np.allclose(res.path_m[0], start) and np.allclose(res.path_m[-1], goal)
    _assert_clear(res.path_m, blocked)
    poly = shapely.geometry.box(*box)
    n = line_crossings(start, goal, poly)
    assert n == 2
    bound = distance_bug_bound_m(start, goal, [poly.length], [n])  # 9 + 2 * 16 / 3 = 19.667
    assert bound == pytest.approx(9 + 32 / 3)
    # going round the near end: >= 9 + 2 * (6.0 - 5.1) - ish; well under the bound
    assert 9.0 < res.length_m <= bound
    # the 1/3 is far from tight here: the detour costs under half of (1/3) n p
    assert res.length_m - 9.0 < 0.5 * (bound - 9.0)


def test_free_line_goes_straight():
    blocked = np.zeros((100, 100), bool)
    res = distance_bug_path((0.5, 0.5), (4.0, 3.0), blocked, CELL)
    assert res.reached and res.hits == 0
    assert res.length_m == pytest.approx(math.hypot(3.5, 2.5))
    assert len(res.path_m) == 2


def test_paper_bound_is_not_a_worst_case_bound():
    # A 9 m thin wall; hitting it 1 m below its top and following the long way round
    # (obstacle on the left = downwards) costs more than eq. 4 allows, though still within
    # Bug 2's bound (eq. 3). Distance Bug is complete here; the 1/3 is the paper's claim.
    wall = (4.0, 1.0, 4.2, 10.0)
    blocked = _blocked((240, 200), wall)
    start, goal = (1.0, 9.0), (8.0, 9.0)
    poly = shapely.geometry.box(*wall)
    n = line_crossings(start, goal, poly)
    long_way = distance_bug_path(start, goal, blocked, CELL, side="left")
    assert long_way.reached
    _assert_clear(long_way.path_m, blocked)
    assert long_way.length_m > distance_bug_bound_m(start, goal, [poly.length], [n])
    assert long_way.length_m <= bug2_bound_m(start, goal, [poly.length], [n])
    assert long_way.length_m <= bug1_bound_m(start, goal, [poly.length])
    # choosing the side by looking ahead takes the short way
    short_way = distance_bug_path(start, goal, blocked, CELL, side="auto")
    assert short_way.length_m <= distance_bug_bound_m(start, goal, [poly.length], [n])


U_TRAP = [(6.0, 2.0, 6.2, 8.2), (2.0, 2.0, 6.2, 2.2), (2.0, 8.0, 6.2, 8.2)]  # opens west


@pytest.mark.parametrize("side", ["auto", "left", "right"])
def test_escapes_a_u_shaped_trap(side):
    blocked = _blocked((240, 240), *U_TRAP)
    res = distance_bug_path((4.0, 5.0), (9.0, 5.0), blocked, CELL, side=side)
    assert res.reached
    _assert_clear(res.path_m, blocked)
    # had to leave through the opening at x = 2 and come round an arm
    assert res.path_m[:, 0].min() < 2.0
    assert res.path_m[:, 1].max() > 8.2 or res.path_m[:, 1].min() < 2.0


@pytest.mark.parametrize("side", ["auto", "left", "right"])
def test_sealed_trap_is_reported_unreachable(side):
    blocked = _blocked((240, 240), *U_TRAP, (2.0, 2.0, 2.2, 8.2))
    res = distance_bug_path((4.0, 5.0), (9.0, 5.0), blocked, CELL, side=side)
    assert not res.reached
    assert res.reason == "unreachable"
    _assert_clear(res.path_m, blocked)
    assert res.path_m[:, 0].max() < 6.0  # never got out


def test_goal_inside_an_obstacle_is_unreachable():
    blocked = _blocked((100, 100), (2.0, 2.0, 3.0, 3.0))
    res = distance_bug_path((0.5, 0.5), (2.5, 2.5), blocked, CELL)
    assert not res.reached and res.reason == "goal blocked"  # known without a trace
    # just inside the obstacle's edge a free cell is within the goal tolerance: traced
    res = distance_bug_path((0.5, 0.5), (2.01, 2.5), blocked, CELL)
    assert not res.reached and res.reason == "unreachable"


def test_a_goal_known_unreachable_without_a_trace_is_unreachable_by_the_trace_too():
    """The early answer for an enclosed goal (every cell within the goal tolerance blocked)
    is the tracer's: on random maps and goals next to and inside obstacles, ``reached`` is
    the same as that of the full trace, for both sides and the automatic one."""
    from bullet_search.navigation.bug_grid import BugGrid, goal_enclosed
    from bullet_search.navigation.distance_bug import _DistanceBug

    rng = np.random.default_rng(11)
    enclosed = 0
    for trial in range(150):
        blocked = np.zeros((60, 60), bool)
        for _ in range(int(rng.integers(1, 6))):
            r, c = rng.integers(0, 55, 2)
            blocked[r : r + rng.integers(2, 15), c : c + rng.integers(2, 15)] = True
        start = rng.uniform(0.2, 2.8, 2)
        if blocked[int(start[1] / CELL), int(start[0] / CELL)]:
            continue
        cells = np.argwhere(blocked)
        r, c = cells[rng.integers(len(cells))]
        goal = (np.array([c, r]) + rng.uniform(0.0, 1.0, 2)) * CELL  # in an obstacle cell
        side = ("left", "right", "auto")[trial % 3]
        res = distance_bug_path(start, goal, blocked, CELL, 20_000, side=side)
        grid = BugGrid(blocked, False)
        bug = _DistanceBug(grid, goal / CELL, math.inf, 0.5, 40, side)
        _, reached, _, _ = bug.run(start / CELL, 20_000)
        assert res.reached == reached, (trial, start, goal, side)
        enclosed += goal_enclosed(grid, goal / CELL, 0.5)
    assert enclosed >= 30  # the early answer was given often enough to be tested


def test_round_obstacle():
    yy, xx = np.mgrid[0:240, 0:240]
    blocked = ((xx + 0.5) * CELL - 6.0) ** 2 + ((yy + 0.5) * CELL - 6.0) ** 2 <= 2.0**2
    start, goal = (1.0, 6.05), (11.0, 6.05)
    res = distance_bug_path(start, goal, blocked, CELL)
    assert res.reached
    _assert_clear(res.path_m, blocked)
    assert res.length_m <= distance_bug_bound_m(start, goal, [2 * math.pi * 2.0], [2])


def test_start_inside_blocked_cell_moves_out_first():
    blocked = _blocked((100, 100), (1.0, 1.0, 1.3, 1.3))
    res = distance_bug_path((1.1, 1.1), (4.0, 1.1), blocked, CELL)
    assert res.reached and res.path_m[-1] == pytest.approx([4.0, 1.1])


def test_soft_aware_path_avoids_soft_when_it_can():
    hard = np.zeros((200, 200), bool)
    soft = _blocked((200, 200), (4.0, 2.0, 6.0, 8.0))  # another robot's region
    res = soft_aware_path((1.0, 5.0), (9.0, 5.0), hard, soft, CELL)
    assert res.reached and not res.crossed_soft
    _assert_clear(res.path_m, soft)


def test_soft_aware_path_crosses_soft_only_when_trapped():
    # goal behind a soft wall that spans the whole world: no way round
    hard = np.zeros((200, 200), bool)
    soft = _blocked((200, 200), (4.0, 0.0, 6.0, 10.0))
    res = soft_aware_path((1.0, 5.0), (9.0, 5.0), hard, soft, CELL, outside_blocked=True)
    assert res.reached and res.crossed_soft
    assert res.length_m == pytest.approx(8.0)


def test_soft_aware_path_can_leave_the_soft_area_it_stands_in():
    hard = np.zeros((200, 200), bool)
    soft = _blocked((200, 200), (0.0, 0.0, 3.0, 10.0))  # the robot's own explored area
    res = soft_aware_path((1.0, 5.0), (9.0, 5.0), hard, soft, CELL)
    assert res.reached and not res.crossed_soft
    assert res.length_m == pytest.approx(8.0)


@pytest.mark.parametrize("side", ["left", "right"])
def test_max_length_gives_up_only_paths_longer_than_it(side):
    """``max_length_m`` gives a path up once it is longer (the U trap's way out is ~ 16 m):
    at or above the found path's length the result is the same path, below it none."""
    blocked = _blocked((240, 240), *U_TRAP)
    start, goal = (4.0, 5.0), (9.0, 5.0)
    free = distance_bug_path(start, goal, blocked, CELL, side=side)
    assert free.reached and free.length_m > 10.0
    for cap in (free.length_m, free.length_m + 0.5, 1e9):
        kept = distance_bug_path(start, goal, blocked, CELL, side=side, max_length_m=cap)
        assert kept.reached and kept.hits == free.hits
        assert np.array_equal(kept.path_m, free.path_m)
    for cap in (free.length_m - 0.3, 0.5 * free.length_m):
        cut = distance_bug_path(start, goal, blocked, CELL, side=side, max_length_m=cap)
        assert not cut.reached and cut.reason == "length"
        # stopped along the boundary soon after passing the cap: at most a cell longer
        assert cut.length_m <= cap + 2 * CELL
    # a cap below the first straight leg (2 m to the trap's wall): given up at the hit
    cut = distance_bug_path(start, goal, blocked, CELL, side=side, max_length_m=1.0)
    assert not cut.reached and cut.reason == "length" and cut.length_m < 2.0
