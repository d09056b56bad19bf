"""SOS navigation pieces on hand-made maps: travel, the trapped rule, masks, margins, extent."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from bullet_search.coordination.fusion import History, HistoryEntry
from bullet_search.maps.cells import FREE, OCCUPIED, UNKNOWN
from bullet_search.navigation.cell_walks import inflate, segment_blocked_m
from bullet_search.strategies.base import StrategyContext
from bullet_search.strategies.sos.dijkstra_travel import Traveller
from bullet_search.strategies.sos.extent import known_sides, open_share, side_known_mask
from bullet_search.strategies.sos.knowledge import Interference
from bullet_search.strategies.sos.margins import (
    facing_side,
    margin_ring,
    margin_strip,
    ring_order,
    strip_sweep_steps,
)
from bullet_search.strategies.sos.planning import (
    CLEAR_EXTRA_CELLS,
    AgentMasks,
    clip_to_world,
    drop_passed,
    escape_point,
    string_pull,
)
from bullet_search.strategies.sos.region import Region

CELL = 0.05
SHAPE = (200, 300)  # 10 m x 15 m


def _ctx(inflate_cells: int = 0) -> StrategyContext:
    return StrategyContext(
        n_robots=2,
        cell_m=CELL,
        grid_shape=SHAPE,
        r_cells=20.0,
        gamma=1.0,
        tau_steps=300,
        area_max_cells=13256,
        dt_s=0.1,
        max_speed_mps=0.5,
        robot_radius_m=0.15,
        inflate_cells=inflate_cells,
        waypoint_tolerance_m=0.025,
        meeting_steps=10,
        comm_range_m=1.0,
    )


def _masks_with(regions: list[Region], ctx: StrategyContext | None = None) -> AgentMasks:
    masks = AgentMasks(ctx or _ctx())
    masks.set_interference(regions, 1)
    return masks


def _traveller(ctx: StrategyContext | None = None) -> Traveller:
    return Traveller(
        ctx or _ctx(), block=4, soft_cost=40.0, trap_cost=3.0, trap_factor=1.5, trap_slack_m=5.0
    )


def _length(start, path) -> float:
    pts = np.vstack([start, path])
    return float(np.hypot(*np.diff(pts, axis=0).T).sum())


# --- travel -------------------------------------------------------------------------------------


def test_travel_goes_round_another_robots_region_when_the_detour_is_short():
    cells = np.full(SHAPE, FREE, dtype=np.uint8)
    theirs = Region(6.0, 3.0, 2.0, 4.0, owner=1)  # between start and goal, 4 m tall
    masks = _masks_with([theirs])
    start, goal = np.array([4.0, 5.0]), np.array([10.0, 5.0])
    path = _traveller().path(start, goal, cells, cells == OCCUPIED, masks, 1)
    assert path is not None and np.allclose(path[-1], goal)
    knowledge = Interference(0, masks, CELL)
    knowledge.regions = {("r",): theirs}
    knowledge.note_path(start, path)
    assert knowledge.crossings == 0  # it went round
    length = _length(start, path)
    assert 6.0 < length < 1.5 * 6.0 + 5.0  # longer than straight, but not trapped


def test_travel_crosses_only_when_trapped_and_says_so():
    cells = np.full(SHAPE, FREE, dtype=np.uint8)
    # a wall of regions from the bottom to the top edge of the world: no way round
    theirs = Region(6.0, -1.0, 2.0, 12.0, owner=1)
    masks = _masks_with([theirs])
    start, goal = np.array([4.0, 5.0]), np.array([10.0, 5.0])
    traveller = _traveller()
    path = traveller.path(start, goal, cells, cells == OCCUPIED, masks, 1)
    assert path is not None and traveller.last_trapped
    knowledge = Interference(0, masks, CELL)
    knowledge.regions = {("r",): theirs}
    knowledge.note_path(start, path)
    assert knowledge.crossings == 1 and knowledge.excused == {("r",)}
    # straight across: it crosses the 2 m band the short way
    assert _length(start, path) == pytest.approx(6.0, abs=0.3)
    # standing inside with that excuse counts as excused, not as an intrusion
    knowledge.count(np.array([7.0, 5.0]))
    assert (knowledge.excused_steps, knowledge.intrusion_steps) == (1, 0)


def test_a_robot_inside_a_region_without_excuse_is_counted():
    theirs = Region(6.0, 3.0, 2.0, 4.0, owner=1)
    knowledge = Interference(0, _masks_with([theirs]), CELL)
    knowledge.regions = {("r",): theirs}
    knowledge.count(np.array([7.0, 5.0]))
    knowledge.count(np.array([1.0, 1.0]))
    assert (knowledge.excused_steps, knowledge.intrusion_steps) == (0, 1)


def test_learning_excuses_the_regions_the_robot_stands_in():
    theirs = HistoryEntry.region(1, (6.0, 3.0), 2.0, 4.0, 1, kind="meeting")
    history = History([theirs])
    masks = AgentMasks(_ctx())
    knowledge = Interference(0, masks, CELL)
    knowledge.learn(history)
    knowledge.refresh(np.array([7.0, 5.0]))  # it was standing in it when it learnt of it
    assert masks.z.any() and len(knowledge.excused) == 1
    knowledge.count(np.array([7.0, 4.0]))
    assert knowledge.excused_steps == 1 and knowledge.intrusion_steps == 0


def test_travel_avoids_known_obstacles_with_the_body_clearance():
    ctx = _ctx(inflate_cells=4)
    cells = np.full(SHAPE, UNKNOWN, dtype=np.uint8)
    cells[:150, 140:150] = OCCUPIED  # a wall from the bottom, open above y = 7.5 m
    masks = AgentMasks(ctx)
    hard = masks.hard(cells, 1)
    clear = masks.clear(cells, 1)
    start, goal = np.array([5.0, 2.0]), np.array([10.0, 2.0])
    path = _traveller(ctx).path(start, goal, cells, hard, masks, 0, clear)
    pts = np.vstack([start, path])
    assert not any(
        segment_blocked_m(a, b, hard, CELL) for a, b in zip(pts[:-1], pts[1:], strict=False)
    )
    assert pts[:, 1].max() > 7.5  # round the top of the wall


def test_incremental_masks_equal_full_inflation():
    ctx = _ctx(inflate_cells=4)
    masks = AgentMasks(ctx)
    cells = np.zeros(SHAPE, dtype=np.uint8)
    rng = np.random.default_rng(1)
    for revision in range(12):
        for _ in range(int(rng.integers(0, 4))):
            r, c = int(rng.integers(0, SHAPE[0])), int(rng.integers(0, SHAPE[1]))
            cells[r : r + 3, c : c + 5] = OCCUPIED
        occ = cells == OCCUPIED
        assert np.array_equal(masks.hard(cells, revision), inflate(occ, 4))
        assert np.array_equal(masks.clear(cells, revision), inflate(occ, 4 + CLEAR_EXTRA_CELLS))


def test_string_pull_keeps_line_of_sight_and_shortens():
    avoid = np.zeros(SHAPE, dtype=bool)
    avoid[40:70, 100:110] = True  # a block x 5-5.5, y 2-3.5 m: on the line y = 3
    start = np.array([4.0, 3.0])
    staircase = np.array(
        [[4.0 + 0.2 * k, 3.0 + 0.25 * k] for k in range(14)]
        + [[7.0 + 0.2 * k, 6.5 - 0.25 * k] for k in range(1, 15)]
    )
    assert not any(
        segment_blocked_m(a, b, avoid, CELL)
        for a, b in zip(staircase[:-1], staircase[1:], strict=False)
    )
    pulled = string_pull(start, staircase, avoid, CELL)
    assert len(pulled) < len(staircase) and np.allclose(pulled[-1], staircase[-1])
    assert len(pulled) >= 2  # the goal (9.8, 3) is not in sight from the start
    pts = np.vstack([start, pulled])
    assert not any(
        segment_blocked_m(a, b, avoid, CELL) for a, b in zip(pts[:-1], pts[1:], strict=False)
    )


def test_drop_passed_and_clip_to_world():
    path = np.array([[1.0, 0.0], [1.0, 3.0], [4.0, 3.0]])
    assert len(drop_passed(path, np.array([0.0, 0.0]))) == 3  # not there yet
    assert np.allclose(drop_passed(path, np.array([1.1, 1.5]))[0], [1.0, 3.0])  # cut corner
    assert len(drop_passed(path, np.array([3.0, 0.5]))) == 3  # far off the next leg
    clipped = clip_to_world(np.array([[-1.0, 5.0], [20.0, 12.0]]), SHAPE, CELL, 0.225)
    assert clipped.tolist() == [[0.225, 5.0], [14.775, 9.775]]
    # only along the sides the robot has sensed (south, north, west, east): here west, north
    pts = np.array([[-1.0, -2.0], [20.0, 12.0]])
    some = clip_to_world(pts, SHAPE, CELL, 0.225, (False, True, True, False))
    assert some.tolist() == [[0.225, -2.0], [20.0, 9.775]]
    many = clip_to_world(np.repeat(pts, 20, axis=0), SHAPE, CELL, 0.225, (False, True, True, False))
    assert many[::20].tolist() == some.tolist()  # the long-path branch: the same values


def test_drop_passed_keeps_a_corner_while_the_short_cut_runs_into_a_wall():
    # a wall x in [9.1, 9.3], y up to 10 m; the path turns round its north end and heads west
    blocked = np.zeros((240, 300), dtype=bool)
    blocked[:200, 182:186] = True
    path = np.array([[9.325, 10.075], [0.025, 9.309]])
    robot = np.array([9.301, 9.786])  # 0.29 m below the corner: within 0.3 m of the next leg
    assert len(drop_passed(path, robot)) == 1  # geometry alone drops the corner
    kept = drop_passed(path, robot, blocked=blocked, cell_m=CELL)
    assert np.allclose(kept, path)  # the leg robot -> (0.025, 9.309) would enter the wall
    assert len(drop_passed(path, np.array([9.0, 10.3]), blocked=blocked, cell_m=CELL)) == 1


def test_drop_passed_keeps_a_corner_while_the_short_cut_enters_another_robots_region():
    # world3, N = 8, seed 31, robot 7: its path turned round the south-west corner (6.2, 21.5)
    # of robot 1's region and went north along its west side; 0.25 m short of the corner the
    # corner was dropped and the cut ran 0.2 m inside the region (73 steps of intrusion)
    soft = np.zeros((600, 480), dtype=bool)
    soft[430:510, 124:394] = True  # the region: x 6.2-19.7 m, y 21.5-25.5 m
    path = np.array([[6.18, 21.48], [6.18, 25.52], [15.71, 29.98]])
    robot = np.array([6.43, 21.49])  # 0.25 m east of the leg north, just past the corner
    assert len(drop_passed(path, robot)) == 2  # geometry alone drops the corner
    free = np.zeros_like(soft)
    assert len(drop_passed(path, robot, blocked=free, cell_m=CELL, soft=soft)) == 3  # kept
    # standing inside the region (leaving it, excused) the cut is allowed; so is it with no
    # region known, and the corner goes once the robot is there
    inside = np.array([6.25, 21.55])
    assert len(drop_passed(path, inside, blocked=free, cell_m=CELL, soft=soft)) == 2
    assert len(drop_passed(path, robot, blocked=free, cell_m=CELL, soft=free)) == 2
    assert len(drop_passed(path, np.array([6.18, 21.5]), blocked=free, cell_m=CELL, soft=soft)) == 2


def test_escape_point_is_clear_reachable_and_not_too_near():
    occ = np.zeros(SHAPE, dtype=bool)
    occ[100:140, 100:140] = True  # a 2 m box with its west face at x = 5 m
    clear = inflate(occ, 6)
    start = np.array([4.85, 6.0])  # 0.15 m from the face: inside the clearance
    point = escape_point(start, None, occ, clear, CELL, min_m=0.075)
    assert (
        point is not None
        and point[0] < 4.7
        and not clear[int(point[1] / CELL), int(point[0] / CELL)]
    )


def test_escape_point_ahead_of_the_robot_comes_first():
    occ = np.zeros(SHAPE, dtype=bool)
    occ[100:140, 100:140] = True  # the 2 m box, west face at x = 5 m, south face at y = 5 m
    clear = inflate(occ, 6)
    start = np.array([4.8, 4.92])  # in the clearance by the box's south-west corner
    behind = escape_point(start, None, occ, clear, CELL, min_m=0.075)
    assert behind is not None
    for heading in (math.pi / 2, -math.pi / 2, math.pi):  # north, south, west
        point = escape_point(start, None, occ, clear, CELL, min_m=0.075, heading_rad=heading)
        assert point is not None and not clear[int(point[1] / CELL), int(point[0] / CELL)]
        forward = (point - start) @ np.array([math.cos(heading), math.sin(heading)])
        assert forward >= 0.0
    # facing the west face, nothing within reach ahead is clear: a point behind after all
    facing = escape_point(
        np.array([4.85, 6.0]), None, occ, clear, CELL, min_m=0.075, heading_rad=0.0
    )
    assert facing is not None and facing[0] < 4.7
    # without a heading the nearest clear point, wherever it lies
    nearest = escape_point(start, None, occ, clear, CELL, min_m=0.075)
    assert np.allclose(nearest, behind)


# --- margins and extent ---------------------------------------------------------------------------


def test_margin_strip_faces_the_direction_and_has_width_m():
    region = Region(2.0, 3.0, 6.0, 4.0, owner=3, assigned_step=10)
    assert facing_side(np.array([0.9, 0.2])) == "east"
    assert facing_side(np.array([-0.1, -1.0])) == "south"
    east = margin_strip(region, "east", 2.0)
    assert east.bounds_m == (8.0, 3.0, 10.0, 7.0) and east.owner == 3
    south = margin_strip(region, "south", 2.0)
    assert south.bounds_m == (2.0, 1.0, 8.0, 3.0)
    # sweeping 8 m² with lanes 2 m apart at 0.05 m per step: 80 steps, half of it unknown: 40
    assert strip_sweep_steps(east, 0.5, 2.0, 0.05) == pytest.approx(40.0)


def test_margin_ring_tiles_the_grown_region_and_is_swept_round_to_the_facing_side():
    region = Region(2.0, 3.0, 6.0, 4.0, owner=3, assigned_step=10)
    ring = margin_ring(region, 2.0)
    assert ring["east"].bounds_m == (8.0, 1.0, 10.0, 9.0)  # corners in the east and west pieces
    assert ring["west"].bounds_m == (0.0, 1.0, 2.0, 9.0)
    assert ring["north"].bounds_m == (2.0, 7.0, 8.0, 9.0)
    assert ring["south"].bounds_m == (2.0, 1.0, 8.0, 3.0)
    # eq. 10's M_i: (w + 2m)(h + 2m) - w h, no piece overlapping another
    assert sum(p.area_m2 for p in ring.values()) == pytest.approx(10.0 * 8.0 - 6.0 * 4.0)
    assert all(p.owner == 3 and p.assigned_step == 10 for p in ring.values())
    # a robot at the region's north-west corner, fresh region to the east: from the nearest
    # piece (north: 0 m, before west by the sides' order) round the way that ends in the east
    assert ring_order(ring, np.array([2.0, 7.0]), "east") == ["north", "west", "south", "east"]
    # near the south-east corner, heading north: east first, on round to the north
    assert ring_order(ring, np.array([8.5, 2.5]), "north") == ["east", "south", "west", "north"]
    # nearest piece opposite the facing side: the nearer of the two others next, then it
    assert ring_order(ring, np.array([9.0, 5.0]), "west") == ["east", "north", "south", "west"]
    # pieces left out (e.g. under another robot's region) are skipped in the same order
    three = {k: v for k, v in ring.items() if k != "west"}
    assert ring_order(three, np.array([2.0, 7.0]), "east") == ["north", "south", "east"]


def test_known_sides_and_the_side_mask():
    known = np.zeros(SHAPE, dtype=bool)
    known[0, 50:60] = True  # a piece of the south edge was sensed
    assert known_sides(known) == (True, False, False, False)
    mask = side_known_mask(known)
    assert mask[0].all() and not mask[-1].any()
    assert side_known_mask(known, extent_known=True)[:, -1].all()


def test_open_share_counts_unknown_cells_and_unsensed_outside():
    cells = np.full(SHAPE, UNKNOWN, dtype=np.uint8)
    region = Region(-2.0, 1.0, 4.0, 2.0)  # half beyond the west edge x = 0
    # nothing sensed: all of it may still be worth covering
    assert open_share(region, cells, CELL, (False,) * 4) == pytest.approx(1.0)
    # west side sensed: the outside half is outside the world
    assert open_share(region, cells, CELL, (False, False, True, False)) == pytest.approx(0.5)
    cells[20:60, 0:40] = FREE  # the inside half explored
    assert open_share(region, cells, CELL, (False, False, True, False)) == pytest.approx(0.0)


def test_the_bullet_context_adds_clearance_only_with_a_body():
    grid_masks = AgentMasks(_ctx(0))
    cells = np.zeros(SHAPE, dtype=np.uint8)
    cells[50, 50] = OCCUPIED
    assert grid_masks.clear(cells, 1).sum() == 1  # point robots: the cell itself
    body = AgentMasks(replace(_ctx(0), inflate_cells=2))
    assert body.clear(cells, 1).sum() > body.hard(cells, 1).sum() > 1


def _navigator(ctx: StrategyContext | None = None):
    from bullet_search.strategies.sos.sos_params import SOSParams
    from bullet_search.strategies.sos.travel import Navigator

    ctx = ctx or _ctx()
    masks = AgentMasks(ctx)
    return Navigator(ctx, SOSParams(), masks, Interference(0, masks, CELL))


def test_travel_takes_the_shorter_way_round_a_wall_and_keeps_it_on_a_re_plan():
    from bullet_search.navigation.soft_bug import soft_aware_path

    blocked = np.zeros(SHAPE, dtype=bool)
    blocked[10:180, 100:102] = True  # a wall at x = 5 m from y = 0.5 to 9 m
    soft = np.zeros(SHAPE, dtype=bool)
    nav = _navigator()
    start, goal = np.array([4.0, 2.0]), np.array([6.0, 2.0])  # round the south end: short
    result = nav.sides.shortest(start, goal, blocked, soft)
    assert result is not None and result.reached
    lengths = [
        soft_aware_path(start, goal, blocked, soft, CELL, 12_000, outside_blocked=True, side=s)
        for s in ("auto", "left", "right")
    ]
    assert result.length_m == pytest.approx(min(r.length_m for r in lengths if r.reached))
    assert result.path_m[:, 1].min() < 0.5 and result.length_m < 6.0  # under the wall's end
    side = nav.sides.last
    assert side is not None and np.array_equal(side[0], goal)
    # a re-plan a little further on keeps that side
    again = nav.sides.shortest(np.array([4.5, 1.0]), goal, blocked, soft)
    assert again is not None and nav.sides.last is not None and nav.sides.last[1] == side[1]
