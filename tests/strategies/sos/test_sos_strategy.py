"""SOS strategy: parameters, the leader's plan at a hand-built meeting, agents' knowledge."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from bullet_search.coordination.fusion import History, HistoryEntry
from bullet_search.coordination.meetings import Meeting
from bullet_search.errors import InputError
from bullet_search.maps.cells import FREE, UNKNOWN
from bullet_search.maps.occupancy import OccupancyMap
from bullet_search.strategies.base import FollowPath, RobotView, StrategyContext
from bullet_search.strategies.registry import default_registry
from bullet_search.strategies.sos import SOSAgent, SOSStrategy
from bullet_search.strategies.sos.extent import open_share
from bullet_search.strategies.sos.formulas import region_area_cells
from bullet_search.strategies.sos.phases import Phase
from bullet_search.strategies.sos.region import Region, region_entry, region_from_entry
from tests.strategies.helpers import make_context

CELL_M = 0.05
SHAPE = (600, 480)  # the paper's 24 m x 30 m


def _ctx(n_robots: int = 3, tau: int = 521, **params) -> StrategyContext:
    return make_context(SHAPE, n_robots, tau, 22096, CELL_M, SOSStrategy, **params)


def _meeting(ids: list[int], step: int = 1) -> Meeting:
    n = len(ids)
    adjacency = ~np.eye(n, dtype=bool)
    return Meeting(step=step, members=tuple(ids), adjacency=adjacency, leader=ids[0])


def _views(positions: dict[int, tuple[float, float]], step: int = 1) -> dict[int, RobotView]:
    return {
        i: RobotView(i, step, np.array([x, y, 0.0]), OccupancyMap(SHAPE, CELL_M))
        for i, (x, y) in positions.items()
    }


def _plan(
    strategy: SOSStrategy,
    positions: dict[int, tuple[float, float]],
    history: History,
    fused: np.ndarray | None = None,
) -> dict[int, SOSAgent]:
    ids = sorted(positions)
    agents = {i: strategy.make_agent(i) for i in ids}
    fused = np.full(SHAPE, UNKNOWN, dtype=np.uint8) if fused is None else fused
    strategy.coordinate(_meeting(ids), agents, _views(positions), fused, history)
    return agents


def _corner_distance(xy: tuple[float, float], region: Region) -> float:
    return float(np.min(np.hypot(*(region.corners_m() - np.asarray(xy)).T)))


# --- parameters -------------------------------------------------------------------------------


def test_registered_as_sos():
    assert default_registry().get("sos") is SOSStrategy


def test_margin_below_2r_is_rejected_at_construction():
    with pytest.raises(InputError, match=r"margin_cells m = 39 must be >= 2r = 40"):
        SOSStrategy(_ctx(margin_cells=39), np.random.default_rng(0))
    assert SOSStrategy(_ctx(margin_cells=50), np.random.default_rng(0)).margin_m == 2.5
    assert SOSStrategy(_ctx(), np.random.default_rng(0)).margin_m == 2.0  # default m = 2r


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        (
            "margin_cell",
            40,
            r"unknown strategy parameter 'margin_cell' \(did you mean 'margin_cells'\?\)",
        ),
        ("world_extent", "globe", r"'world_extent' must be one of sensed, map, got 'globe'"),
        ("reassign", "swap", r"'reassign' must be one of fresh, keep"),
        ("travel", "astar", r"'travel' must be one of bug, dijkstra"),
        ("margin_layout", 2, r"'margin_layout' must be one of own, shared"),
        ("fresh_reach_share", 1.5, r"'fresh_reach_share' must be a number > 0 and <= 1, got 1.5"),
        ("aspects", [0.5], r"'aspects' must be a non-empty list of at most 16 numbers, each >= 1"),
        ("seeds", 0, r"'seeds' must be an integer >= 1"),
        ("seeds", 2.5, r"'seeds' must be an integer >= 1 and <= 100000, got 2.5"),
        ("sizing", "area", r"'sizing' must be one of eq7, travel, mean"),
        ("margin_sweep", "half", r"'margin_sweep' must be one of ring, strip"),
    ],
)
def test_bad_parameters_are_rejected(key, value, message):
    with pytest.raises(InputError, match=message):
        SOSStrategy(_ctx(**{key: value}), np.random.default_rng(0))


# --- the leader's plan --------------------------------------------------------------------------


def test_coordinate_assigns_by_the_hungarian_optimum_and_writes_the_history():
    # sizing="eq7": every region eq. 7's area at the meeting (the default trims each to its
    # robot's way after the assignment: test_regions_are_sized_for_the_time_left_after_...)
    strategy = SOSStrategy(_ctx(4, sizing="eq7"), np.random.default_rng(0))
    # four robots around a meeting point in the middle of the world, spread out so that
    # their distances to the regions differ
    positions = {0: (11.0, 15.0), 1: (13.0, 15.0), 2: (12.0, 16.2), 3: (12.0, 13.8)}
    history = History()
    agents = _plan(strategy, positions, history)
    regions = {i: region_from_entry(history.get(i)) for i in positions}
    # every member got a region of eq. 7's area for the time left after the meeting
    area_m2 = region_area_cells(20.0, 1.0, 521, 1, 10) * CELL_M**2
    for i, region in regions.items():
        entry = history.get(i)
        assert entry.kind == "region" and entry.step == 1 and entry.data["kind"] == "meeting"
        assert region.area_m2 == pytest.approx(area_m2, rel=1e-9)
        assert agents[i].region == region.assigned(i, 1)
        record = agents[i].records[-1]
        assert record["kind"] == "meeting" and record["margin_m"] == 2.0
        # eq. 9 and eq. 10 at t = 1, dT = 10, m = 40 cells (the regions test's hand values)
        assert record["tau0_steps"] == pytest.approx(748.647766, abs=1e-5)
        assert record["augmented_area_cells"] == pytest.approx(
            (math.sqrt(region_area_cells(20.0, 1.0, 521, 1, 10)) + 80.0) ** 2, rel=1e-6
        )
    # the assignment is the optimum over all permutations of the same regions
    chosen = [regions[i] for i in sorted(positions)]
    total = sum(_corner_distance(positions[i], regions[i]) for i in positions)
    best = min(
        sum(
            _corner_distance(positions[i], chosen[k])
            for i, k in zip(sorted(positions), perm, strict=True)
        )
        for perm in itertools.permutations(range(4))
    )
    assert total == pytest.approx(best)


def test_new_regions_keep_the_margin_from_each_other_and_from_the_history():
    strategy = SOSStrategy(_ctx(3), np.random.default_rng(0))
    history = History()
    # a region that robot 9 (not at this meeting) owns, right next to the meeting point
    known = Region(12.5, 13.0, 6.0, 6.0, owner=9, assigned_step=0)
    history.set(
        HistoryEntry.region(
            9, (known.x_m, known.y_m), known.width_m, known.height_m, 0, kind="meeting"
        )
    )
    positions = {0: (11.5, 15.0), 1: (12.0, 15.4), 2: (12.0, 14.6)}
    _plan(strategy, positions, history)
    new = [region_from_entry(history.get(i)) for i in positions]
    for a, b in itertools.combinations(new, 2):
        assert a.separation_m(b) >= 2.0 - 1e-9  # m = 2r = 2 m
    for a in new:
        assert known.separation_m(a) >= 2.0 - 1e-9
    assert history.get(9) is not None  # the others' entries stay in H


def test_explored_and_occupied_cells_push_regions_away():
    strategy = SOSStrategy(_ctx(1), np.random.default_rng(0))
    fused = np.full(SHAPE, UNKNOWN, dtype=np.uint8)
    fused[:, : int(12.0 / CELL_M)] = FREE  # the west half is explored (soft obstacle C)
    history = History()
    _plan(strategy, {0: (12.0, 15.0)}, history, fused)
    region = region_from_entry(history.get(0))
    assert region.x_m >= 12.0 - 1e-9  # entirely in the unexplored east half


def test_a_member_with_a_valid_region_keeps_it():
    # the variant reassign="keep" (the paper's Algorithm 2 gives everyone a fresh region)
    strategy = SOSStrategy(_ctx(2, reassign="keep"), np.random.default_rng(0))
    agents = {i: strategy.make_agent(i) for i in (0, 1)}
    mine = Region(2.0, 2.0, 6.0, 9.0)
    agents[0].assign(mine, "fresh", 50)
    agents[0].phase = Phase.COVER
    history = History()
    for agent in agents.values():
        history.merge(agent.history)
    fused = np.full(SHAPE, UNKNOWN, dtype=np.uint8)
    views = _views({0: (8.5, 12.0), 1: (9.0, 12.3)}, step=60)
    strategy.coordinate(_meeting([0, 1], 60), agents, views, fused, history)
    assert agents[0].region == mine.assigned(0, 50)  # kept
    assert history.get(0).data["kind"] == "kept"
    assert agents[1].region.assigned_step == 60  # the other got a fresh one, clear of it
    assert agents[1].region.separation_m(mine) >= 2.0 - 1e-9


def test_by_default_every_member_gets_a_fresh_region_with_its_own_margin():
    # Algorithm 2: the leader gives every member a fresh X_j, even one busy on its region;
    # margin_layout="own": each region has its own margin m = 2r = 2 m, so neighbours are 2m apart
    strategy = SOSStrategy(_ctx(2), np.random.default_rng(0))
    agents = {i: strategy.make_agent(i) for i in (0, 1)}
    mine = Region(2.0, 2.0, 6.0, 9.0)
    agents[0].assign(mine, "fresh", 50)
    agents[0].phase = Phase.COVER
    history = History()
    for agent in agents.values():
        history.merge(agent.history)
    fused = np.full(SHAPE, UNKNOWN, dtype=np.uint8)
    views = _views({0: (8.5, 12.0), 1: (9.0, 12.3)}, step=60)
    strategy.coordinate(_meeting([0, 1], 60), agents, views, fused, history)
    new0, new1 = agents[0].region, agents[1].region
    assert new0.assigned_step == 60 and new1.assigned_step == 60
    assert history.get(0).data["kind"] == "meeting"
    assert new0.separation_m(new1) >= 4.0 - 1e-9  # 2m between the two fresh regions
    assert min(new0.separation_m(mine), new1.separation_m(mine)) >= 4.0 - 1e-9
    counts = strategy.outputs(agents)["counts"]
    assert (counts["regions_kept"], counts["regions_reassigned"]) == (0, 2)


# --- agents ------------------------------------------------------------------------------------


def test_initial_region_has_eq7_area_contains_the_start_and_lies_ahead():
    ctx = _ctx(1)
    agent = SOSStrategy(ctx, np.random.default_rng(0)).make_agent(0)
    cells = OccupancyMap(SHAPE, CELL_M)
    view = RobotView(0, 0, np.array([12.0, 15.0, 0.0]), cells)  # facing +x
    action = agent.act(view)
    region = agent.region
    assert region.area_m2 == pytest.approx(region_area_cells(20, 1, 521, 0) * CELL_M**2)
    assert region.contains((12.0, 15.0))
    assert region.centroid[0] > 12.0 + 3.0 and abs(region.centroid[1] - 15.0) < 1e-6
    assert isinstance(action, FollowPath)
    assert agent.records[0]["kind"] == "initial" and len(agent.history) == 0  # private


def test_after_a_reply_the_agent_learns_the_others_regions():
    strategy = SOSStrategy(_ctx(2), np.random.default_rng(0))
    agent = strategy.make_agent(0)
    theirs = Region(15.0, 15.0, 6.0, 9.0, owner=1, assigned_step=1)
    agent.history.set(HistoryEntry.region(1, (15.0, 15.0), 6.0, 9.0, 1, kind="meeting"))
    agent.on_map_replaced()
    assert list(agent.knowledge.regions.values()) == [theirs]
    # Z only grows: a later entry for robot 1 adds a region, the old one stays forbidden
    agent.history.set(HistoryEntry.region(1, (2.0, 2.0), 4.0, 4.0, 200, kind="fresh"))
    agent.on_map_replaced()
    assert len(agent.knowledge.regions) == 2 and theirs in agent.knowledge.regions.values()


def test_outputs_list_every_region_and_margin_for_the_plots():
    from bullet_search.render.overlays import parse_overlays

    strategy = SOSStrategy(_ctx(2), np.random.default_rng(0))
    agents = {i: strategy.make_agent(i) for i in (0, 1)}
    agents[0].assign(Region(1.0, 1.0, 6.0, 9.0), "meeting", 1)
    agents[1].assign(Region(10.0, 1.0, 6.0, 9.0), "fresh", 80)
    out = strategy.outputs(agents)
    assert [(r["owner"], r["kind"], r["step"]) for r in out["regions"]] == [
        (0, "meeting", 1),
        (1, "fresh", 80),
    ]
    assert out["regions"][0]["lower_left_m"] == [1.0, 1.0]
    assert out["soft_crossings"] == 0 and out["intrusion_steps"] == 0
    overlays = parse_overlays(out)
    assert len(overlays.regions) == 2 and math.isclose(overlays.regions[1].x_m, 10.0)


# --- sizing: eq. 7 at the time each robot reaches its region (issue #15) -----------------------


def test_trimmed_shortens_the_long_side_keeping_the_end_nearest_the_robot():
    from bullet_search.strategies.sos.strategy import trimmed

    region = Region(2.0, 4.0, 10.0, 4.0, owner=3, assigned_step=7)
    near_right = trimmed(region, 24.0, np.array([13.0, 5.0]))
    assert near_right.bounds_m == pytest.approx((6.0, 4.0, 12.0, 8.0))  # 6 m x 4 m, east end kept
    assert (near_right.owner, near_right.assigned_step) == (3, 7)
    tall = Region(2.0, 4.0, 4.0, 10.0)
    assert trimmed(tall, 24.0, np.array([3.0, 0.0])).bounds_m == pytest.approx(
        (2.0, 4.0, 6.0, 10.0)
    )
    assert trimmed(region, 60.0, np.array([0.0, 0.0])) is region  # never grown
    assert trimmed(region, 4.0, np.array([0.0, 0.0])).width_m == pytest.approx(4.0)  # a square


def test_regions_are_sized_for_the_time_left_after_each_robots_way():
    # two robots 8 m apart at a meeting: with the variant sizing="travel" each region has eq.
    # 7's area with t the step its robot reaches it (straight line at gamma cells per step);
    # by default ("eq7", the paper: t the time already spent) both the area at the meeting's
    positions = {0: (6.0, 15.0), 1: (14.0, 15.0)}
    ctx = _ctx(2, sizing="travel")
    agents = _plan(SOSStrategy(ctx, np.random.default_rng(0)), positions, History())
    ways: list[float] = []
    for i, xy in positions.items():
        region = agents[i].region
        way_steps = region.distance_to_m(xy) / CELL_M  # gamma = 1 cell per step
        want = region_area_cells(20, 1, 521, 1 + way_steps, ctx.meeting_steps) * CELL_M**2
        assert region.area_m2 == pytest.approx(max(want, region.short_side_m**2), rel=1e-6)
        ways.append(way_steps)
    assert min(ways) == 0.0 and max(ways) > 20.0  # one starts inside its region, one travels
    paper = _plan(SOSStrategy(_ctx(2), np.random.default_rng(0)), positions, History())
    eq7 = region_area_cells(20, 1, 521, 1, ctx.meeting_steps) * CELL_M**2
    assert all(a.region.area_m2 == pytest.approx(eq7, rel=1e-3) for a in paper.values())


def test_meeting_accept_worth_refuses_regions_their_robot_would_drop_at_once():
    # a robot 1 m from the south wall late in the run: the south side is known (a strip of the
    # wall's row explored), another robot's region fills y 2.5-12 m; the cheapest candidate is
    # a small region beyond the known south side (its share of bad cells costs only area / 2r).
    # With meeting_accept="worth" no meeting region may be more than 1 - min_fraction bad, the
    # rule the robot itself applies on the way (``succession.inaccessible``).
    fused = np.full(SHAPE, UNKNOWN, dtype=np.uint8)
    fused[: int(2.0 / CELL_M), int(6.0 / CELL_M) : int(18.0 / CELL_M)] = FREE
    sides = (True, False, False, False)
    other = Region(0.0, 2.5, 24.0, 9.5, owner=9, assigned_step=1)
    shares = {}
    for accept in ("any", "worth"):
        history = History()
        history.set(region_entry(other, 1, "meeting"))
        strategy = SOSStrategy(_ctx(2, meeting_accept=accept), np.random.default_rng(0))
        ids = [0]
        agents = {0: strategy.make_agent(0)}
        views = _views({0: (12.0, 1.0)}, step=450)
        strategy.coordinate(_meeting(ids, step=450), agents, views, fused, history)
        region = region_from_entry(history.get(0))
        assert region.separation_m(other) >= strategy.margin_m - 1e-9
        shares[accept] = open_share(region, fused, CELL_M, sides)
    assert shares["any"] < 0.1  # beyond the known wall: the robot would drop it on the way
    assert shares["worth"] >= 0.1
