"""PRS's robot: explores its sector, turns back in time for the rendezvous, waits there
(periodic rendezvous, ``strategies/prs.py``; after Hourani et al. 2013, paper section IV-A).

``PRSAgent`` is a frontier robot with a team schedule in its own memory: the team, the next
rendezvous (point and step), its sector. ``must_return`` is the turn-back rule (the way back
from here on the robot's map, its driving time with a safety margin, against the steps left
to t_r); the parameters are ``PRSParams`` (the strategy module's docstring gives the rules).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from bullet_search.coordination.sectors import Sector
from bullet_search.maps.cells import UNKNOWN
from bullet_search.navigation.planner import (
    Lattice,
    NavGrid,
    ShortestPaths,
    path_blocked,
    shortest_paths,
)
from bullet_search.strategies.ars import sector_blocks
from bullet_search.strategies.base import (
    Action,
    FollowPath,
    Idle,
    RobotView,
    StrategyContext,
)
from bullet_search.strategies.frontier import FrontierAgent, MeetingFrontierParams
from bullet_search.strategies.params import param
from bullet_search.strategies.prs_schedule import (
    FIRST_A_STEPS,
    Rendezvous,
    return_steps_needed,
)


@dataclass(frozen=True)
class PRSParams(MeetingFrontierParams):
    """Parameters of periodic rendezvous (besides the frontier ones)."""

    paper_sections = {"b_steps": "II: t_r = 2a + b", "first_a_steps": "II: t_r = 2a + b"}

    b_steps: int = param(100, ge=0, le=10_000_000, doc="exploration allowance b of t_r = 2a + b")
    first_a_steps: int = param(FIRST_A_STEPS, ge=0, le=10_000_000, doc="a for the first rendezvous")
    grace_steps: int = param(
        30,
        ge=0,
        le=10_000_000,
        doc="how long the team waits at the point for a late member after t_r",
    )
    margin_steps: int = param(
        10, ge=0, le=10_000_000, doc="safety margin of the turn-back rule, steps"
    )
    margin_rel: float = param(
        0.1, ge=0, le=100, doc="... plus this share of the estimated driving time"
    )
    return_unknown_cost: float = param(
        4.0, ge=0, le=1000, doc="extra metres a metre through unknown cells costs on the way back"
    )
    refresh_steps: int = param(
        20,
        ge=0,
        le=10_000_000,
        doc="re-run Dijkstra from the point at most this often while exploring",
    )
    outbound_interrupted: bool = param(
        False, doc="also count the drive out from the point as travel"
    )
    serendipity: bool = param(
        False, doc="a whole team together before t_r holds the rendezvous at once"
    )
    balance_sectors: bool = param(
        True, doc="sectors at a rendezvous share the unknown within reach evenly"
    )
    balance_offsets: int = param(72, ge=1, le=3600, doc="rotations of the sector boundaries tried")


DEFAULTS: dict[str, Any] = PRSParams().to_dict()  # the defaults as a plain dict (read-only use)


EXPLORING, RETURNING, WAITING = "exploring", "returning", "waiting"


class PRSAgent(FrontierAgent):
    """A frontier robot with a team schedule: explores its sector, returns in time, waits."""

    def __init__(
        self,
        robot_id: int,
        ctx: StrategyContext,
        rng: np.random.Generator,
        params: PRSParams,
    ) -> None:
        super().__init__(robot_id, ctx, rng, params)
        self.params: PRSParams = params
        self.team: tuple[int, ...] = (robot_id,)
        self.rendezvous: Rendezvous | None = None
        self.sector: Sector | None = None
        self.rendezvous_count = 0  # schedules this robot has been part of (a = 50 only at 0)
        self.mode = EXPLORING
        self.step_m = ctx.max_speed_mps * ctx.dt_s
        self.arrive_m = 0.5 * ctx.comm_range_m
        self.turned_back_steps: list[int] = []  # when it started back (for tests and plots)
        self.arrived_steps: list[int] = []
        self.drops: list[dict[str, int]] = []  # schedules it gave up on: {"index", "step"}
        self.outbound_steps = 0  # steps driven out from a point before sensing anything new
        self.stuck_replans = 0  # return paths re-planned after a step without progress
        self._outbound_rev: int | None = None
        self._outbound = False
        self._field: ShortestPaths | None = None
        self._field_key: tuple | None = None
        self._field_rev = -1
        self._field_map_rev = -1
        self._field_step = -(10**9)
        self._return_rev = -1
        self._mask_key: tuple | None = None
        self._mask: np.ndarray | None = None

    # --- the leader's reply -----------------------------------------------------------------
    def assign(
        self,
        rendezvous: Rendezvous | None,
        team: tuple[int, ...],
        sector: Sector | None,
        fresh: bool,
    ) -> None:
        """Take the team's schedule (``fresh``: a newly planned one, so head out again)."""
        self.team = tuple(sorted(int(t) for t in team))
        if rendezvous is not None and rendezvous != self.rendezvous:
            self.rendezvous_count += 1
        self.rendezvous = rendezvous
        self.sector = sector
        self.follower.clear()
        if fresh or rendezvous is None:
            self.mode = EXPLORING
            self._outbound = True
            self._outbound_rev = None

    def leave_team(self, step: int) -> None:
        """Give up a schedule nobody renewed: explore alone until the next meeting."""
        if self.rendezvous is not None:
            self.drops.append({"index": self.rendezvous.index, "step": int(step)})
        self.rendezvous = None
        self.team = (self.robot_id,)
        self.sector = None
        self.mode = EXPLORING
        self.follower.clear()

    # --- frontier preference ----------------------------------------------------------------
    def preferred_blocks(self, view: RobotView, grid: NavGrid) -> np.ndarray | None:
        if self.sector is None:
            return None
        key = (self.sector, grid.shape, grid.block_m)
        if key != self._mask_key:
            self._mask_key = key
            self._mask = sector_blocks(self.sector, grid)
        return self._mask

    # --- distance back to the point ---------------------------------------------------------
    def _refresh_field(self, view: RobotView) -> ShortestPaths:
        rv = self.rendezvous
        assert rv is not None
        cost = self.params.return_unknown_cost
        if cost > 0:
            # the way back runs over known ground where it can: a path through unknown cells
            # may end at a wall found on the way, too late (world3, N = 2, seed 8: 3 m of
            # detour found while returning, the robot came after t_r + grace, the team broke up)
            cells = view.map.cells
            grid = NavGrid.from_map(
                cells,
                self.ctx.cell_m,
                self.params.block_cells,
                self.ctx.inflate_cells,
                soft_mask=cells == UNKNOWN,
                soft_cost=cost,
                inflation=self.inflation,
            )
        else:
            grid = self.nav_grid(view)
        if self.lattice is None or self.lattice.shape != grid.shape:
            self.lattice = Lattice(grid.shape)
        self._field = shortest_paths(grid, np.asarray(rv.point_m), self.lattice)
        self._field_key = (rv.index, rv.point_m)
        self._field_rev = view.map.obstacle_revision
        self._field_map_rev = view.map.revision
        self._field_step = view.step
        return self._field

    def _lookup(self, field: ShortestPaths, xy: np.ndarray) -> tuple[float, int]:
        """(path distance in metres from the point to ``xy``, block to start back from).

        The best of the robot's own block and its 8 neighbours: the field's distance to the
        block's centre plus the straight stretch from the robot to that centre. (inf, -1) when
        none is reachable.
        """
        grid = field.grid
        r0, c0 = grid.node_of(xy)
        rows, cols = grid.shape
        x, y = float(xy[0]), float(xy[1])
        size = grid.block_m
        best, best_node = math.inf, -1
        for r in range(max(r0 - 1, 0), min(r0 + 2, rows)):  # row-major: lowest index on ties
            for c in range(max(c0 - 1, 0), min(c0 + 2, cols)):
                node = r * cols + c
                d = float(field.dist[node])
                if d == math.inf:
                    continue
                cx = (c + grid.origin[1] + 0.5) * size
                cy = (r + grid.origin[0] + 0.5) * size
                total = d + math.hypot(x - cx, y - cy)
                if total < best:
                    best, best_node = total, node
        return best, best_node

    def distance_back_m(self, view: RobotView) -> float:
        """Path distance from the robot to the rendezvous point on its own map (metres; a
        metre through unknown cells counts 1 + ``return_unknown_cost``)."""
        rv = self.rendezvous
        assert rv is not None
        field = self._field
        stale = field is None or self._field_key != (rv.index, rv.point_m)
        if stale:
            field = self._refresh_field(view)
        assert field is not None
        dist, _ = self._lookup(field, view.xy_m)
        soft = self.params.return_unknown_cost > 0
        changed = view.map.obstacle_revision != self._field_rev or (
            soft and view.map.revision != self._field_map_rev
        )
        if not stale and changed:
            # obstacles lengthen paths, newly known cells (with the unknown's extra cost)
            # shorten them: refresh when the field is old, or every refresh/4 steps once the
            # turn-back may be near, and (extra cost) before the rule fires on a stale field
            left = rv.step - view.step
            need = self.steps_needed(dist)
            refresh = self.params.refresh_steps
            age = view.step - self._field_step
            if (
                age >= refresh
                or (need + refresh >= left and age >= max(refresh // 4, 1))
                or (soft and need >= left and age > 0)
            ):
                field = self._refresh_field(view)
                dist, _ = self._lookup(field, view.xy_m)
        elif not math.isfinite(dist) and self._field_step != view.step:
            field = self._refresh_field(view)
            dist, _ = self._lookup(field, view.xy_m)
        return dist

    def steps_needed(self, distance_m: float) -> float:
        """Steps to drive back ``distance_m``: only to within ``arrive_m`` of the point."""
        return return_steps_needed(
            max(distance_m - self.arrive_m, 0.0),
            self.step_m,
            self.params.margin_steps,
            self.params.margin_rel,
        )

    def must_return(self, view: RobotView) -> bool:
        """The turn-back rule: steps needed to drive back (with margin) >= steps left to t_r."""
        rv = self.rendezvous
        assert rv is not None
        left = rv.step - view.step
        dist = self.distance_back_m(view)
        if not math.isfinite(dist):
            return False  # no known way back: keep exploring (the team will drop this robot)
        return self.steps_needed(dist) >= left

    def _return_path(self, view: RobotView) -> np.ndarray:
        rv = self.rendezvous
        assert rv is not None
        field = self._field
        if (
            field is None
            or self._field_key != (rv.index, rv.point_m)
            or self._field_rev != view.map.obstacle_revision
        ):
            field = self._refresh_field(view)
        _, node = self._lookup(field, view.xy_m)
        if self._stalled_steps >= 2:
            # stuck (e.g. the straight stretch to a neighbouring block cuts an obstacle's
            # corner): go through the centre of the robot's own block, as FrontierAgent does
            row, col = field.grid.node_of(view.xy_m)
            own = row * field.grid.shape[1] + col
            if math.isfinite(float(field.dist[own])):
                node = own
        if node < 0:
            return np.asarray([rv.point_m], dtype=float)  # unknown way: head straight for it
        return np.ascontiguousarray(field.path_m(node, drop_first=False)[::-1])

    # --- decision ---------------------------------------------------------------------------
    def _explore_step(self, view: RobotView) -> Action:
        action = self.explore(view)
        if self._outbound:
            if self._outbound_rev is None:
                self._outbound_rev = view.map.revision
            if view.map.revision != self._outbound_rev:
                self._outbound = False
            elif isinstance(action, FollowPath):
                self.outbound_steps += 1
                if self.params.outbound_interrupted:
                    return FollowPath(action.waypoints_m, True, "rendezvous_travel")
        return action

    def act(self, view: RobotView) -> Action:
        rv = self.rendezvous
        if rv is not None and view.step >= rv.step + self.params.grace_steps:
            self.leave_team(view.step)
            rv = None
        if rv is None:
            return self._explore_step(view)
        if self.mode == EXPLORING:
            if not self.must_return(view):
                return self._explore_step(view)
            self.mode = RETURNING
            self._outbound = False
            self.turned_back_steps.append(int(view.step))
            self.follower.clear()
            self._last_xy = None
        if self.mode == RETURNING:
            if float(np.hypot(*(view.xy_m - np.asarray(rv.point_m)))) <= self.arrive_m:
                self.mode = WAITING
                self.arrived_steps.append(int(view.step))
                self._last_xy = None
            else:
                # the first step without progress re-plans, the second starts from the own
                # block's centre (a robot stood 171 steps against a corner, missed the
                # rendezvous and broke up its team: world3, N = 2, seed 4)
                self._track_progress(view)
                self._last_xy = view.pose.copy()
                self.follower.advance(view.xy_m)
                replan = self.follower.done or self._stalled_steps > 0
                if replan:
                    self.stuck_replans += int(self._stalled_steps > 0)
                if not replan and view.map.obstacle_revision != self._return_rev:
                    replan = path_blocked(self.nav_grid(view), self.follower.path_m)
                self._return_rev = view.map.obstacle_revision
                if replan:
                    self.follower.set(self._return_path(view))
                if self.follower.done:
                    self.follower.set(np.asarray([rv.point_m], dtype=float))
                return FollowPath(self.follower.path_m, True, "rendezvous_travel")
        return Idle(True, "rendezvous_wait")

    def on_map_replaced(self) -> None:
        super().on_map_replaced()
        self._field = None

    def snapshot(self) -> dict[str, Any]:
        out = super().snapshot()
        out["mode"] = self.mode
        out["team"] = list(self.team)
        out["rendezvous"] = None if self.rendezvous is None else self.rendezvous.to_dict()
        out["sector"] = None if self.sector is None else self.sector.to_dict()
        return out
