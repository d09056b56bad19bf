"""Frontier-based exploration without coordination (Yamauchi 1997): the no-coordination baseline.

Each robot explores alone: it goes to the nearest frontier of its own map by path distance,
re-planning when it reaches it, when a newly seen obstacle blocks its path, or every
``replan_steps`` steps. ARS and PRS build on ``FrontierAgent`` by overriding
``preferred_blocks`` (frontiers inside the robot's sector).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from bullet_search.navigation.follower import PathFollower
from bullet_search.navigation.frontier import choose_frontier, frontier_mask
from bullet_search.navigation.planner import (
    Lattice,
    NavGrid,
    crop,
    path_blocked_near,
    shortest_paths,
)
from bullet_search.strategies.base import (
    Action,
    Agent,
    FollowPath,
    Idle,
    RobotView,
    Strategy,
    StrategyContext,
)
from bullet_search.strategies.params import StrategyParams, param


@dataclass(frozen=True)
class FrontierParams(StrategyParams):
    """Parameters of frontier exploration (shared by ARS, PRS and SOS)."""

    replan_steps: int = param(30, ge=1, doc="re-plan at least this often")
    block_cells: int = param(4, ge=1, doc="planning-grid block, in map cells (4 x 5 cm = 0.2 m)")
    min_frontier_m: float = param(
        0.0, ge=0, doc="ignore frontiers nearer than this when farther ones exist"
    )
    near_m: float = param(6.0, gt=0, doc="first search radius for the nearest frontier (speed)")
    turn_cost_m: float = param(
        1.5, ge=0, doc="metres of path a half-turn is worth when choosing a frontier"
    )


class FrontierAgent(Agent):
    """A robot that always heads for its nearest frontier."""

    def __init__(
        self,
        robot_id: int,
        ctx: StrategyContext,
        rng: np.random.Generator,
        params: Mapping[str, Any],
    ) -> None:
        super().__init__(robot_id, ctx, rng)
        self.params = params
        self.follower = PathFollower(ctx.waypoint_tolerance_m)
        self.last_plan_step = -(10**9)
        self.planned_obstacle_revision = -1
        self.goal_m: np.ndarray | None = None
        self.exhausted = False
        self.lattice: Lattice | None = None
        self.window_lattice: Lattice | None = None

    # --- hooks for derived strategies -------------------------------------------------------
    def preferred_blocks(self, view: RobotView, grid: NavGrid) -> np.ndarray | None:
        """Blocks whose frontiers are preferred (None: no preference)."""
        return None

    def nav_grid(self, view: RobotView) -> NavGrid:
        return NavGrid.from_map(
            view.map.cells, self.ctx.cell_m, int(self.params["block_cells"]), self.ctx.inflate_cells
        )

    # --- decision ---------------------------------------------------------------------------
    def needs_plan(self, view: RobotView) -> bool:
        if self.follower.done:
            return True
        if view.step - self.last_plan_step >= int(self.params["replan_steps"]):
            return True
        if view.map.obstacle_revision != self.planned_obstacle_revision:
            self.planned_obstacle_revision = view.map.obstacle_revision
            block = int(self.params["block_cells"])
            return path_blocked_near(
                view.map.cells,
                self.ctx.cell_m,
                self.follower.path_m,
                view.xy_m,
                self.ctx.r_m + block * self.ctx.cell_m,
                self.ctx.inflate_cells + block // 2,
            )
        return False

    def plan(self, view: RobotView) -> None:
        grid = self.nav_grid(view)
        if self.lattice is None or self.lattice.shape != grid.shape:
            self.lattice = Lattice(grid.shape)
        frontiers = frontier_mask(grid)
        preferred = self.preferred_blocks(view, grid)
        min_m = float(self.params["min_frontier_m"])
        # search a window around the robot first (cheap); the whole map only if that fails
        half = max(int(float(self.params["near_m"]) / grid.block_m), 2)
        size = 2 * half + 1
        win, sl = grid.window(view.xy_m, half)
        if self.window_lattice is None or self.window_lattice.shape != win.shape:
            self.window_lattice = Lattice(win.shape)
        turn = float(self.params["turn_cost_m"])
        near = shortest_paths(win, view.xy_m, self.window_lattice)
        choice = choose_frontier(
            near,
            crop(frontiers, sl, size),
            min_m,
            None if preferred is None else crop(preferred, sl, size),
            view.pose,
            turn,
        )
        # a window path may be a long detour that the whole map would shorten: accept it only
        # when it is clearly inside the window's radius (exact there, turn cost included)
        if (
            choice is None
            or (preferred is not None and not choice.preferred)
            or choice.distance_m + turn > 0.8 * half * grid.block_m
        ):
            paths = shortest_paths(grid, view.xy_m, self.lattice)
            choice = choose_frontier(paths, frontiers, min_m, preferred, view.pose, turn)
        self.last_plan_step = view.step
        self.planned_obstacle_revision = view.map.obstacle_revision
        if choice is None or len(choice.path_m) == 0:
            self.follower.clear()
            self.goal_m = None
            self.exhausted = choice is None
            return
        self.exhausted = False
        self.goal_m = choice.goal_m
        self.follower.set(choice.path_m)

    def explore(self, view: RobotView) -> Action:
        """One step of frontier exploration."""
        self.follower.advance(view.xy_m)
        if self.needs_plan(view):
            self.plan(view)
        if self.follower.done:
            return Idle()
        return FollowPath(self.follower.path_m)

    def act(self, view: RobotView) -> Action:
        return self.explore(view)

    def on_map_replaced(self) -> None:
        self.follower.clear()

    def snapshot(self) -> dict[str, Any]:
        return {"goal_m": None if self.goal_m is None else [float(v) for v in self.goal_m]}


class FrontierStrategy(Strategy):
    """No coordination: every robot explores its own frontiers."""

    name = "frontier"
    coordinates = False
    description = "frontier-based exploration, no coordination (Yamauchi 1997)"

    params_type = FrontierParams

    def __init__(self, ctx: StrategyContext, rng: np.random.Generator) -> None:
        super().__init__(ctx, rng)
        self.params = self.parse_params(ctx.params)

    def make_agent(self, robot_id: int) -> Agent:
        return FrontierAgent(robot_id, self.ctx, self.rng, self.params)
