"""Frontier-based exploration without coordination (Yamauchi 1997): the no-coordination baseline.

Each robot explores alone: it goes to the nearest frontier of its own map by path distance
(``selection = "nearest"``) and re-plans on Yamauchi's events only (``replan = "events"``):
the goal is reached, the goal is no longer a frontier (``goal_still_frontier``), or the robot
made no progress -- on the first step without progress along its path, or when a newly sensed
obstacle blocks the path near the robot (it could make none along it). ARS and PRS build on
``FrontierAgent`` by overriding ``preferred_blocks`` (frontiers inside the robot's sector).

Named variants (docs/paper-map.md, "ARS: where the paper is silent, and departures"):
``replan = "periodic"`` also re-plans every ``replan_steps`` steps (and, with the nearest
frontier, does not watch the goal); ``selection = "gain"`` weighs information gain
(``navigation.frontier_cells.choose_by_gain``): unknown cells within r of the goal against the path
cost, goals up to about r inside the unknown, re-planned as soon as the goal is sensed (the
gain goal's "no longer a frontier"). ARS's rule before issue 34 was ``selection=gain
replan=periodic replan_steps=4``; SOS's roaming keeps it (``SOSParams``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from bullet_search.maps.cells import UNKNOWN
from bullet_search.navigation.follower import PathFollower
from bullet_search.navigation.frontier_cells import (
    UNKNOWN_BLOCK,
    FrontierChoice,
    choose_by_gain,
    choose_frontier,
    frontier_mask,
    gain_candidates,
    goal_still_frontier,
    information_gain,
)
from bullet_search.navigation.planner import (
    Lattice,
    NavGrid,
    crop,
    path_blocked_near,
    shortest_paths,
)
from bullet_search.navigation.pooling import Inflation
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

REPLAN_REASONS = ("reached", "period", "no_progress", "not_frontier", "blocked")
"""Why a frontier robot re-plans (``FrontierAgent.replans``): goal reached (or none),
``replan_steps`` passed (``replan="periodic"`` only), a step without progress, the goal no
longer a frontier (the gain goal: sensed), a newly sensed obstacle on the path near the robot."""

STILL_TURN_RAD = 0.05
"""A step turning less than this (and moving < 5 % of γ) made no progress."""


@dataclass(frozen=True)
class FrontierParams(StrategyParams):
    """Parameters of frontier exploration (shared by ARS, PRS and SOS)."""

    replan: str = param(
        "events",
        choices=("events", "periodic"),
        doc="re-plan on Yamauchi's events (goal reached / no longer a frontier, no progress)"
        " or also every replan_steps",
    )
    replan_steps: int = param(
        30, ge=1, le=10_000_000, doc='replan="periodic": re-plan at least this often'
    )
    block_cells: int = param(
        4, ge=1, le=64, doc="planning-grid block, in map cells (4 x 5 cm = 0.2 m)"
    )
    min_frontier_m: float = param(
        0.0, ge=0, le=100, doc="ignore frontiers nearer than this when farther ones exist"
    )
    near_m: float = param(
        6.0, gt=0, le=1000, doc="first search radius for the nearest frontier (speed)"
    )
    turn_cost_m: float = param(
        1.5, ge=0, le=1000, doc="metres of path a half-turn is worth when choosing a frontier"
    )
    selection: str = param(
        "nearest",
        choices=("nearest", "gain"),
        doc="nearest frontier (Yamauchi) or information gain (unknown within r vs path cost)",
    )
    gain_path_cost: float = param(
        1.0,
        ge=0,
        le=1000,
        doc="gain: a path metre costs this x 2r cells per cell (what it could sense)",
    )
    goal_depth_r: float = param(
        1.0, ge=0, le=20, doc="gain: goals up to this many r inside the unknown"
    )
    gain_window_r: float = param(
        2.5, gt=0, le=20, doc="gain: first search a window this many r around the robot (speed)"
    )


@dataclass(frozen=True)
class MeetingFrontierParams(FrontierParams):
    """Frontier parameters of a strategy that coordinates at meetings (ARS, PRS, SOS)."""

    map_reply: str = param(
        "tree",
        choices=("tree", "broadcast"),
        doc='Alg. 2\'s reply: "tree" H and X_j, maps as Alg. 1 fused them; "broadcast" the'
        " leader's fused map to all",
    )

    def replies_fused_map(self) -> bool:
        """The variant ``map_reply="broadcast"`` (``Strategy.replies_fused_map``)."""
        return self.map_reply == "broadcast"


@dataclass(frozen=True)
class GainFrontierParams(FrontierParams):
    """Frontier parameters with goals by information gain, re-planned every 4 steps.

    ARS's defaults before issue 34 (now its named variant ``--param selection=gain
    replan=periodic replan_steps=4``); the base of SOS's roaming parameters.
    """

    replan: str = param(
        "periodic",
        choices=("events", "periodic"),
        doc="re-plan on Yamauchi's events (goal reached / no longer a frontier, no progress)"
        " or also every replan_steps",
    )
    replan_steps: int = param(
        4, ge=1, le=10_000_000, doc='replan="periodic": re-plan at least this often'
    )
    selection: str = param(
        "gain",
        choices=("nearest", "gain"),
        doc="nearest frontier (Yamauchi) or information gain (unknown within r vs path cost)",
    )


class FrontierAgent(Agent):
    """A robot that always heads for its nearest frontier."""

    def __init__(
        self,
        robot_id: int,
        ctx: StrategyContext,
        rng: np.random.Generator,
        params: FrontierParams,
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
        # obstacles grown by the body radius, re-grown only where the map changed (bullet)
        self.inflation = Inflation(ctx.inflate_cells) if ctx.inflate_cells > 0 else None
        self._last_xy: np.ndarray | None = None  # the pose when the robot last drove
        self._stalled_steps = 0
        self._goal_was_unknown = False
        self._preferring = False  # the last plan had preferred blocks (a sector)
        self.plans_outside_preferred = 0  # goals taken outside them: none reachable inside
        self.replan_reason: str | None = None  # why the last needs_plan asked for a plan
        self.replans: dict[str, int] = {}  # plans made, by reason (REPLAN_REASONS)

    # --- hooks for derived strategies -------------------------------------------------------
    def preferred_blocks(self, view: RobotView, grid: NavGrid) -> np.ndarray | None:
        """Blocks whose frontiers are preferred (None: no preference)."""
        return None

    def nav_grid(self, view: RobotView) -> NavGrid:
        return NavGrid.from_map(
            view.map.cells,
            self.ctx.cell_m,
            self.params.block_cells,
            self.ctx.inflate_cells,
            inflation=self.inflation,
        )

    # --- decision ---------------------------------------------------------------------------
    def needs_plan(self, view: RobotView) -> bool:
        """Re-plan now? Goal reached, goal no longer a frontier, no progress (Yamauchi's
        events); with ``replan="periodic"`` also every ``replan_steps`` steps."""
        self.replan_reason = self._replan_reason(view)
        if self.replan_reason is None:
            return False
        self.replans[self.replan_reason] = self.replans.get(self.replan_reason, 0) + 1
        return True

    def _replan_reason(self, view: RobotView) -> str | None:
        periodic = self.params.replan == "periodic"
        if self.follower.done:
            return "reached"
        if periodic and view.step - self.last_plan_step >= self.params.replan_steps:
            return "period"
        if self._stalled_steps > 0:  # the first step without progress along the path
            return "no_progress"
        if self.params.selection == "gain":
            if self._goal_sensed(view):
                return "not_frontier"
        elif not periodic and not self._goal_still_frontier(view):
            return "not_frontier"
        if self._path_blocked(view):
            return "blocked"
        return None

    def _goal_still_frontier(self, view: RobotView) -> bool:
        """Is the nearest-frontier goal's block still a frontier of the robot's map?"""
        if self.goal_m is None:
            return True
        block = self.params.block_cells
        row = int(self.goal_m[1] / self.ctx.cell_m) // block
        col = int(self.goal_m[0] / self.ctx.cell_m) // block
        return goal_still_frontier(view.map.cells, block, row, col)

    def _path_blocked(self, view: RobotView) -> bool:
        """A newly sensed obstacle blocks the path near the robot (no progress along it)."""
        if view.map.obstacle_revision != self.planned_obstacle_revision:
            self.planned_obstacle_revision = view.map.obstacle_revision
            block = self.params.block_cells
            return path_blocked_near(
                view.map.cells,
                self.ctx.cell_m,
                self.follower.path_m,
                view.xy_m,
                self.ctx.r_m + block * self.ctx.cell_m,
                self.ctx.inflate_cells + block // 2,
            )
        return False

    def _goal_sensed(self, view: RobotView) -> bool:
        """True when the goal's block, mostly unknown when chosen, is now mostly known."""
        if self.goal_m is None or not self._goal_was_unknown:
            return False
        return self._goal_known(view)

    def _goal_known(self, view: RobotView) -> bool:
        if self.goal_m is None:
            return True
        block = self.params.block_cells
        cells = view.map.cells
        col = int(self.goal_m[0] / self.ctx.cell_m) // block * block
        row = int(self.goal_m[1] / self.ctx.cell_m) // block * block
        win = cells[row : row + block, col : col + block]
        return win.size == 0 or float(np.mean(win == UNKNOWN)) <= UNKNOWN_BLOCK

    def _plan_by_gain(
        self, view: RobotView, grid: NavGrid, preferred: np.ndarray | None
    ) -> FrontierChoice | None:
        """Information-gain goal selection (``choose_by_gain``), in a window first.

        The window spans ``gain_window_r`` x r around the robot. Its choice is kept when its
        path is clearly inside the window (exact there) and its utility beats the best any
        goal outside could have (the largest gain, π r², minus the cost of reaching the
        window's edge); otherwise the whole map is searched.
        """
        r_m = self.ctx.r_m
        depth_m = self.params.goal_depth_r * r_m
        cells_per_m = self.params.gain_path_cost * 2.0 * self.ctx.r_cells / self.ctx.cell_m
        turn = self.params.turn_cost_m
        half = max(int(self.params.gain_window_r * r_m / grid.block_m), 2)
        size = 2 * half + 1
        win, sl = grid.window(view.xy_m, half)
        if self.window_lattice is None or self.window_lattice.shape != win.shape:
            self.window_lattice = Lattice(win.shape)
        near = shortest_paths(win, view.xy_m, self.window_lattice)
        win_gain = information_gain(win, r_m)
        win_pref = None if preferred is None else crop(preferred, sl, size)
        choice = choose_by_gain(
            near,
            gain_candidates(win, frontier_mask(win), depth_m),
            win_gain,
            cells_per_m,
            win_pref,
            view.pose,
            turn,
        )
        edge_m = 0.8 * half * grid.block_m
        if choice is not None:
            best_outside = np.pi * self.ctx.r_cells**2 - cells_per_m * edge_m
            if (
                (preferred is None or choice.preferred)
                and choice.distance_m <= edge_m
                and choice.utility >= best_outside
            ):
                return choice
        assert self.lattice is not None
        candidates = gain_candidates(grid, frontier_mask(grid), depth_m)
        gain = information_gain(grid, r_m)
        limit_m = np.inf
        if choice is not None and (preferred is None or choice.preferred):
            limit_m = self._search_limit_m(
                grid, view, choice, half, win_gain, candidates, gain, cells_per_m
            )
        paths = shortest_paths(grid, view.xy_m, self.lattice, limit_m=limit_m)
        return choose_by_gain(paths, candidates, gain, cells_per_m, preferred, view.pose, turn)

    def _search_limit_m(
        self,
        grid: NavGrid,
        view: RobotView,
        choice: FrontierChoice,
        half: int,
        win_gain: np.ndarray,
        candidates: np.ndarray,
        gain: np.ndarray,
        cells_per_m: float,
    ) -> float:
        """How far the whole-map search for a better goal than the window's choice need go.

        The window's goal is a goal of the whole map too (a candidate, preferred when the
        choice was), reached at most as far (the window is a crop of the map), so its utility
        there is at least the window's plus the gain the crop hid. A goal farther than
        (largest gain - that utility) / cost per metre cannot beat it: the search stops there
        and chooses the same goal (argmax ties stay with the lowest index, the limit only
        drops strictly worse goals). Without the limit the whole-map searches were a third of
        an ARS run (benchmarks/results-timings.md). Returns inf when the window's goal is no
        candidate of the map (a crop's edge).
        """
        size = 2 * half + 1
        wr, wc = divmod(int(choice.node), size)
        row, col = grid.node_of(view.xy_m)
        r, c = int(row) - half + wr, int(col) - half + wc
        if not (0 <= r < grid.shape[0] and 0 <= c < grid.shape[1]) or not candidates[r, c]:
            return float(np.inf)
        if gain[r, c] < 1.0:  # choose_by_gain's min_gain_cells
            return float(np.inf)
        utility = choice.utility + float(gain[r, c]) - float(win_gain[wr, wc])
        best_gain = float(gain[candidates].max())
        return max((best_gain - utility) / cells_per_m, 0.0) * (1.0 + 1e-9) + 1e-6

    def plan(self, view: RobotView) -> None:
        grid = self.nav_grid(view)
        if self.lattice is None or self.lattice.shape != grid.shape:
            self.lattice = Lattice(grid.shape)
        preferred = self.preferred_blocks(view, grid)
        self._preferring = preferred is not None
        if self.params.selection == "gain":
            self._adopt(view, self._plan_by_gain(view, grid, preferred), grid)
            return
        frontiers = frontier_mask(grid)
        min_m = self.params.min_frontier_m
        # search a window around the robot first (cheap); the whole map only if that fails
        half = max(int(self.params.near_m / grid.block_m), 2)
        size = 2 * half + 1
        win, sl = grid.window(view.xy_m, half)
        if self.window_lattice is None or self.window_lattice.shape != win.shape:
            self.window_lattice = Lattice(win.shape)
        turn = self.params.turn_cost_m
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
        self._adopt(view, choice, grid)

    def _adopt(self, view: RobotView, choice: FrontierChoice | None, grid: NavGrid) -> None:
        """Take ``choice`` as the new goal (or none). After two steps without progress the
        path starts at the centre of the robot's own block: block centres are joined by
        obstacle-free edges, the robot's off-centre position may not be."""
        self.last_plan_step = view.step
        self.planned_obstacle_revision = view.map.obstacle_revision
        if choice is None or len(choice.path_m) == 0:
            self.follower.clear()
            self.goal_m = None
            self.exhausted = choice is None
            return
        self.exhausted = False
        if self._preferring and not choice.preferred:
            self.plans_outside_preferred += 1
        self.goal_m = choice.goal_m
        self._goal_was_unknown = not self._goal_known(view)
        path = choice.path_m
        if self._stalled_steps >= 2:
            row, col = grid.node_of(view.xy_m)
            centre = grid.centre_m(np.array([row]), np.array([col]))
            path = np.vstack([centre, path])
        self.follower.set(path)

    def _track_progress(self, view: RobotView) -> None:
        """Count consecutive steps a commanded path brought no progress: moved < 5 % of γ
        and turned < ``STILL_TURN_RAD`` (a robot turning in place is making progress)."""
        if self._last_xy is None:
            self._stalled_steps = 0
            return
        moved = float(np.hypot(*(view.xy_m[:2] - self._last_xy[:2])))
        turned = abs((float(view.pose[2] - self._last_xy[2]) + np.pi) % (2 * np.pi) - np.pi)
        still = moved < 0.05 * self.ctx.gamma * self.ctx.cell_m and turned < STILL_TURN_RAD
        self._stalled_steps = self._stalled_steps + 1 if still else 0

    def explore(self, view: RobotView) -> Action:
        """One step of frontier exploration."""
        self._track_progress(view)
        self.follower.advance(view.xy_m)
        if self.needs_plan(view):
            self.plan(view)
        if self.follower.done:
            self._last_xy = None
            return Idle()
        self._last_xy = view.pose.copy()
        return FollowPath(self.follower.path_m)

    def act(self, view: RobotView) -> Action:
        return self.explore(view)

    def on_map_replaced(self) -> None:
        self.follower.clear()
        self._last_xy = None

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
        self.params = ctx.params_as(FrontierParams)

    def make_agent(self, robot_id: int) -> Agent:
        return FrontierAgent(robot_id, self.ctx, self.rng, self.params)
