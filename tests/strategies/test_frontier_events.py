"""ARS's frontier rule (issue 34): the nearest frontier, re-planned on Yamauchi's events only.

Known geometry: a 10 m x 6 m map known free in a vertical band, unknown elsewhere, so the
only frontiers are the band's two edges. The robot is moved by hand along its own path one
cell a step (progress), and the map is changed by hand; ``FrontierAgent.replans`` counts the
plans by the event that asked for them.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from bullet_search.maps.cells import FREE, OCCUPIED, UNKNOWN
from bullet_search.maps.occupancy import OccupancyMap
from bullet_search.navigation.frontier_cells import goal_still_frontier
from bullet_search.strategies.ars import ARSAgent, ARSStrategy
from bullet_search.strategies.base import RobotView
from tests.strategies.helpers import make_context

CELL_M = 0.05
SHAPE = (120, 200)  # 6 m x 10 m
STEP_M = 0.05  # one cell a step: progress (the threshold is 5 % of gamma cells)


def _band(x0_m: float, x1_m: float) -> OccupancyMap:
    m = OccupancyMap(SHAPE, CELL_M)
    m.cells[:, int(x0_m / CELL_M) : int(x1_m / CELL_M)] = FREE
    return m


def _agent(**params) -> ARSAgent:
    ctx = make_context(SHAPE, 2, 1000, 5257, CELL_M, ARSStrategy, **params)
    return ARSAgent(0, ctx, np.random.default_rng(0), ARSStrategy(ctx, None).params)


class Driver:
    """Steps an agent: the pose moves ``STEP_M`` along the agent's path each step."""

    def __init__(self, agent: ARSAgent, cells: OccupancyMap, xy_m=(5.0, 3.1), heading=math.pi):
        self.agent, self.map, self.step = agent, cells, 0
        self.pose = np.array([xy_m[0], xy_m[1], heading])

    def act(self, move: bool = True) -> None:
        if move and len(self.agent.follower.path_m):
            target = self.agent.follower.path_m[0]
            d = target - self.pose[:2]
            dist = float(np.hypot(*d))
            self.pose[:2] = target if dist <= STEP_M else self.pose[:2] + d / dist * STEP_M
        self.step += 1
        self.agent.act(RobotView(0, self.step, self.pose.copy(), self.map))

    def plans(self) -> int:
        return sum(self.agent.replans.values())


def test_ars_defaults_are_yamauchis_rule():
    params = _agent().params
    assert (params.selection, params.replan) == ("nearest", "events")


def test_the_nearest_frontier_is_chosen():
    # band [1, 9]: the west edge's frontier blocks are 3.9 m of path away, the east's 3.9 m
    # plus a half turn; band [3, 9]: the west 1.9 m, the east 3.9 m (the robot faces west)
    for x0, goal_x in ((1.0, 1.1), (3.0, 3.1)):
        drv = Driver(_agent(), _band(x0, 9.0))
        drv.act(move=False)
        assert drv.agent.goal_m is not None
        assert drv.agent.goal_m[0] == pytest.approx(goal_x)
    # facing east with the east edge nearer (band [1, 6.5]: the block 6.4-6.6 m is half known,
    # so it is the frontier block, 1.5 m away, against 3.9 m west)
    drv = Driver(_agent(), _band(1.0, 6.5), heading=0.0)
    drv.act(move=False)
    assert drv.agent.goal_m[0] == pytest.approx(6.5)
    assert drv.agent.replans == {"reached": 1}  # no goal yet: the first plan


def test_no_replan_without_an_event_even_past_any_period():
    drv = Driver(_agent(), _band(1.0, 9.0))
    drv.act(move=False)
    goal = drv.agent.goal_m.copy()
    for _ in range(60):  # 60 steps of progress, 3 m of the 3.9 m way: no event
        drv.act()
    assert drv.plans() == 1 and drv.agent.last_plan_step == 1
    assert np.array_equal(drv.agent.goal_m, goal)
    assert drv.pose[0] < 2.1


def test_periodic_variant_replans_every_replan_steps():
    drv = Driver(_agent(replan="periodic", replan_steps=30), _band(1.0, 9.0))
    drv.act(move=False)
    for _ in range(60):
        drv.act()
    assert drv.agent.replans == {"reached": 1, "period": 2}  # steps 31 and 61


def test_replans_when_the_goal_is_no_longer_a_frontier():
    drv = Driver(_agent(), _band(1.0, 9.0))
    drv.act(move=False)
    for _ in range(5):
        drv.act()
    assert drv.plans() == 1
    drv.map.cells[:, : int(1.0 / CELL_M)] = FREE  # the unknown west of the goal is now known
    drv.act()
    assert drv.agent.replans == {"reached": 1, "not_frontier": 1}
    assert drv.agent.goal_m[0] > 8.0  # the east edge is the only frontier left
    for _ in range(5):
        drv.act()
    assert drv.plans() == 2


def test_replans_on_no_progress():
    drv = Driver(_agent(), _band(1.0, 9.0))
    drv.act(move=False)
    drv.act()  # progress
    assert drv.plans() == 1
    drv.act(move=False)  # the same pose again: no progress
    assert drv.agent.replans == {"reached": 1, "no_progress": 1}


def test_replans_when_the_goal_is_reached():
    drv = Driver(_agent(), _band(3.0, 9.0))
    drv.act(move=False)
    steps = 0
    while drv.plans() == 1 and steps < 100:
        drv.act()
        steps += 1
    # 1.9 m at 5 cm a step, the last waypoint within the follower's tolerance
    assert drv.agent.replans == {"reached": 2} and 36 <= steps <= 40
    assert drv.agent.replan_reason == "reached"


def test_replans_when_a_sensed_obstacle_blocks_the_path_near_the_robot():
    drv = Driver(_agent(), _band(1.0, 9.0))
    drv.act(move=False)
    drv.act()
    revision = drv.map.obstacle_revision
    for _ in range(3):  # an unchanged obstacle revision is no event
        drv.act()
    assert drv.plans() == 1
    # a wall across the band 0.5 m ahead, with a gap at its north end: the path must change
    col = int((drv.pose[0] - 0.5) / CELL_M)
    drv.map.cells[: SHAPE[0] - 20, col : col + 2] = OCCUPIED
    drv.map.replace(drv.map.cells)  # a new obstacle revision, as sensing an obstacle gives
    assert drv.map.obstacle_revision == revision + 1
    drv.act()
    assert drv.agent.replans == {"reached": 1, "blocked": 1}
    # round the wall's end is now farther than the east edge (3.9 m of path and a half turn)
    assert drv.agent.goal_m[0] > 8.0


def test_goal_still_frontier_on_known_blocks():
    cells = _band(1.0, 9.0).cells  # blocks of 4 cells (0.2 m); the band starts at block col 5
    block = 4
    assert goal_still_frontier(cells, block, 15, 5)  # touches the unknown block (15, 4)
    assert not goal_still_frontier(cells, block, 15, 6)  # inside the band
    assert not goal_still_frontier(cells, block, 15, 4)  # unknown itself
    assert not goal_still_frontier(cells, block, 15, 60)  # outside the map
    cells[60:64, 16:20] = FREE  # the west neighbour (15, 4) known ...
    assert not goal_still_frontier(cells, block, 15, 5)
    cells[60:64, 16:18] = UNKNOWN  # ... then 8 of its 16 cells unknown: not more than half
    assert not goal_still_frontier(cells, block, 15, 5)
    cells[60, 18] = UNKNOWN  # 9 of 16
    assert goal_still_frontier(cells, block, 15, 5)
    cells[63, 23] = OCCUPIED  # one obstacle cell in block (15, 5)
    assert not goal_still_frontier(cells, block, 15, 5)
