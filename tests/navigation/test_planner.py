import numpy as np

from bullet_search.maps.cells import FREE, OCCUPIED, UNKNOWN
from bullet_search.navigation.frontier_cells import choose_frontier, frontier_mask
from bullet_search.navigation.planner import NavGrid, path_blocked, shortest_paths


def wall_map():
    cells = np.full((60, 40), FREE, np.uint8)  # 2 m wide, 3 m tall at 5 cm
    cells[:30, 18:22] = OCCUPIED  # a wall from the bottom, gap above it
    return cells


def test_path_goes_around_the_wall_and_keeps_clear():
    cells = wall_map()
    grid = NavGrid.from_map(cells, 0.05, block=4, inflate_cells=4)
    sp = shortest_paths(grid, np.array([0.3, 0.3]))
    goal = grid.node_of(np.array([1.7, 0.3]))
    path = sp.path_m(goal[0] * grid.shape[1] + goal[1])
    assert len(path) > 0
    assert path[:, 1].max() > 1.5  # had to go over the top of the wall (ends at y = 1.5 m)
    # every waypoint at least the inflation radius (0.2 m) from the wall's cells
    occ = np.argwhere(cells == OCCUPIED)
    occ_xy = np.stack([(occ[:, 1] + 0.5) * 0.05, (occ[:, 0] + 0.5) * 0.05], axis=1)
    d = np.min(
        np.hypot(path[:, None, 0] - occ_xy[None, :, 0], path[:, None, 1] - occ_xy[None, :, 1]),
        axis=1,
    )
    assert d.min() >= 0.2 - 1e-9
    # and the length is near the detour over the inflated wall pooled to 0.2 m blocks
    # (blocked x 0.6-1.4 m, y < 1.8 m): (0.3,0.3)-(0.5,1.9)-(1.5,1.9)-(1.7,0.3) = 4.22 m
    length = np.sum(np.hypot(*np.diff(np.vstack([[0.3, 0.3], path]), axis=0).T))
    assert 4.0 < length < 4.6


def test_path_blocked_detects_new_obstacle():
    cells = np.full((40, 40), FREE, np.uint8)
    grid = NavGrid.from_map(cells, 0.05)
    path = np.array([[0.5, 1.0], [1.0, 1.0], [1.5, 1.0]])
    assert not path_blocked(grid, path)
    cells[19:21, 19:21] = OCCUPIED
    assert path_blocked(NavGrid.from_map(cells, 0.05), path)


def test_nearest_frontier_by_path_distance_not_euclid():
    cells = wall_map()
    cells[:, 30:] = UNKNOWN  # unknown strip on the far side of the wall
    cells[:, :4] = UNKNOWN  # unknown strip near the robot (left)
    grid = NavGrid.from_map(cells, 0.05, block=4)
    fr = frontier_mask(grid)
    sp = shortest_paths(grid, np.array([0.5, 0.5]))
    choice = choose_frontier(sp, fr)
    assert choice is not None and choice.goal_m[0] < 0.5  # the left strip, not across the wall
    pref = np.zeros(grid.shape, bool)
    pref[:, 6:] = True
    choice2 = choose_frontier(sp, fr, preferred=pref)
    assert choice2.preferred and choice2.goal_m[0] > 1.4
