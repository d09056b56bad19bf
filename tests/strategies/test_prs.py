"""PRS: the schedule t_r = 2a + b, the rendezvous point, turning back in time, dropping a member
that misses the rendezvous, and an end-to-end run whose interrupted time is measured."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bullet_search.backends import make_backend
from bullet_search.config import RunConfig
from bullet_search.coordination.fusion import History
from bullet_search.coordination.meetings import Meeting
from bullet_search.coordination.sectors import Sector
from bullet_search.maps.cells import FREE, OCCUPIED, UNKNOWN
from bullet_search.maps.occupancy import OccupancyMap
from bullet_search.navigation.planner import NavGrid, shortest_paths
from bullet_search.simulation.loop import Simulation
from bullet_search.simulation.run import run
from bullet_search.strategies.base import FollowPath, Idle, RobotView, StrategyContext
from bullet_search.strategies.prs import PRSAgent, PRSStrategy
from bullet_search.strategies.prs_schedule import (
    Rendezvous,
    rendezvous_interval_steps,
    rendezvous_point,
    rendezvous_time_steps,
    return_steps_needed,
    travel_steps,
)
from bullet_search.strategies.registry import default_registry
from bullet_search.world.model import Box, StartArea, World
from tests.strategies.helpers import make_context

CELL_M = 0.05
SHAPE = (120, 200)  # 6 m x 10 m


def _ctx(n_robots: int = 3, tau: int = 2000, **params) -> StrategyContext:
    return make_context(SHAPE, n_robots, tau, 5257, CELL_M, PRSStrategy, **params)


def _view(robot_id: int, step: int, xy, cells: OccupancyMap, yaw: float = 0.0) -> RobotView:
    return RobotView(robot_id, step, np.array([xy[0], xy[1], yaw]), cells)


def _meeting(step: int, members: tuple[int, ...], leader: int) -> Meeting:
    n = len(members)
    adj = ~np.eye(n, dtype=bool)
    return Meeting(step=step, members=members, adjacency=adj, leader=leader)


def _known_block(rows: slice, cols: slice) -> np.ndarray:
    cells = np.zeros(SHAPE, dtype=np.uint8)
    cells[rows, cols] = FREE
    return cells


# --- the schedule: t_r = 2a + b ---------------------------------------------------------------


def test_first_rendezvous_uses_a_50():
    assert rendezvous_interval_steps(True, 123456.0, 1.0, b_steps=100) == 2 * 50 + 100
    assert rendezvous_time_steps(11, True, 0.0, 1.0, b_steps=100) == 11 + 200
    assert rendezvous_time_steps(11, True, 0.0, 1.0, b_steps=40, first_a_steps=30) == 11 + 100


def test_return_steps_needed_is_driving_time_plus_margin():
    assert return_steps_needed(2.0, 0.05, 10, 0.1) == 44 + 10  # 40 steps x 1.1, then + 10
    assert return_steps_needed(2.0, 0.05, 0, 0.0) == 40
    assert return_steps_needed(math.inf, 0.05, 10, 0.1) == math.inf


def test_later_rendezvous_a_is_sqrt_area_over_speed():
    assert travel_steps(10_000, 1.0) == 100  # a 100 x 100-cell explored square: a = 100 steps
    assert travel_steps(10_000, 2.0) == 50  # twice as fast
    assert travel_steps(2_501, 1.0) == 51  # sqrt = 50.01 -> whole steps, rounded up
    assert rendezvous_time_steps(300, False, 3_600, 1.0, b_steps=100) == 300 + 2 * 60 + 100
    with pytest.raises(ValueError):
        travel_steps(-1.0, 1.0)


def _two_agents(strategy: PRSStrategy, previous: int) -> dict[int, PRSAgent]:
    agents = {i: strategy.make_agent(i) for i in (0, 1)}
    for a in agents.values():
        a.rendezvous_count = previous
    return agents


@pytest.mark.parametrize(("previous", "a_expected"), [(0, 50), (1, 100)])
def test_leader_schedules_from_the_shared_map(previous, a_expected):
    # shared explored region: a 100 x 100-cell known-free square (5 m x 5 m) at x, y in [1, 6]
    strategy = PRSStrategy(_ctx(2), np.random.default_rng(0))
    agents = _two_agents(strategy, previous)
    fused = _known_block(slice(20, 120), slice(20, 120))
    maps = {i: OccupancyMap(SHAPE, CELL_M) for i in (0, 1)}
    views = {0: _view(0, 40, (3.0, 3.4), maps[0]), 1: _view(1, 40, (3.8, 3.4), maps[1])}
    history = History()
    strategy.coordinate(_meeting(40, (0, 1), 0), agents, views, fused, history)
    rv = agents[0].rendezvous
    assert rv is not None and agents[1].rendezvous == rv
    for i in (0, 1):  # the reply carries each member's sector, the team and the schedule
        entry = history.get(i)
        assert entry.kind == "sector" and entry.centroid_m == rv.point_m
        assert entry.data["team"] == [0, 1] and entry.data["rendezvous"]["step"] == rv.step
    assert rv.a_steps == a_expected
    assert rv.step == 40 + 10 + 2 * a_expected + 100  # meeting start + ΔT + 2a + b
    assert rv.members == (0, 1) and rv.scheduled_at == 40 and rv.leader == 0
    assert agents[0].team == agents[1].team == (0, 1)
    # the centroid of the square is (3.5, 3.5): the point is the block centred nearest it
    assert (
        np.allclose(rv.point_m, (3.5, 3.5))
        or np.hypot(rv.point_m[0] - 3.5, rv.point_m[1] - 3.5) < 0.15
    )
    out = strategy.outputs(agents)
    assert out["rendezvous"][0]["point_m"] == list(rv.point_m)
    assert out["rendezvous"][0]["step"] == rv.step
    assert out["rendezvous"][0]["members"] == [0, 1]
    assert out["rendezvous"][0]["scheduled_at"] == 40
    assert {s["owner"] for s in out["sectors"]} == {0, 1}
    assert out["a_steps"] == [a_expected]
    assert out["interval_steps"] == [2 * a_expected + 100]  # 2a + b after the meeting's ΔT
    assert out["counts"]["rendezvous_scheduled"] == 1
    assert out["counts"]["first_a_used"] == (1 if previous == 0 else 0)
    assert out["counts"]["rendezvous_held"] == out["counts"]["rendezvous_complete"] == 0
    assert out["counts"]["rendezvous_missed"] == 1  # not (yet) held


def test_no_rendezvous_that_leaves_less_than_b_steps_after_it():
    strategy = PRSStrategy(_ctx(2, tau=300), np.random.default_rng(0))  # 40+10+200+10+100 > 300
    agents = _two_agents(strategy, 0)
    fused = _known_block(slice(20, 120), slice(20, 120))
    maps = {i: OccupancyMap(SHAPE, CELL_M) for i in (0, 1)}
    views = {0: _view(0, 40, (3.0, 3.4), maps[0]), 1: _view(1, 40, (3.8, 3.4), maps[1])}
    strategy.coordinate(_meeting(40, (0, 1), 0), agents, views, fused, History())
    assert agents[0].rendezvous is None and agents[0].team == (0, 1)
    assert agents[0].sector is not None  # sectors still split the plane between them


# --- the rendezvous point ---------------------------------------------------------------------


def test_point_is_known_free_reachable_and_nearest_the_centroid():
    # explored rectangle x in [2, 8], y in [1, 5] (centroid (5, 3)), with a closed occupied ring
    # around the centroid: the free pocket inside it is nearest the centroid but unreachable
    cells = _known_block(slice(20, 100), slice(40, 160))
    cells[48:72, 88:112] = OCCUPIED  # ring: outer 4.4..5.6 x 2.4..3.6 m
    cells[52:68, 92:108] = FREE  # pocket inside, 0.2 m thick walls
    members = np.array([[2.5, 3.0], [7.5, 3.0]])
    point = rendezvous_point(cells, CELL_M, members)
    assert point is not None
    x, y = point
    assert not (4.4 <= x <= 5.6 and 2.4 <= y <= 3.6)  # not in the ring nor its pocket
    col, row = int(x / 0.2), int(y / 0.2)
    block = cells[row * 4 : row * 4 + 4, col * 4 : col * 4 + 4]
    assert np.all(block == FREE)  # inside the shared explored region, known free
    grid = NavGrid.from_map(cells, CELL_M, 4)
    for xy in members:
        assert shortest_paths(grid, xy).reachable()[row, col]
    # nearest the centroid: the ring's outer edge is 0.6 m from it; the next block ring out
    assert math.hypot(x - 5.0, y - 3.0) < 0.6 + 0.2 * math.sqrt(2)


def test_no_point_without_a_shared_explored_region():
    assert rendezvous_point(np.zeros(SHAPE, np.uint8), CELL_M, np.array([[1.0, 1.0]])) is None


# --- turning back in time ---------------------------------------------------------------------


def _corridor() -> World:
    """20 m x 1 m, the robot starts near the west end; frontiers only to the east."""
    return World(
        name="corridor",
        width_m=20.0,
        height_m=1.0,
        cell_m=CELL_M,
        start_area=StartArea((1.1, 0.5), (0.4, 0.4)),
    )


def _free_path_m(xy: np.ndarray, point: tuple[float, float], block_m: float = 0.2) -> float:
    """Path distance from ``point`` to ``xy`` on an obstacle-free planning grid: octile block
    steps to one of the robot's 3 x 3 blocks, then straight to the robot (the best such)."""
    pr, pc = int(point[1] // block_m), int(point[0] // block_m)
    r0, c0 = int(xy[1] // block_m), int(xy[0] // block_m)
    best = math.inf
    for r in range(max(r0 - 1, 0), r0 + 2):
        for c in range(max(c0 - 1, 0), c0 + 2):
            if r >= 5:  # the corridor is 5 blocks high
                continue
            dr, dc = abs(r - pr), abs(c - pc)
            octile = (max(dr, dc) - min(dr, dc) + math.sqrt(2) * min(dr, dc)) * block_m
            centre = ((c + 0.5) * block_m, (r + 0.5) * block_m)
            best = min(best, octile + math.hypot(xy[0] - centre[0], xy[1] - centre[1]))
    return best


def test_turns_back_exactly_in_time_and_arrives_by_t_r():
    config = RunConfig(world="corridor", strategy="prs", robots=1, k=1.0, backend="grid", seed=3)
    sim = Simulation(config, _corridor(), make_backend("grid"), default_registry())
    assert sim.tau == 168
    agent = sim.agents[0]
    assert isinstance(agent, PRSAgent)
    t_r, point = 120, (1.1, 0.5)
    agent.assign(Rendezvous(0, point, t_r, (0,), 0, 0, 0, 0), (0,), None, fresh=True)
    while sim.step_index < t_r + 20:
        sim.step()
    s = agent.turned_back_steps[0]
    margin, rel, v, arrive = 10, 0.1, 0.05, 0.5

    def need(step: int) -> float:
        d = _free_path_m(sim.pose_series[step, 0, :2], point)
        return math.ceil((d - arrive) / v * (1 + rel) - 1e-9) + margin

    assert need(s) >= t_r - s and need(s - 1) < t_r - (s - 1)  # the first step the rule holds
    assert 60 <= s <= 80
    arrived = agent.arrived_steps[0]
    assert arrived <= t_r  # on time
    assert t_r - arrived <= margin + math.ceil(rel * (t_r - s)) + 2  # and not much earlier
    assert np.hypot(*(sim.pose_series[arrived, 0, :2] - point)) <= arrive
    b = sim.breakdown[0]
    assert b["rendezvous_travel"] == arrived - s  # every step driven back is counted
    assert b["rendezvous_wait"] == sim.step_index - arrived  # waits there (nobody comes)
    assert sim.interrupted_series[s + 1 : sim.step_index + 1, 0].all()
    assert not sim.interrupted_series[: s + 1, 0].any()
    assert isinstance(sim.last_actions[0], Idle) and sim.last_actions[0].reason == "rendezvous_wait"


# --- missing the rendezvous -------------------------------------------------------------------


def test_a_member_that_misses_the_rendezvous_is_dropped_and_explores_alone():
    strategy = PRSStrategy(_ctx(3), np.random.default_rng(0))
    agents = {i: strategy.make_agent(i) for i in range(3)}
    point = (2.1, 3.1)
    rv = Rendezvous(0, point, 100, (0, 1, 2), 10, 0, 50, 100)
    strategy.log.append({**rv.to_dict(), "held_step": None, "attended": []})
    for a in agents.values():
        a.assign(rv, rv.members, None, fresh=True)
        a.rendezvous_count = 1
    agents[0].mode = agents[1].mode = "waiting"  # 0 and 1 stand at the point, 2 is far away
    positions = np.array([[2.0, 3.1], [2.3, 3.1], [8.0, 3.0]])
    active = np.ones(3, dtype=bool)
    grace = strategy.params.grace_steps
    assert grace == 30
    assert strategy.scheduled_meetings(100, agents, positions, active) == []  # 2 still expected
    assert strategy.scheduled_meetings(100 + grace - 1, agents, positions, active) == []
    assert strategy.scheduled_meetings(100 + grace, agents, positions, active) == [(0, 1)]
    # the rendezvous with whoever came: the next one is scheduled for 0 and 1 only
    fused = _known_block(slice(20, 100), slice(20, 100))  # 4 m x 4 m known
    maps = {i: OccupancyMap(SHAPE, CELL_M) for i in range(3)}
    views = {i: _view(i, 130, positions[i], maps[i]) for i in (0, 1)}
    strategy.coordinate(
        _meeting(130, (0, 1), 0), {i: agents[i] for i in (0, 1)}, views, fused, History()
    )
    nxt = agents[0].rendezvous
    assert nxt is not None and nxt.members == (0, 1) and nxt.index == 1
    assert nxt.a_steps == 80  # sqrt(80 x 80 known cells) / γ
    assert strategy.log[0]["held_step"] == 130 and strategy.log[0]["attended"] == [0, 1]
    # robot 2, out exploring, gives up when nobody renewed its schedule by t_r + grace
    cells = OccupancyMap(SHAPE, CELL_M)
    cells.cells[:, 120:180] = FREE  # known band x in [6, 9]: frontiers at both edges
    assert agents[2].act(_view(2, 129, (8.0, 3.0), cells)).interrupted  # still heading back
    action = agents[2].act(_view(2, 130, (8.0, 3.0), cells))
    assert agents[2].rendezvous is None and agents[2].team == (2,) and agents[2].sector is None
    assert isinstance(action, FollowPath) and not action.interrupted  # plain frontiers, alone
    out = strategy.outputs(agents)
    assert out["dropped"] == [{"robot": 2, "index": 0, "step": 130}]
    counts = out["counts"]
    assert counts["rendezvous_scheduled"] == 2 and counts["rendezvous_held"] == 1
    assert counts["rendezvous_complete"] == 0 and counts["members_absent"] == 1  # robot 2
    assert counts["rendezvous_missed"] == 1 and counts["members_dropped"] == 1
    assert out["a_steps"] == [50, 80] and out["interval_steps"][1] == 2 * 80 + 100
    # when it meets robot 0 again it joins 0's team and schedule (0 expects 1 at the point)
    views = {0: _view(0, 200, (5.0, 3.0), maps[0]), 2: _view(2, 200, (5.5, 3.0), maps[2])}
    strategy.coordinate(
        _meeting(200, (0, 2), 0), {i: agents[i] for i in (0, 2)}, views, fused, History()
    )
    assert agents[2].rendezvous == agents[0].rendezvous
    assert agents[2].rendezvous.members == (0, 1, 2) and agents[2].team == (0, 1, 2)
    assert agents[2].rendezvous.step == nxt.step and agents[2].rendezvous.point_m == nxt.point_m
    assert agents[0].sector is not None and agents[2].sector is None  # 0 keeps its sector


# --- end to end -------------------------------------------------------------------------------


def _small_world() -> World:
    """12 m x 8 m, a tight start area (2 x 2 lattice, 0.45 m apart: robots meet at step 1)."""
    return World(
        name="prs-small",
        width_m=12.0,
        height_m=8.0,
        cell_m=CELL_M,
        start_area=StartArea((6.0, 4.0), (0.9, 0.9)),
        boxes=(Box((3.0, 5.8), (1.4, 0.8), 0.0), Box((8.8, 2.4), (1.0, 1.6), 0.5)),
    )


def test_grid_run_counts_rendezvous_travel_and_wait():
    config = RunConfig(
        world="prs-small",
        strategy="prs",
        robots=2,
        backend="grid",
        seed=0,
        strategy_params={"b_steps": 40},
    )
    result = run(config, world=_small_world())
    out = result.to_dict()
    assert out["tau"] == 269
    rvs = out["strategy_outputs"]["rendezvous"]
    assert rvs and rvs[0]["scheduled_at"] == 1 and rvs[0]["step"] == 1 + 10 + 100 + 40
    assert rvs[0]["held_step"] is not None and rvs[0]["held_step"] <= rvs[0]["step"] + 30
    scheduled = [m for m in out["meetings"] if m.get("scheduled")]
    assert scheduled and scheduled[0]["step"] == rvs[0]["held_step"]
    counts = out["strategy_outputs"]["counts"]
    held = [r for r in rvs if r["held_step"] is not None]
    assert counts["rendezvous_held"] == len(held) == len(scheduled) >= 1
    assert counts["rendezvous_scheduled"] == len(rvs)
    assert counts["first_a_used"] == 1 and counts["turn_backs"] >= 1
    travel = wait = 0
    for robot in out["robots"]:
        b = robot["interrupted_breakdown_steps"]
        assert robot["interrupted_pct"] > 0
        assert robot["interrupted_steps"] == sum(b.values())
        assert robot["interrupted_pct"] == pytest.approx(
            100 * robot["interrupted_steps"] / 269, abs=1e-5
        )
        travel += b.get("rendezvous_travel", 0)
        wait += b.get("rendezvous_wait", 0)
        assert b["meeting"] >= 20  # the meeting at the start and the rendezvous (ΔT = 10 each)
    assert travel > 0 and wait > 0
    # flat coverage while interrupted: nothing new is sensed driving back over explored cells
    s = result.series
    inter = s.interrupted[1:]
    gained = np.diff(s.coverage_cells, axis=0) > 0
    assert (gained & inter).sum() < 0.2 * inter.sum()


@pytest.mark.parametrize("serendipity", [False, True])
def test_early_arrivals_wait_for_t_r_unless_serendipity(serendipity):
    strategy = PRSStrategy(_ctx(2, serendipity=serendipity), np.random.default_rng(0))
    agents = {i: strategy.make_agent(i) for i in (0, 1)}
    rv = Rendezvous(0, (2.1, 3.1), 100, (0, 1), 10, 0, 50, 100)
    strategy.log.append({**rv.to_dict(), "held_step": None, "attended": []})
    for a in agents.values():
        a.assign(rv, rv.members, None, fresh=True)
        a.mode = "waiting"
    positions = np.array([[2.0, 3.1], [2.3, 3.1]])
    active = np.ones(2, dtype=bool)
    early = strategy.scheduled_meetings(90, agents, positions, active)
    assert early == ([(0, 1)] if serendipity else [])
    assert strategy.scheduled_meetings(100, agents, positions, active) == [(0, 1)]
    # an accidental meeting of the whole team before t_r: the schedule stands (or, with
    # serendipity, it is the rendezvous and the next one is planned)
    fused = _known_block(slice(20, 100), slice(20, 100))
    maps = {i: OccupancyMap(SHAPE, CELL_M) for i in (0, 1)}
    views = {i: _view(i, 90, positions[i], maps[i]) for i in (0, 1)}
    strategy.coordinate(_meeting(90, (0, 1), 0), agents, views, fused, History())
    if serendipity:
        assert agents[0].rendezvous.index == 1 and strategy.log[0]["held_step"] == 90
        assert agents[0].mode == "exploring"
    else:
        assert agents[0].rendezvous == rv and strategy.log[0]["held_step"] is None
        assert agents[0].mode == "waiting"


@pytest.mark.parametrize(("east_edge_m", "outside"), [(7.0, 0), (10.0, 1)])
def test_a_goal_outside_the_sector_is_counted(east_edge_m, outside):
    # robot at x = 4.5 with the east quadrant as its sector, no rendezvous: it explores
    strategy = PRSStrategy(_ctx(2), np.random.default_rng(0))
    agent = strategy.make_agent(0)
    assert isinstance(agent, PRSAgent)
    agent.sector = Sector((4.5, 3.0), -math.pi / 4, math.pi / 4, 0, 1)
    cells = OccupancyMap(SHAPE, CELL_M)
    cells.cells[:, 80 : int(east_edge_m / CELL_M)] = FREE  # frontiers at x = 4 and the east edge
    action = agent.act(_view(0, 5, (4.5, 3.0), cells, yaw=math.pi))
    assert isinstance(action, FollowPath) and not action.interrupted
    assert (agent.goal_m[0] < 4.5) == bool(outside)  # west only when the east has none
    assert strategy.outputs({0: agent})["counts"]["plans_outside_sector"] == outside


def test_balanced_offset_shares_the_unknown_within_reach_evenly():
    from bullet_search.maps.cells import UNKNOWN
    from bullet_search.strategies.prs_schedule import balanced_offset

    cells = np.full((200, 200), FREE, dtype=np.uint8)  # 10 m x 10 m, apex in the middle
    cells[100:, :100] = UNKNOWN  # only the north-west quadrant is unknown
    apex = np.array([5.0, 5.0])
    offset = balanced_offset(cells, 0.05, apex, 2, reach_m=4.0)
    # the boundary must cut the quadrant in half: along its diagonal, at 3π/4 (mod π)
    assert offset == pytest.approx(0.75 * math.pi)
    cells[:] = FREE
    cells[:, :100] = UNKNOWN  # the west half: a boundary along the x axis halves it
    assert balanced_offset(cells, 0.05, apex, 2, reach_m=4.0) == pytest.approx(0.0)
    assert balanced_offset(cells, 0.05, apex, 1, reach_m=4.0) == 0.0


def test_a_robot_stuck_on_its_way_back_replans_from_its_own_block():
    # returning west to the point (1.1, 3.1) from x = 4.53 (block [4.4, 4.6), centre 4.5): the
    # cheapest way back starts at the western neighbour's centre (4.3, 3.1); if the robot makes
    # no progress (a corner the straight stretch cuts, world3 N = 2 seed 4 stood 171 steps),
    # the first still step re-plans and the second goes through its own block's centre
    strategy = PRSStrategy(_ctx(2), np.random.default_rng(0))
    agent = strategy.make_agent(0)
    assert isinstance(agent, PRSAgent)
    cells = OccupancyMap(SHAPE, CELL_M)
    cells.cells[:] = FREE
    agent.assign(Rendezvous(0, (1.1, 3.1), 100, (0, 1), 0, 0, 0, 0), (0, 1), None, fresh=True)
    agent.mode = "returning"
    firsts = []
    for step in (90, 91, 92, 93):
        action = agent.act(_view(0, step, (4.53, 3.1), cells, yaw=math.pi))
        assert isinstance(action, FollowPath) and action.reason == "rendezvous_travel"
        firsts.append(tuple(np.round(action.waypoints_m[0], 6)))
    assert firsts[:2] == [(4.3, 3.1), (4.3, 3.1)]
    assert firsts[2:] == [(4.5, 3.1), (4.5, 3.1)]
    assert strategy.outputs({0: agent})["counts"]["return_stuck_replans"] == 3


@pytest.mark.parametrize(("unknown_cost", "through_unknown"), [(4.0, False), (0.0, True)])
def test_the_way_back_prefers_known_ground(unknown_cost, through_unknown):
    # a 2 m band of unknown cells (x in [1.6, 3.6), y >= 1) between the robot and the point;
    # known ground runs round it below y = 1: straight 3.4 m + 2 m x 4 extra = 11.4 m > the
    # detour's 6.9 m (octile), so with the extra cost the way back goes round; without, across
    strategy = PRSStrategy(_ctx(2, return_unknown_cost=unknown_cost), np.random.default_rng(0))
    agent = strategy.make_agent(0)
    assert isinstance(agent, PRSAgent)
    cells = OccupancyMap(SHAPE, CELL_M)
    cells.cells[:] = FREE
    cells.cells[20:, 32:72] = UNKNOWN
    agent.assign(Rendezvous(0, (1.1, 3.1), 200, (0, 1), 0, 0, 0, 0), (0, 1), None, fresh=True)
    agent.mode = "returning"
    action = agent.act(_view(0, 10, (4.5, 3.1), cells, yaw=math.pi))
    assert isinstance(action, FollowPath) and action.reason == "rendezvous_travel"
    wp = action.waypoints_m
    crosses = bool(((wp[:, 0] > 1.6) & (wp[:, 0] < 3.6) & (wp[:, 1] > 1.0)).any())
    assert crosses == through_unknown
    d = agent.distance_back_m(_view(0, 10, (4.5, 3.1), cells))
    assert d == pytest.approx(3.4 if through_unknown else 6.86, abs=0.05)
