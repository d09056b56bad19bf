"""The paper's SOS rules one by one, on known geometry (docs/paper-map.md, the SOS rows)."""

from __future__ import annotations

import numpy as np
import pytest

from bullet_search.maps.cells import FREE, OCCUPIED, UNKNOWN
from bullet_search.maps.occupancy import OccupancyMap
from bullet_search.navigation.cell_walks import polyline_blocked_m
from bullet_search.navigation.zigzag_hooks import BugDetour
from bullet_search.strategies.base import RobotView
from bullet_search.strategies.registry import default_registry
from bullet_search.strategies.sos import SOSPlusStrategy, SOSStrategy
from bullet_search.strategies.sos.coverer import SOS_DETOUR, SOSCoverer
from bullet_search.strategies.sos.fresh import FreshPlanner
from bullet_search.strategies.sos.phases import Phase
from bullet_search.strategies.sos.placement import PlacementRequest, fresh_region
from bullet_search.strategies.sos.planning import AgentMasks
from bullet_search.strategies.sos.region import Region
from bullet_search.strategies.sos.sos_params import SOSParams, sos_params
from tests.strategies.helpers import make_context

CELL = 0.05
SHAPE = (200, 300)  # 10 m x 15 m


def _ctx(strategy=SOSStrategy, **params):
    return make_context(SHAPE, 2, 300, 13256, CELL, strategy, **params)


def _view(xy, cells: np.ndarray, step: int = 5) -> RobotView:
    occ = OccupancyMap(SHAPE, CELL)
    occ.replace(cells)
    return RobotView(0, step, np.array([xy[0], xy[1], 0.0]), occ)


def _agent(regions: list[Region], **params):
    strategy = SOSStrategy(_ctx(**params), np.random.default_rng(0))
    agent = strategy.make_agent(0)
    agent.knowledge.regions = {("r", i): r for i, r in enumerate(regions)}
    agent.knowledge.version = 1
    agent.masks.set_interference(regions, 1)
    return agent


def _length(start, path) -> float:
    pts = np.vstack([start, path])
    return float(np.hypot(*np.diff(pts, axis=0).T).sum())


# --- parameters: the paper by default ---------------------------------------------------------


def test_defaults_are_the_papers_rules():
    p = SOSParams()
    assert (p.world_extent, p.reassign, p.travel) == ("sensed", "fresh", "bug")
    assert (p.fresh_reach_share, p.margin_layout) == (1.0, "own")
    params, margin_m = sos_params(_ctx())
    assert params.travel == "bug" and margin_m == pytest.approx(2.0)  # m = 2r
    assert SOSStrategy(_ctx(), np.random.default_rng(0)).separation_m == pytest.approx(4.0)
    shared = SOSStrategy(_ctx(margin_layout="shared"), np.random.default_rng(0))
    assert shared.separation_m == pytest.approx(2.0)


# --- travel: straight lines, Distance Bug round obstacles and B, crossed only when trapped ------


def test_travel_is_a_straight_line_when_nothing_is_in_the_way():
    agent = _agent([])
    cells = np.full(SHAPE, UNKNOWN, dtype=np.uint8)
    view = _view((2.0, 5.0), cells)
    path = agent.nav.follow(view, np.array([12.0, 5.0]))
    assert path is not None and len(path) == 1 and np.allclose(path[-1], [12.0, 5.0])
    assert agent.nav.trapped_crossings == 0


def test_travel_goes_round_another_robots_region_with_distance_bug():
    theirs = Region(6.0, 3.0, 2.0, 4.0, owner=1)  # 2 m x 4 m across the straight line
    agent = _agent([theirs])
    cells = np.full(SHAPE, UNKNOWN, dtype=np.uint8)
    start, goal = np.array([4.0, 5.0]), np.array([10.0, 5.0])
    path = agent.nav.follow(_view(start, cells), goal)
    assert path is not None and np.allclose(path[-1], goal)
    mask = theirs.mask(SHAPE, CELL)
    assert not polyline_blocked_m(np.vstack([start, path]), mask, CELL)  # never enters Z
    assert agent.nav.trapped_crossings == 0
    # round the 4 m tall region: at least the way over its nearer corner and back down
    assert _length(start, path) > 2 * np.hypot(2.0, 2.0) + 2.0 - 0.2


def test_explored_cells_are_soft_obstacles_too_but_the_robots_own_part_is_not():
    # B = C U Z: a patch explored by others (not connected to where the robot stands) is
    # avoided; the explored area around the robot is its own and it leaves it freely
    agent = _agent([])
    cells = np.full(SHAPE, UNKNOWN, dtype=np.uint8)
    cells[90:110, 30:50] = FREE  # around the robot at (2, 5)
    cells[60:140, 120:160] = FREE  # 6-8 m x 3-7 m explored, across the line
    start, goal = np.array([2.0, 5.0]), np.array([12.0, 5.0])
    path = agent.nav.follow(_view(start, cells), goal)
    explored = np.zeros(SHAPE, dtype=bool)
    explored[60:140, 120:160] = True
    assert path is not None and np.allclose(path[-1], goal)
    assert not polyline_blocked_m(np.vstack([start, path]), explored, CELL)
    assert agent.nav.trapped_crossings == 0


def test_travel_crosses_b_only_when_trapped_and_counts_it():
    theirs = Region(6.0, -1.0, 2.0, 12.0, owner=1)  # wall to wall: no way round
    agent = _agent([theirs])
    cells = np.full(SHAPE, UNKNOWN, dtype=np.uint8)
    start, goal = np.array([4.0, 5.0]), np.array([10.0, 5.0])
    path = agent.nav.follow(_view(start, cells), goal)
    assert path is not None and np.allclose(path[-1], goal)
    assert agent.nav.trapped_crossings == 1
    assert _length(start, path) == pytest.approx(6.0, abs=0.3)  # straight across


def test_travel_repairs_its_path_round_a_newly_sensed_obstacle():
    # the way round another robot's region, then a box sensed across its first leg: the robot
    # goes round the box to the path's next corner and keeps the rest of the path (a whole
    # re-plan would start again with motion-to-goal: Navigator._repair)
    agent, view, theirs, old = _round_their_region()
    cells, start, goal = view.map.cells, view.xy_m, np.array([10.0, 5.0])
    assert len(old) == 3 and agent.nav.repairs == 0
    assert polyline_blocked_m(np.vstack([start, old[:1]]), _box_mask(), CELL)  # box on leg 1
    cells = cells.copy()
    cells[_box_mask()] = OCCUPIED  # 0.35 m square round (4.99, 3.99), on the first leg
    view.map.replace(cells)
    new = agent.nav.follow(view, goal)
    assert new is not None and agent.nav.repairs == 1
    assert np.allclose(new[-2:], old[-2:])  # the old path from its corner on
    hard = agent.masks.hard(view.map.cells, view.map.obstacle_revision)
    assert not polyline_blocked_m(np.vstack([start, new]), hard, CELL)
    assert not polyline_blocked_m(np.vstack([start, new]), theirs.mask(SHAPE, CELL), CELL)
    assert _length(start, new) <= _length(start, old) + 2 * agent.ctx.r_m


def test_travel_plans_again_when_the_repair_would_be_a_long_way_round():
    # a wall sensed across the first leg that reaches far beyond the corner the path led to:
    # rejoining the old path would take more than 2r extra, so the whole way is planned again
    agent, view, _, _ = _round_their_region()
    start, goal = view.xy_m, np.array([10.0, 5.0])
    cells = view.map.cells.copy()
    cells[0:150, 95:101] = OCCUPIED  # x 4.75-5.05 m, y 0-7.5 m: the way south is shut
    view.map.replace(cells)
    new = agent.nav.follow(view, goal)
    assert new is not None and agent.nav.repairs == 0
    hard = agent.masks.hard(view.map.cells, view.map.obstacle_revision)
    assert not polyline_blocked_m(np.vstack([start, new]), hard, CELL)
    assert np.allclose(new[-1], goal)


def _round_their_region():
    """An agent whose travel from (4, 5) to (10, 5) goes round another robot's region."""
    theirs = Region(6.0, 3.0, 2.0, 4.0, owner=1)
    agent = _agent([theirs])
    view = _view((4.0, 5.0), np.full(SHAPE, UNKNOWN, dtype=np.uint8))
    old = agent.nav.follow(view, np.array([10.0, 5.0]))
    assert old is not None
    return agent, view, theirs, old


def _box_mask() -> np.ndarray:
    mask = np.zeros(SHAPE, dtype=bool)
    mask[77:84, 97:104] = True
    return mask


def test_travel_dijkstra_variant_keeps_the_old_planner():
    theirs = Region(6.0, 3.0, 2.0, 4.0, owner=1)
    agent = _agent([theirs], travel="dijkstra")
    cells = np.full(SHAPE, FREE, dtype=np.uint8)
    path = agent.nav.follow(_view((4.0, 5.0), cells), np.array([10.0, 5.0]))
    assert path is not None and agent.nav.trapped_crossings == 0 and not agent.nav.bug


# --- the zigzag's detours: a leg into a newly sensed wall is re-planned at once ----------------


def test_a_cached_detour_leg_blocked_by_a_newly_sensed_wall_is_replanned():
    blocked = np.zeros(SHAPE, dtype=bool)
    blocked[80:120, 100:104] = True  # a box between robot and target
    detour = BugDetour(CELL, 3_000, SOS_DETOUR)
    pos, target = np.array([3.0, 5.0]), np.array([8.0, 5.0])
    first = detour.path(pos, target, blocked, (0, 0))
    assert first is not None and detour.active_for((0, 0))
    # a thin wall appears across the first leg (its cells were unknown when it was planned)
    seen = blocked.copy()
    a, b = pos, first[0]
    for t in np.linspace(0.3, 0.7, 20):
        p = a + t * (b - a)
        seen[int(p[1] / CELL) - 2 : int(p[1] / CELL) + 3, int(p[0] / CELL)] = True
    again = detour.path(pos, target, seen, (0, 0))
    assert detour.replans == 1
    assert again is not None and not polyline_blocked_m(np.vstack([pos, again[:1]]), seen, CELL)


def test_the_first_step_without_progress_replans():
    agent = _agent([])
    cells = np.full(SHAPE, UNKNOWN, dtype=np.uint8)
    occ = OccupancyMap(SHAPE, CELL)
    occ.replace(cells)
    pose = np.array([2.0, 5.0, 0.0])
    agent.act(RobotView(0, 0, pose, occ))
    agent.act(RobotView(0, 1, pose + [0.05, 0.0, 0.0], occ))  # moved one cell
    assert agent.no_progress_replans == 0
    agent.act(RobotView(0, 2, pose + [0.05, 0.0, 0.0], occ))  # did not move
    assert agent.no_progress_replans == 1 and agent.stuck == 0
    agent.act(RobotView(0, 3, pose + [0.05, 0.0, 0.0], occ))  # once per episode
    assert agent.no_progress_replans == 1


# --- fresh regions (the X_3 case) and margins ---------------------------------------------------


def test_a_fresh_region_lies_in_the_complement_of_b():
    # everything within 6 m west of x = 8 explored: the nearest candidates would be mostly
    # explored; with max_bad_share the fresh region is at least 90 % unexplored
    soft = np.zeros(SHAPE, dtype=bool)
    soft[:, :160] = True
    robot = np.array([7.5, 5.0])
    ask = PlacementRequest(robot, 4.0, 2.0, 1.0, soft, None, [], CELL)
    near = fresh_region(ask, direction=np.array([1.0, 0]))
    clean = fresh_region(ask, direction=np.array([1.0, 0]), max_bad_share=0.1)
    assert soft[clean.mask(SHAPE, CELL)].mean() <= 0.1 + 1e-9
    assert clean.x_m >= near.x_m


def test_a_fresh_region_is_one_margin_from_the_robots_own_region_two_from_others():
    soft = np.zeros(SHAPE, dtype=bool)
    own = Region(2.0, 3.0, 4.0, 4.0, owner=0)
    other = Region(2.0, 0.0, 4.0, 1.0, owner=1)
    robot = np.array([5.5, 5.0])
    reg = fresh_region(
        # separation 2m = 4 m from others (margin_layout="own")
        PlacementRequest(robot, 4.0, 4.0, 1.0, soft, None, [other], CELL),
        direction=np.array([1.0, 0.0]),
        own=[own],
        own_gap_m=2.0,
    )
    assert reg.separation_m(own) >= 2.0 - 1e-9 and reg.separation_m(other) >= 4.0 - 1e-9
    assert reg.separation_m(own) < 4.0  # one margin only: the strip between is the path


def test_the_margin_is_explored_only_when_the_region_was_partly_inaccessible():
    ctx = _ctx()
    planner = FreshPlanner(SOSStrategy(ctx, np.random.default_rng(0)).robot_setup(0))
    margin_m = planner.margin_m
    region = Region(2.0, 2.0, 4.0, 4.0, owner=0)
    cells = np.full(SHAPE, UNKNOWN, dtype=np.uint8)
    cells[40:120, 40:120] = FREE  # the region explored; its margins still unknown
    view = _view((5.5, 4.0), cells)
    east = np.array([1.0, 0.0])
    strips, steps = planner.margin_for(view, 0, region, east, [], partly_inaccessible=True)
    # the whole ring (III-E "explores it entirely"), ending with the east side facing the
    # fresh region; the robot at (5.5, 4) is nearest the east piece, so it starts beside it
    sides = [(s.x_m, s.y_m, s.width_m, s.height_m) for s in strips]
    m = margin_m
    assert sides == [
        pytest.approx((2.0, 6.0, 4.0, m)),  # north
        pytest.approx((2.0 - m, 2.0 - m, m, 4.0 + 2 * m)),  # west
        pytest.approx((2.0, 2.0 - m, 4.0, m)),  # south
        pytest.approx((6.0, 2.0 - m, m, 4.0 + 2 * m)),  # east, facing the fresh region
    ]
    assert 0 < steps <= planner.tau0(5) + 1e-9
    none, zero = planner.margin_for(view, 0, region, east, [], partly_inaccessible=False)
    assert none == () and zero == 0.0
    # a region of Z over the west piece: that piece is left out, the rest kept in ring order
    z = Region(2.0 - m - 1.0, 3.0, 1.5, 1.0, owner=1)
    strips, _ = planner.margin_for(view, 0, region, east, [z], partly_inaccessible=True)
    assert [s.x_m for s in strips] == pytest.approx([2.0, 2.0, 6.0])  # north, south, east


def test_the_strip_variant_explores_only_the_side_facing_the_fresh_region():
    ctx = _ctx(margin_sweep="strip")
    planner = FreshPlanner(SOSStrategy(ctx, np.random.default_rng(0)).robot_setup(0))
    margin_m = planner.margin_m
    region = Region(2.0, 2.0, 4.0, 4.0, owner=0)
    cells = np.full(SHAPE, UNKNOWN, dtype=np.uint8)
    cells[40:120, 40:120] = FREE
    view = _view((5.5, 4.0), cells)
    strips, steps = planner.margin_for(view, 0, region, np.array([1.0, 0.0]), [], True)
    assert len(strips) == 1 and strips[0].x_m == pytest.approx(6.0)  # the east side, width m
    assert strips[0].width_m == pytest.approx(margin_m) and strips[0].height_m == 4.0
    assert 0 < steps <= planner.tau0(5) + 1e-9


# --- sos-plus: the variants bundled, still overridable ------------------------------------------


def test_sos_plus_bundles_the_variants_and_param_still_overrides():
    assert default_registry().get("sos-plus") is SOSPlusStrategy
    plus = SOSPlusStrategy(_ctx(SOSPlusStrategy), np.random.default_rng(0))
    assert (plus.params.world_extent, plus.params.reassign) == ("map", "keep")
    assert (plus.params.travel, plus.params.margin_layout) == ("dijkstra", "shared")
    assert plus.separation_m == pytest.approx(2.0)
    mine = SOSPlusStrategy(_ctx(SOSPlusStrategy, travel="bug"), np.random.default_rng(0))
    assert mine.params.travel == "bug" and mine.params.reassign == "keep"


def test_the_lane_run_is_rebuilt_when_the_obstacles_change():
    ctx = _ctx()
    masks = AgentMasks(ctx)
    region = Region(2.0, 2.0, 8.0, 2.0, owner=0)
    cov = SOSCoverer(region, 2.0, CELL, np.array([2.0, 2.0]), masks)
    cells = np.full(SHAPE, UNKNOWN, dtype=np.uint8)
    cov.use(cells, 0, (False,) * 4)
    pos = np.array([2.3, 3.0])
    run = cov.next_path(pos, cells)
    assert run is not None and run[-1][0] > 9.0  # the whole first lane (y = 3 m) at once
    assert cov.next_path(pos, cells) is run  # cached while nothing changed
    cells = cells.copy()
    cells[55:65, 120:125] = OCCUPIED  # a post on the lane at x = 6 m, sensed
    cov.use(cells, 1, (False,) * 4)
    rebuilt = cov.next_path(pos, cells)
    assert rebuilt is not run and rebuilt[-1][0] < 6.0  # stops short of the post


def test_lanes_are_moved_r_inside_a_sensed_side_and_lanes_beyond_it_are_left():
    """A region sticking out of the world (10 m x 15 m grid, r = 1 m): once the east and north
    sides are sensed, the lane beyond the north wall by less than 5r/4 runs r inside it (less
    two cells), lane ends beyond the east wall stop r inside it, and the lane far beyond the
    wall keeps its place (it is skipped as outside)."""
    ctx = _ctx()
    masks = AgentMasks(ctx)
    region = Region(10.0, 5.0, 8.0, 6.0, owner=0)  # x 10-18 (world 15 wide), y 5-11 (10 high)
    cov = SOSCoverer(region, 2.0, CELL, np.array([10.0, 5.0]), masks)
    lanes_y = [float(lane[0, 1]) for lane in cov.zigzag.lanes]
    assert lanes_y == pytest.approx([6.0, 8.0, 10.0])
    cells = np.full(SHAPE, UNKNOWN, dtype=np.uint8)
    cov.use(cells, 0, (False,) * 4)  # nothing sensed yet: the lanes stay
    assert [float(lane[0, 1]) for lane in cov.zigzag.lanes] == pytest.approx(lanes_y)
    cov.use(cells, 0, (False, True, False, True))  # north and east sensed
    reach = 1.0 - 2 * CELL
    lanes = cov.zigzag.lanes
    assert float(lanes[0][0, 1]) == pytest.approx(6.0) and float(lanes[1][0, 1]) == 8.0
    assert np.allclose(lanes[2][:, 1], 10.0 - reach)  # 10 m lane: 0 m beyond, moved in
    for lane in lanes:
        assert lane[:, 0].max() == pytest.approx(15.0 - reach)  # ends r inside the east wall
        assert (np.hypot(*np.diff(lane, axis=0).T) > 0).all()  # no repeated points
    far = SOSCoverer(Region(2.0, 9.0, 8.0, 4.0, owner=0), 2.0, CELL, np.array([2.0, 9.0]), masks)
    far.use(cells, 0, (False, True, False, False))
    assert [float(lane[0, 1]) for lane in far.zigzag.lanes] == pytest.approx([10.0 - reach, 12.0])


def test_a_lane_point_not_approached_for_four_stuck_periods_is_given_up():
    # the robot swings 1 m to and fro (it moves, so the no-progress rule never fires) and gets
    # no nearer to its pending lane point: after 4 x stuck_steps = 40 steps the point is skipped
    agent = _agent([], stuck_steps=10)
    occ = OccupancyMap(SHAPE, CELL)
    occ.replace(np.full(SHAPE, UNKNOWN, dtype=np.uint8))
    pose = np.array([2.0, 5.0, 0.0])
    agent.act(RobotView(0, 0, pose, occ))
    agent.phase = Phase.COVER
    assert agent.coverer is not None
    key = agent.coverer.zigzag.key
    point = agent.coverer.zigzag.current_point.copy()
    far = point + np.array([0.0, 3.0])  # 3 m from the point, swinging along x
    for step in range(1, 45):
        xy = far + np.array([0.5 if step % 2 else -0.5, 0.0])
        agent.phase = Phase.COVER
        agent.watch.watch_target(
            RobotView(0, step, np.array([xy[0], xy[1], 0.0]), occ), agent.coverer
        )
        if step < 41:
            assert agent.coverer.zigzag.key == key and agent.stuck == 0, step
    assert agent.stuck == 1 and agent.coverer.zigzag.key != key


# --- roaming (a phase the paper does not describe): frontier goals by information gain ---------


def _roam_goal(**params) -> np.ndarray:
    """The first goal of a roaming robot at (5, 5) facing east: known free ground with a 2 x 2
    block unknown pocket 0.4-0.8 m to its north-east and the unknown beyond x = 6.2 m."""
    agent = _agent([], **params)
    cells = np.full(SHAPE, FREE, dtype=np.uint8)
    cells[108:116, 108:116] = UNKNOWN  # the pocket: x, y 5.4-5.8 m (64 cells)
    cells[:, 124:] = UNKNOWN  # the unknown: x >= 6.2 m
    agent._start_roam()
    action = agent._roam(_view((5.0, 5.0), cells))
    assert agent.phase is Phase.ROAM and agent.roamer.goal_m is not None, action
    return agent.roamer.goal_m


def test_a_roaming_robot_heads_for_the_most_unknown_not_the_nearest_frontier():
    goal = _roam_goal()  # the defaults: information gain, as ARS
    assert goal[0] > 6.2  # into the unknown, past its edge at x = 6.2 m
    nearest = _roam_goal(selection="nearest", replan_steps=30)
    assert 5.2 <= nearest[0] <= 6.0 and 5.2 <= nearest[1] <= 6.0  # the pocket's edge
