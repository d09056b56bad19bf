"""Zigzag lanes, the obstacle-aware coverer, seeds and the remnant rule."""

import math

import numpy as np
import pytest
import shapely.geometry

from bullet_search.maps.cells import FREE, OCCUPIED, UNKNOWN
from bullet_search.navigation.lanes import lane_offsets_m, zigzag_lanes
from bullet_search.navigation.zigzag import ZigzagCoverer
from bullet_search.navigation.zigzag_hooks import ConnectedComponents
from bullet_search.strategies.sos.region import Region
from bullet_search.strategies.sos.seeds import sample_seeds, unexplored_estimate, worth_covering

CELL = 0.05
R = 1.0
SPACING = 2 * R


@pytest.mark.parametrize(
    ("width", "height"), [(7.3649, 7.3649), (9.04, 6.0), (6.0, 4.0), (3.0, 8.5), (5.0, 1.5)]
)
def test_zigzag_on_empty_rectangle(width, height):
    reg = Region(2.0, 3.0, width, height)
    wp = zigzag_lanes(reg, SPACING, (0.0, 0.0))
    short = min(width, height)
    n_lanes = math.ceil(short / SPACING)
    assert len(wp) == 2 * n_lanes
    along_x = width >= height
    cross = wp[::2, 1] if along_x else wp[::2, 0]
    base = reg.y_m if along_x else reg.x_m
    # first lane r in from the edge, then 2r apart (the last clamped to r from the far edge)
    if short > SPACING:
        assert cross[0] - base == pytest.approx(R)
        assert np.diff(cross)[:-1] == pytest.approx([SPACING] * (n_lanes - 2))
        assert base + short - cross[-1] == pytest.approx(R)
    # each lane runs along the long side, both waypoints on the same lane
    assert wp[0::2, 1 if along_x else 0] == pytest.approx(wp[1::2, 1 if along_x else 0])
    # starts at the corner nearest the robot (lower-left here)
    assert np.hypot(*(wp[0] - [reg.x_m, reg.y_m])) < 1.5 * R
    # the disks swept along the pattern cover the rectangle
    swept = shapely.geometry.LineString(wp).buffer(R, quad_segs=32)
    assert swept.intersection(reg.polygon).area / reg.area_m2 >= 0.99


def test_zigzag_starts_at_corner_nearest_robot():
    reg = Region(2.0, 3.0, 6.0, 4.0)
    wp = zigzag_lanes(reg, SPACING, (9.0, 8.0))  # robot near the upper-right corner
    assert wp[0][0] > 7.0 and wp[0][1] == pytest.approx(6.0)
    assert wp[-1][1] == pytest.approx(4.0)


def test_lane_offsets_narrow_region_gets_one_central_lane():
    assert lane_offsets_m(1.5, SPACING) == pytest.approx([0.75])
    assert lane_offsets_m(5.0, SPACING) == pytest.approx([1.0, 3.0, 4.0])


def _simulate(truth, region, start, sense_as_you_go, max_ticks=2000, step_m=0.05, **kwargs):
    """Drive a point robot along the coverer's paths, sensing a disk of radius R."""
    rows, cols = truth.shape
    if sense_as_you_go:
        known = np.full(truth.shape, UNKNOWN, np.uint8)
    else:
        known = np.where(truth, OCCUPIED, FREE).astype(np.uint8)
    yy, xx = np.mgrid[0:rows, 0:cols]
    cx, cy = (xx + 0.5) * CELL, (yy + 0.5) * CELL
    sensed = np.zeros(truth.shape, bool)

    def sense(p):
        disk = (cx - p[0]) ** 2 + (cy - p[1]) ** 2 <= R * R
        sensed[disk] = True
        if sense_as_you_go:
            known[disk] = np.where(truth[disk], OCCUPIED, FREE)

    cov = ZigzagCoverer(region, SPACING, CELL, start, **kwargs)
    pos = np.array(start, float)
    traj, targets = [pos.copy()], []
    sense(pos)
    for _ in range(max_ticks):
        path = cov.next_path(pos, known)
        if path is None:
            break
        target = cov.current_point.copy()
        row, col = math.floor(target[1] / CELL), math.floor(target[0] / CELL)
        inside = 0 <= row < rows and 0 <= col < cols
        targets.append((target, known[row, col] if inside else None))
        left = step_m
        for wp in path:
            d = float(np.hypot(*(wp - pos)))
            if d <= left:
                pos, left = wp.copy(), left - d
            else:
                pos, left = pos + (wp - pos) / d * left, 0.0
            if left <= 1e-12:
                break
        traj.append(pos.copy())
        sense(pos)
    return cov, np.array(traj), targets, sensed


@pytest.mark.parametrize("sense_as_you_go", [False, True])
def test_zigzag_around_a_box_keeps_the_pattern_and_rejoins(sense_as_you_go):
    truth = np.zeros((120, 160), bool)  # 8 m x 6 m
    truth[30:50, 60:100] = True  # box x 3..5 m, y 1.5..2.5 m, across the first lane (y = 2)
    region = Region(1.0, 1.0, 6.0, 4.0)
    cov, traj, targets, sensed = _simulate(truth, region, (1.2, 1.2), sense_as_you_go)
    assert cov.done
    # never drives into the box, never aims at a cell known to be occupied
    rows = np.floor(traj[:, 1] / CELL).astype(int)
    cols = np.floor(traj[:, 0] / CELL).astype(int)
    assert not truth[rows, cols].any()
    assert all(state != OCCUPIED for _, state in targets)
    # the lane points inside the box were skipped, and only those
    skipped = np.array(cov.skipped)
    assert len(skipped) > 0
    assert np.allclose(skipped[:, 1], 2.0)
    assert ((skipped[:, 0] >= 3.0 - 0.05) & (skipped[:, 0] <= 5.0 + 0.05)).all()
    # the lane is rejoined past the box: lane y = 2 targets on both sides of it
    lane_x = np.array([t[0] for t, _ in targets if abs(t[1] - 2.0) < 1e-9])
    assert lane_x.min() < 3.0 and lane_x.max() > 5.5
    # and the second lane is driven too
    assert any(abs(t[1] - 4.0) < 1e-9 for t, _ in targets)
    free_in_region = region.mask(truth.shape, CELL) & ~truth
    assert (sensed & free_in_region).sum() / free_in_region.sum() >= 0.95


@pytest.mark.parametrize(("sense_as_you_go", "shorter_m"), [(False, 20.0), (True, 4.0)])
def test_zigzag_defers_the_lane_pieces_behind_a_long_wall(sense_as_you_go, shorter_m):
    truth = np.zeros((240, 240), bool)  # 12 m x 12 m
    truth[10:230, 100:102] = True  # a thin wall at x = 5 m, y = 0.5 .. 11.5 m
    region = Region(0.0, 1.0, 10.0, 8.0)  # lanes y = 2, 4, 6, 8: the wall cuts every one
    runs = {}
    for defer in (None, 2 * SPACING):
        cov, traj, _, sensed = _simulate(
            truth, region, (0.2, 1.2), sense_as_you_go, max_ticks=8000, defer_detour_m=defer
        )
        assert cov.done
        rows = np.floor(traj[:, 1] / CELL).astype(int)
        cols = np.floor(traj[:, 0] / CELL).astype(int)
        assert not truth[rows, cols].any()  # never through the wall
        free = region.mask(truth.shape, CELL) & ~truth
        assert (sensed & free).sum() / free.sum() >= 0.99  # deferred pieces are covered too
        side = np.sign(traj[:, 0] - 5.05)
        crossings = int((np.diff(side[side != 0]) != 0).sum())
        length = float(np.hypot(*np.diff(traj, axis=0).T).sum())
        runs[defer] = (cov, crossings, length)
    always, deferring = runs[None], runs[2 * SPACING]
    assert always[0].deferrals == 0 and deferring[0].deferrals > 0
    assert 1 <= deferring[0].passes <= deferring[0].defer_passes
    # without deferral every lane goes round an end of the wall (measured: 79 m known map,
    # 88 m sensing as it goes); deferring, fewer times round and a shorter drive (56 m, 83 m)
    assert always[1] == 4
    assert deferring[1] < always[1]
    assert deferring[2] < always[2] - shorter_m


def test_zigzag_skips_lane_points_outside_the_world_once_the_edge_is_seen():
    truth = np.zeros((80, 80), bool)  # 4 m x 4 m world; the region sticks out east
    region = Region(0.5, 0.5, 6.0, 3.0)
    cov, traj, _, _ = _simulate(truth, region, (0.6, 0.6), sense_as_you_go=True)
    assert cov.done
    assert traj[:, 0].max() <= 4.0  # stayed in the world
    assert len(cov.skipped) > 0
    assert all(p[0] > 4.0 - 1e-9 for p in cov.skipped)


def test_seeds_are_uniform_in_region_and_deterministic():
    reg = Region(1.0, 2.0, 4.0, 3.0)
    a = sample_seeds(reg, 500, np.random.default_rng(7))
    b = sample_seeds(reg, 500, np.random.default_rng(7))
    c = sample_seeds(reg, 500, np.random.default_rng(8))
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert (a[:, 0] >= 1.0).all() and (a[:, 0] <= 5.0).all()
    assert (a[:, 1] >= 2.0).all() and (a[:, 1] <= 5.0).all()
    assert abs(a[:, 0].mean() - 3.0) < 0.2 and abs(a[:, 1].mean() - 3.5) < 0.15


def test_unexplored_estimate_counts_only_accessible_unknown_cells():
    known = np.full((80, 80), FREE, np.uint8)  # 4 m x 4 m, all explored ...
    known[:, 40:] = UNKNOWN  # ... except the east half
    known[10:30, 50:70] = OCCUPIED  # a box seen all round: x 2.5..3.5, y 0.5..1.5
    known[12:28, 52:68] = UNKNOWN  # whose inside is unknown (sealed)
    reg = Region(0.0, 0.0, 6.0, 4.0)  # 2 m of it lies outside the world
    seeds = np.array(
        [
            [1.0, 1.0],  # explored
            [3.0, 3.0],  # unknown, accessible
            [3.0, 1.0],  # unknown but sealed inside the box
            [5.0, 1.0],  # outside the world
            [2.2, 3.5],  # unknown, accessible
        ]
    )
    frac, pts = unexplored_estimate(reg, known, seeds, CELL)
    assert frac == pytest.approx(2 / 5)
    assert np.allclose(pts, [[3.0, 3.0], [2.2, 3.5]])
    frac_from, _ = unexplored_estimate(reg, known, seeds, CELL, from_xy_m=(1.0, 1.0))
    assert frac_from == pytest.approx(2 / 5)


def test_worth_covering_rule():
    kw = {"lane_width_m": 2.0, "step_m": 0.05}
    # early: 20 % of a 54 m^2 region unexplored -> cover; 5 % -> seek a fresh region
    assert worth_covering(0.2, 54.0, 400, **kw)
    assert not worth_covering(0.05, 54.0, 400, **kw)
    # late: 40 steps sweep 2 * 0.05 * 40 = 4 m^2; 5 % of 54 = 2.7 m^2 >= 0.4 -> cover
    assert worth_covering(0.05, 54.0, 40, **kw)
    # no time to reach a fresh region: any remnant is worth it; nothing left: never
    assert worth_covering(0.01, 54.0, 30, fresh_overhead_steps=50, **kw)
    assert not worth_covering(0.0, 54.0, 400, **kw)


def test_zigzag_skips_lane_points_sealed_inside_an_obstacle():
    truth = np.zeros((120, 160), bool)
    truth[26:54, 56:104] = True  # a closed hollow box around the first lane (y = 2 m) ...
    truth[30:50, 60:100] = False  # ... whose inside (x 3..5, y 1.5..2.5) is free but sealed
    region = Region(1.0, 1.0, 6.0, 4.0)
    cov, traj, targets, _ = _simulate(truth, region, (1.2, 1.2), sense_as_you_go=False)
    assert cov.done
    inside = (traj[:, 0] > 2.8) & (traj[:, 0] < 5.2) & (traj[:, 1] > 1.3) & (traj[:, 1] < 2.7)
    assert not inside.any()
    skipped = np.array(cov.skipped)
    assert ((skipped[:, 0] > 2.7) & (skipped[:, 0] < 5.3)).all()
    assert np.allclose(skipped[:, 1], 2.0)
    lane_x = np.array([t[0] for t, _ in targets if abs(t[1] - 2.0) < 1e-9])
    assert lane_x.min() < 2.7 and lane_x.max() > 5.5


def test_restart_nearest_turns_the_pattern_before_it_begins_only():
    region = Region(0.0, 0.0, 8.0, 4.0)
    cov = ZigzagCoverer(region, SPACING, CELL, (0.0, 0.0))
    first = cov.lanes[0][0].copy()
    assert first[0] < 1.0 and first[1] == pytest.approx(1.0)
    assert cov.restart_nearest(np.array([8.0, 4.0]))  # now the upper-right lane end
    assert cov.lanes[0][0][0] > 7.0 and cov.lanes[0][0][1] == pytest.approx(3.0)
    # the pattern is kept: lanes alternate direction, 2r apart
    ys = [lane[0][1] for lane in cov.lanes]
    assert ys == pytest.approx([3.0, 1.0])
    assert cov.lanes[1][0][0] < 1.0
    assert not cov.restart_nearest(np.array([8.0, 4.0]))  # already nearest
    cov.advance()
    assert not cov.restart_nearest(np.array([0.0, 0.0]))  # begun: kept


def test_lane_run_from_a_point_on_a_cell_edge_next_to_a_blocked_cell():
    """A lane point exactly on a cell edge, the lane heading into a blocked cell at once: the
    run is the point alone (it raised IndexError: world1, N = 10, seed 0, one placement)."""
    known = np.full((40, 80), FREE, dtype=np.uint8)
    known[20, 39] = OCCUPIED  # x 1.95-2.00 m, y 1.00-1.05 m: just left of the point
    cov = ZigzagCoverer(Region(0.5, 0.5, 3.0, 1.0), SPACING, CELL, (3.0, 1.0))
    cov.lanes = [np.array([[2.0, 1.0], [1.99, 1.0], [1.8, 1.0], [1.6, 1.0]])]
    path = cov.next_path((2.2, 1.0), known)
    assert path is not None and path.shape == (1, 2)
    assert path[0] == pytest.approx([2.0, 1.0])


def test_connected_components_labels_blocked_cells_or_takes_the_callers_labels():
    blocked = np.zeros((40, 40), bool)
    blocked[:, 20] = True  # a wall at x = 1.0 m, top to bottom: two components
    here, there, same_side = np.array([0.5, 1.0]), np.array([1.5, 1.0]), np.array([0.5, 1.8])
    own = ConnectedComponents(CELL)
    assert own(here, same_side, blocked) and not own(here, there, blocked)
    one_label = np.ones((40, 40), np.int32)  # a caller whose labels say all is one component
    kept = ConnectedComponents(CELL, lambda: one_label)
    assert kept(here, there, blocked)
    assert ConnectedComponents(CELL, lambda: one_label)(np.array([1.02, 1.0]), there, blocked)
