"""ARS: sector preference, the leader's sectors in the history, and a seeded meet-and-split run."""

from __future__ import annotations

import math

import numpy as np

from bullet_search.backends import make_backend
from bullet_search.config import RunConfig
from bullet_search.coordination.fusion import History, HistoryEntry
from bullet_search.coordination.meetings import Meeting
from bullet_search.coordination.sectors import Sector
from bullet_search.maps.cells import FREE
from bullet_search.maps.occupancy import OccupancyMap
from bullet_search.simulation.loop import Simulation
from bullet_search.simulation.run import run
from bullet_search.strategies.ars import ARSAgent, ARSStrategy, sector_of
from bullet_search.strategies.base import FollowPath, RobotView, StrategyContext
from bullet_search.strategies.registry import default_registry
from bullet_search.world.model import StartArea, World
from tests.strategies.helpers import make_context

CELL_M = 0.05
SHAPE = (120, 200)  # 6 m x 10 m


def _ctx(n_robots: int = 2) -> StrategyContext:
    return make_context(SHAPE, n_robots, 100, 5257, CELL_M, ARSStrategy)


def _band_map(x0_m: float, x1_m: float) -> OccupancyMap:
    """Known free for x in [x0, x1] over the whole height, unknown elsewhere: frontiers only
    at the band's west and east edges."""
    m = OccupancyMap(SHAPE, CELL_M)
    m.cells[:, int(x0_m / CELL_M) : int(x1_m / CELL_M)] = FREE
    return m


def _agent_with_sector(start_rad: float | None, xy=(4.5, 3.0)) -> ARSAgent:
    agent = ARSAgent(0, _ctx(), np.random.default_rng(0), ARSStrategy(_ctx(), None).params)
    if start_rad is not None:
        sector = Sector((float(xy[0]), float(xy[1])), start_rad, start_rad + math.pi / 2, 0, 1)
        agent.history.set(sector.history_entry())
    return agent


def _goal_x(agent: ARSAgent, cells: OccupancyMap, xy=(4.5, 3.0)) -> float:
    # facing west, so the frontier choice's turn cost also favours the west frontier
    view = RobotView(0, 5, np.array([xy[0], xy[1], math.pi]), cells)
    action = agent.act(view)
    assert isinstance(action, FollowPath)
    return float(agent.goal_m[0])


def test_without_a_sector_the_nearest_frontier_wins():
    # robot at x = 4.5 in a band [4, 7]: west edge 0.5 m away, east edge 2.5 m away
    assert _goal_x(_agent_with_sector(None), _band_map(4.0, 7.0)) < 4.5


def test_east_sector_prefers_the_farther_east_frontier():
    agent = _agent_with_sector(-math.pi / 4)  # east quadrant [-45°, 45°) around the robot
    assert agent.sector is not None and agent.sector.contains(np.array([6.9, 3.0]))[0]
    assert _goal_x(agent, _band_map(4.0, 7.0)) > 6.5


def test_falls_back_to_any_frontier_when_its_sector_has_none():
    # the band reaches the east edge of the world: no frontier is left in the east sector
    agent = _agent_with_sector(-math.pi / 4)
    assert _goal_x(agent, _band_map(4.0, 10.0)) < 4.5


def test_a_goal_outside_the_sector_is_counted_only_when_the_sector_has_none():
    inside = _agent_with_sector(-math.pi / 4)
    _goal_x(inside, _band_map(4.0, 7.0))
    assert inside.plans_outside_preferred == 0
    outside = _agent_with_sector(-math.pi / 4)
    _goal_x(outside, _band_map(4.0, 10.0))
    assert outside.plans_outside_preferred == 1
    free = _agent_with_sector(None)  # no sector yet: nothing to leave
    _goal_x(free, _band_map(4.0, 10.0))
    assert free.plans_outside_preferred == 0


def test_preferred_blocks_are_the_block_centres_inside_the_sector():
    agent = _agent_with_sector(-math.pi / 4)
    grid = agent.nav_grid(RobotView(0, 0, np.array([4.5, 3.0, 0.0]), _band_map(4.0, 7.0)))
    mask = agent.preferred_blocks(None, grid)
    # 0.2 m blocks; centre of block (r, c) at ((c + .5) 0.2, (r + .5) 0.2)
    assert mask[15, 30]  # (6.1, 3.1): bearing 3.3°, east
    assert not mask[15, 10]  # (2.1, 3.1): west
    assert not mask[29, 23]  # (4.7, 5.9): bearing 86°, north
    assert mask[0, 45]  # (9.1, 0.1): bearing -32°
    assert not mask[0, 25]  # (5.1, 0.1): bearing -78°


def _meeting_inputs():
    ids = (1, 2, 4)
    # robots west, north-east and south-east of their centroid (4, 3), all heading east
    poses = {
        1: np.array([3.4, 3.0, 0.0]),
        2: np.array([4.3, 3.6, 0.0]),
        4: np.array([4.3, 2.4, 0.0]),
    }
    maps = {i: OccupancyMap(SHAPE, CELL_M) for i in ids}
    views = {i: RobotView(i, 7, poses[i], maps[i]) for i in ids}
    adj = np.array([[0, 1, 1], [1, 0, 1], [1, 1, 0]], dtype=bool)
    meeting = Meeting(step=7, members=ids, adjacency=adj, leader=1)
    return ids, views, meeting


def test_leader_writes_one_sector_per_member_into_the_fused_history():
    strategy = ARSStrategy(_ctx(5), np.random.default_rng(0))
    ids, views, meeting = _meeting_inputs()
    agents = {i: strategy.make_agent(i) for i in ids}
    old = HistoryEntry.region(3, (0.0, 0.0), 1.0, 1.0, step=2)  # someone met earlier
    fused = History([old])
    strategy.coordinate(meeting, agents, views, np.zeros(SHAPE, np.uint8), fused)
    assert fused.get(3) == old  # what was known of others stays
    sectors = {i: sector_of(fused, i) for i in ids}
    for i, s in sectors.items():
        assert s.owner == i and s.step == 7
        assert s.apex == (4.0, 3.0)  # the members' centroid
        assert math.isclose(s.width_rad, 2 * math.pi / 3)
        assert s.contains(views[i].pose[:2])[0]  # each keeps the sector it stands in
    starts = sorted(s.start_angle for s in sectors.values())
    assert np.allclose(np.diff(starts), 2 * math.pi / 3)  # together they cover the plane
    # bisectors: west robot gets ~180°, the others ~60° and ~300°
    assert abs(sectors[1].bisector() - math.pi) < math.pi / 3
    counts = strategy.outputs(agents)["counts"]
    assert counts["sector_plans"] == 1 and counts["sectors_assigned"] == 3
    assert counts["sector_reassignments"] == 0  # robot 3's region is no sector of a member


def test_a_second_meeting_reassigns_the_members_sectors_and_counts_it():
    strategy = ARSStrategy(_ctx(5), np.random.default_rng(0))
    ids, views, meeting = _meeting_inputs()
    agents = {i: strategy.make_agent(i) for i in ids}
    fused = History()
    strategy.coordinate(meeting, agents, views, np.zeros(SHAPE, np.uint8), fused)
    later = Meeting(step=90, members=(1, 2), adjacency=meeting.adjacency[:2, :2], leader=1)
    strategy.coordinate(later, agents, views, np.zeros(SHAPE, np.uint8), fused)
    counts = strategy.outputs(agents)["counts"]
    assert counts["sector_plans"] == 2 and counts["sectors_assigned"] == 5
    assert counts["sector_reassignments"] == 2  # 1 and 2 had the first meeting's sectors
    assert sector_of(fused, 1).step == 90 and sector_of(fused, 4).step == 7


def _open_world(start_xy_m=(5.0, 3.0)) -> World:
    return World(
        name="open",
        width_m=10.0,
        height_m=6.0,
        cell_m=CELL_M,
        start_area=StartArea(start_xy_m, (1.0, 1.0)),
    )


def _mean_separation_m(result, resume: int) -> float:
    means = result.series.poses[resume:, :, :2].mean(axis=0)
    return float(np.hypot(*(means[0] - means[1])))


def test_members_end_with_the_same_history_and_their_own_sector():
    config = RunConfig(world="open", strategy="ars", robots=3, backend="grid", steps=3)
    backend = make_backend("grid")
    sim = Simulation(config, _open_world(), backend, default_registry())
    sim.step()  # robots start 0.45 m apart: they meet right after the first step
    assert sim.coordinator is not None
    meetings = sim.coordinator.meetings
    assert [m.members for m, _ in meetings] == [(0, 1, 2)] and meetings[0][0].step == 1
    histories = [sim.agents[i].history for i in range(3)]
    assert histories[0] == histories[1] == histories[2]
    assert len(histories[0]) == 3
    for i in range(3):
        assert sim.agents[i].sector == sector_of(histories[0], i)
        assert sim.agents[i].sector.owner == i
        assert sim.robots[i].frozen(1) and sim.robots[i].frozen(10) and not sim.robots[i].frozen(11)
    # the reply carries H, not the map (Algorithm 2): the three stand within range of each
    # other, so both others send to the leader directly and keep their own maps; the leader
    # holds the union
    maps = [sim.robots[i].map.cells.copy() for i in range(3)]
    leader = int(meetings[0][0].leader)
    union = np.maximum.reduce(maps)  # known beats unknown, occupied beats free
    assert np.array_equal(maps[leader], union)
    assert not all(np.array_equal(maps[leader], maps[i]) for i in range(3))
    # the variant map_reply=broadcast replies the fused map to every member too
    config = config.replace(strategy_params={"map_reply": "broadcast"})
    sim = Simulation(config, _open_world(), make_backend("grid"), default_registry())
    sim.step()
    maps = [sim.robots[i].map.cells for i in range(3)]
    assert all(np.array_equal(maps[0], m) for m in maps[1:])
    assert np.array_equal(maps[0], union)


def test_two_robots_meet_and_split_seeded_grid_run():
    # start by the west wall: side by side in x, at (0.775, 2.775) and (1.225, 2.775)
    world = _open_world((1.0, 3.0))
    config = RunConfig(world="open", strategy="ars", robots=2, backend="grid", seed=3)
    result = run(config, world=world)
    assert result.tau == 161  # 0.6 (200 * 120 / 80 - 10 pi), equation 1
    first = result.meetings[0]
    assert first["members"] == [0, 1] and first["step"] == 1
    sectors = {s["owner"]: s for s in result.strategy_outputs["sectors"]}
    assert set(sectors) == {0, 1}
    assert sectors[0]["start_rad"] != sectors[1]["start_rad"]
    assert math.isclose(sectors[0]["end_rad"] - sectors[0]["start_rad"], math.pi)
    poses = result.series.poses[:, :, :2]
    resume = first["step"] + config.meeting_steps
    apart_at_meeting = float(np.hypot(*(poses[resume, 0] - poses[resume, 1])))
    means = poses[resume:].mean(axis=0)
    assert float(np.hypot(*(means[0] - means[1]))) > apart_at_meeting + 1.5
    for i in (0, 1):  # each robot spent its time on its own side
        s = sectors[i]
        sec = Sector(tuple(s["apex_m"]), s["start_rad"], s["end_rad"], i, s["step"])
        assert sec.contains(means[i])[0]
    assert result.robots[0].interrupted_steps == config.meeting_steps
    # meetings only by accident: none scheduled, and each one divides the plane anew
    assert not any(m.get("scheduled") for m in result.meetings)
    counts = result.strategy_outputs["counts"]
    assert counts["sector_plans"] == len(result.meetings)
    assert counts["sectors_assigned"] == sum(len(m["members"]) for m in result.meetings)
    # (ARS vs plain frontier is compared over many seeds in benchmarks/ars_vs_frontier.py:
    # with random start headings a single tiny run says little)
