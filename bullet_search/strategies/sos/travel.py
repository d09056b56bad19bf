"""How an SOS robot travels: soft-aware paths, followed and re-planned only on events.

``Navigator.follow(view, goal)`` keeps one path to one goal. With ``travel="bug"`` (the paper,
section III-B: "robots use straight lines to reach their respective exploration regions while
avoiding obstacles or soft obstacles", with Distance Bug) it runs Distance Bug on the robot's
own map with the known obstacles and the soft obstacles B = C U Z (eq. 5) blocking -- except the
soft components that hold the robot or the goal, which it must leave or enter -- and pulls the
cell-by-cell trace into straight legs. Only when that finds no way (within ``travel_bug_steps``
cell moves) is the robot trapped: it then runs Distance Bug on the obstacles alone and crosses
B (paper section III: "a robot can move through soft obstacles if it would otherwise be
trapped"); each such plan counts in ``trapped_crossings``. With the variant
``travel="dijkstra"`` it plans with ``dijkstra_travel.Traveller`` (shortest path with Z costs,
its own trapped rule). It plans when
the goal is new, when the path ran out short of it, or when a newly sensed obstacle blocks the
path within twice the sensing range of the robot (with ``travel="bug"`` it first repairs the
path: round the new obstacle to the path's next clear waypoint, ``Navigator._repair``), or when
the leg from the robot to its next waypoint runs into a known obstacle (a plan that cannot be
driven is never handed out: issue #15), and otherwise just trims the waypoints the robot has
reached or passed (a corner is not passed while the short cut past it is blocked). Every
plan's crossings of others' regions are reported to the robot's ``Interference``.
``step_out`` gets a robot out of an obstacle's clearance (bullet).
"""

from __future__ import annotations

import math

import numpy as np

from bullet_search.maps.cells import OCCUPIED, UNKNOWN
from bullet_search.navigation.bug_grid import path_length_m
from bullet_search.navigation.cell_walks import polyline_blocked_m, segment_blocked_m, xy_to_cell
from bullet_search.navigation.distance_bug import BugResult, distance_bug_path
from bullet_search.navigation.follower import PathFollower
from bullet_search.navigation.soft_bug import release_components
from bullet_search.strategies.base import RobotView, StrategyContext
from bullet_search.strategies.sos.dijkstra_travel import Traveller
from bullet_search.strategies.sos.knowledge import Interference
from bullet_search.strategies.sos.planning import (
    AgentMasks,
    clip_to_world,
    drop_passed,
    escape_point,
    nearest_unblocked_m,
    string_pull,
    world_inset_m,
)
from bullet_search.strategies.sos.region import regions_mask
from bullet_search.strategies.sos.sos_params import SOSParams
from bullet_search.strategies.sos.travel_sides import TRAVEL_SIDES, TravelSides


class Navigator:
    """One robot's travel state (module docstring)."""

    def __init__(
        self,
        ctx: StrategyContext,
        params: SOSParams,
        masks: AgentMasks,
        knowledge: Interference,
    ) -> None:
        self.ctx = ctx
        self.params = params
        self.masks = masks
        self.knowledge = knowledge
        self.cell_m = ctx.cell_m
        self.inset_m = world_inset_m(ctx)
        self.traveller = Traveller(
            ctx,
            params.block_cells,
            params.soft_cost,
            params.trap_cost,
            params.trap_factor,
            params.trap_slack_m,
        )
        self.bug = params.travel == "bug"
        self.trapped_crossings = 0  # travel plans that had to cross B (travel="bug")
        self.repairs = 0  # paths rerouted round a newly sensed obstacle (``_repair``)
        self.follower = PathFollower(ctx.waypoint_tolerance_m)
        self._goal: np.ndarray | None = None
        self._goal_plans = 0
        self._plan_revision = -1
        self.sides = TravelSides(ctx.cell_m, params.travel_bug_steps)

    def clear(self) -> None:
        """Drop the path and the goal."""
        self.follower.clear()
        self._goal = None

    def forget_goal(self) -> None:
        """The robot moves on its own (zigzag): a later ``follow`` plans afresh."""
        self._goal = None

    def _hard(self, view: RobotView) -> np.ndarray:
        return self.masks.hard(view.map.cells, view.map.obstacle_revision)

    def follow(self, view: RobotView, goal_m: np.ndarray) -> np.ndarray | None:
        """Waypoints towards ``goal_m`` now; None when no path is known (or ``max_plans``
        re-plans of this goal did not get there)."""
        goal = clip_to_world(goal_m, self.ctx.grid_shape, self.cell_m, self.inset_m)[0]
        if self._goal is None or not np.array_equal(goal, self._goal):
            self._goal = goal
            self._goal_plans = 0
            self.follower.clear()
        self.follower.advance(view.xy_m)
        line = self._line_mask(view)
        self._drop_passed(view, line)
        done = self.follower.done
        invalid = not done and self._path_invalid(view)
        if done or invalid or self._first_leg_blocked(view, line):
            self._goal_plans += 1
            if self._goal_plans > self.params.max_plans:
                return None
            repaired = invalid and self.bug and self._repair(view, line)
            if not repaired and not self._plan_to(view, goal):
                return None
            self._drop_passed(view, line)
            if self._first_leg_blocked(view, line):  # a plan that cannot be driven: none
                self.follower.clear()
                return None
        return self.follower.path_m

    def _drop_passed(self, view: RobotView, line: np.ndarray) -> None:
        """Drop the corners passed (``planning.drop_passed``), keeping one while the short cut
        past it would cross ``line`` or enter others' regions."""
        path = self.follower.path_m
        self.follower.set(
            drop_passed(path, view.xy_m, blocked=line, cell_m=self.cell_m, soft=self.masks.z)
        )

    def _line_mask(self, view: RobotView) -> np.ndarray:
        """The cells a leg from the robot must not cross: the known obstacles with their
        inflation, or (robot inside that inflation, bullet) the obstacle cells themselves."""
        hard = self._hard(view)
        row, col = xy_to_cell(view.xy_m, self.cell_m)
        if 0 <= row < hard.shape[0] and 0 <= col < hard.shape[1] and hard[row, col]:
            return view.map.cells == OCCUPIED
        return hard

    def _first_leg_blocked(self, view: RobotView, line: np.ndarray) -> bool:
        """Whether the leg from the robot to the first waypoint runs into a known obstacle: the
        robot could not drive it (grid backend: it stands still; issue #15)."""
        path = self.follower.path_m
        return len(path) > 0 and segment_blocked_m(view.xy_m, path[0], line, self.cell_m)

    def _plan_to(self, view: RobotView, goal_m: np.ndarray) -> bool:
        """A soft-aware path to ``goal_m`` (others' regions avoided unless trapped)."""
        hard = self._hard(view)
        goal = clip_to_world(goal_m, self.ctx.grid_shape, self.cell_m, self.inset_m)[0]
        goal = nearest_unblocked_m(goal, hard, self.cell_m)
        if goal is None:
            return False
        clear = self.masks.clear(view.map.cells, view.map.obstacle_revision)
        if self.bug:
            path = self._bug_path(view, goal, hard, clear)
        else:
            path = self.traveller.path(
                view.xy_m, goal, view.map.cells, hard, self.masks, self.knowledge.version, clear
            )
        if path is None or len(path) == 0:
            return False
        self.knowledge.note_path(view.xy_m, path)
        self.follower.set(path)
        self._plan_revision = view.map.obstacle_revision
        return True

    def _repair(self, view: RobotView, line: np.ndarray) -> bool:
        """Round a newly sensed obstacle back onto the path beyond it (``travel="bug"``).

        Distance Bug is reactive: a robot following a boundary keeps following it when more of
        the boundary comes into view. Planned again from scratch, it goes back to
        motion-to-goal, and where the line to the goal leads into a dead end it drives that
        dead end again at every re-plan: world1, N = 8, seed 31, robot 4 went 330 steps in
        and out of the wedge between a box and another robot's region, each trip sensing a
        few more cells of the box's far corner (``own`` 69 % of A(tau)). So the path is
        repaired instead: Distance Bug from the robot to the first waypoint past the blocked
        leg that is clear and leads on clear, then the old path from there; unless that way
        is more than 2r longer than the old one (then the whole way is planned again).
        """
        path = self.follower.path_m
        if len(path) < 2:
            return False
        hard = self._hard(view)
        pts = np.vstack([view.xy_m, path])
        blocked_leg = next(
            (
                i
                for i in range(len(pts) - 1)
                if segment_blocked_m(pts[i], pts[i + 1], line if i == 0 else hard, self.cell_m)
            ),
            None,
        )
        if blocked_leg is None:
            return False
        rows, cols = hard.shape
        rejoin = None
        for j in range(blocked_leg + 1, len(pts) - 1):  # the goal itself: plan the whole way
            row, col = xy_to_cell(pts[j], self.cell_m)
            if not (0 <= row < rows and 0 <= col < cols) or hard[row, col]:
                continue
            if not segment_blocked_m(pts[j], pts[j + 1], hard, self.cell_m):
                rejoin = j
                break
        if rejoin is None:
            return False
        old_m = path_length_m(pts[: rejoin + 1])
        local = self._detour(view, pts[rejoin], hard, old_m + 2.0 * self.ctx.r_m)
        if local is None:
            return False
        repaired = np.vstack([local, pts[rejoin + 1 :]])
        self.knowledge.note_path(view.xy_m, repaired)
        self.follower.set(repaired)
        self._plan_revision = view.map.obstacle_revision
        self.repairs += 1
        return True

    def _detour(
        self, view: RobotView, target: np.ndarray, hard: np.ndarray, max_m: float
    ) -> np.ndarray | None:
        """The shortest Distance Bug path of ``TRAVEL_SIDES`` from the robot to ``target``
        round the obstacles and B, each given up once longer than ``max_m`` or than the
        best so far (a repair costs no more than it could be worth); None when none is found
        that way, or the robot stands in a clearance."""
        start = view.xy_m
        row, col = xy_to_cell(start, self.cell_m)
        if hard[row, col]:
            return None
        clear = self.masks.clear(view.map.cells, view.map.obstacle_revision)
        ends = [start, target]
        soft = self._soft(view, ends)
        blocked = clear | release_components(soft, ends, self.cell_m)
        steps = min(self.params.travel_bug_steps, math.ceil(max_m / self.cell_m))
        best: BugResult | None = None
        for side in TRAVEL_SIDES:
            result = distance_bug_path(
                start,
                target,
                blocked,
                self.cell_m,
                steps,
                side=side,
                outside_blocked=True,
                max_length_m=max_m if best is None else best.length_m,
            )
            if result.reached and (best is None or result.length_m < best.length_m):
                best = result
        if best is None:
            return None
        path = best.path_m
        if len(path) > 1:
            return string_pull(path[0], path[1:], clear | soft, self.cell_m)
        return path.reshape(-1, 2)

    def _bug_path(
        self, view: RobotView, goal: np.ndarray, hard: np.ndarray, clear: np.ndarray
    ) -> np.ndarray | None:
        """Distance Bug round obstacles and B = C U Z, crossing B only when trapped."""
        start = view.xy_m
        lead: list[np.ndarray] = []
        row, col = xy_to_cell(start, self.cell_m)
        if hard[row, col]:  # in an obstacle's inflation: step out of it first
            escape = escape_point(start, None, view.map.cells == OCCUPIED, hard, self.cell_m)
            if escape is None:
                return None
            lead, start = [escape], escape
        # B = C U Z; the robot may leave (and enter) the part of C and of Z it stands in
        soft = self._soft(view, [start, goal])
        # the grid's edge is the boundary wall: a trace never leaves the world (a robot meets
        # that wall where it would go out, and its map's sides are where the wall stands)
        result = self.sides.shortest(start, goal, clear, soft)
        if result is None:
            return None
        avoid = clear
        if result.crossed_soft:
            self.trapped_crossings += 1
        else:
            avoid = clear | soft
        path = result.path_m
        if len(path) > 1:
            path = string_pull(path[0], path[1:], avoid, self.cell_m)
        else:
            path = path.reshape(-1, 2)
        return np.vstack([*lead, path]) if lead else path

    def _soft(self, view: RobotView, ends: list[np.ndarray]) -> np.ndarray:
        """B = C U Z (eq. 5) without the parts of C and Z that hold an end (the robot may
        leave and enter those)."""
        explored = release_components(view.map.cells != UNKNOWN, ends, self.cell_m)
        return explored | self._z_without(ends)

    def _z_without(self, points: list[np.ndarray]) -> np.ndarray:
        """Z without the regions that hold any of the points (the robot may leave or enter)."""
        regions = self.knowledge.regions.values()
        if not any(r.contains(p) for r in regions for p in points):
            return self.masks.z
        keep = [r for r in regions if not any(r.contains(p) for p in points)]
        return regions_mask(keep, self.masks.shape, self.cell_m)

    def _path_invalid(self, view: RobotView) -> bool:
        """Whether a newly sensed obstacle blocks the followed path near the robot: the
        polyline from the robot over the next twice-the-sensing-range of it (farther on,
        obstacles are sensed later anyway). From a robot standing in the body clearance of an
        obstacle (bullet) the first leg is checked against the obstacle cells themselves."""
        if view.map.obstacle_revision == self._plan_revision:
            return False
        self._plan_revision = view.map.obstacle_revision
        path = self.follower.path_m
        if len(path) == 0:
            return False
        pos = view.xy_m
        pts = np.vstack([pos, path])
        legs = np.hypot(*np.diff(pts, axis=0).T)
        reach = np.concatenate([[0.0], np.cumsum(legs)])
        horizon = 2.0 * self.ctx.r_m
        k = int(np.searchsorted(reach, horizon))
        pts = pts[: k + 1].copy()
        if k < len(legs) + 1 and reach[-1] > horizon:  # cut the last leg at the horizon
            a, b = pts[-2], pts[-1]
            t = (horizon - reach[k - 1]) / max(legs[k - 1], 1e-9)
            pts[-1] = a + min(max(t, 0.0), 1.0) * (b - a)
        hard = self._hard(view)
        row, col = xy_to_cell(pos, self.cell_m)
        first = hard
        if 0 <= row < hard.shape[0] and 0 <= col < hard.shape[1] and hard[row, col]:
            first = view.map.cells == OCCUPIED
        if segment_blocked_m(pts[0], pts[1], first, self.cell_m):
            return True
        return len(pts) > 2 and polyline_blocked_m(pts[1:], hard, self.cell_m)

    def step_out(self, view: RobotView) -> np.ndarray | None:
        """Where to step to when the robot stands in the clearance of an obstacle (bullet: the
        body radius plus ``CLEAR_EXTRA_CELLS``), else None: the nearest clear point ahead of
        it when there is one (``escape_point``). The coverer cannot plan from there (its
        Distance Bug would walk along the line to its goal, into the obstacle)."""
        clear = self.masks.clear(view.map.cells, view.map.obstacle_revision)
        row, col = xy_to_cell(view.xy_m, self.cell_m)
        if not (0 <= row < clear.shape[0] and 0 <= col < clear.shape[1] and clear[row, col]):
            return None
        hard = self._hard(view)
        line = hard if not hard[row, col] else view.map.cells == OCCUPIED
        return escape_point(
            view.xy_m,
            None,
            line,
            clear,
            self.cell_m,
            min_m=3.0 * self.ctx.waypoint_tolerance_m,
            heading_rad=float(view.pose[2]),
        )
