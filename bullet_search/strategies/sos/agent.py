"""One robot's side of the soft obstacle strategy (paper Algorithm 3, section III).

An ``SOSAgent`` always owns one exploration region X_i and works through phases:

``travel``   to the corner where the region's zigzag starts, by Distance Bug with the soft
             obstacles (others' regions Z) as obstacles unless trapped (``planning``);
``cover``    the zigzag over X_i (``ZigzagCoverer``: keeps the pattern around obstacles,
             skips lane points outside the world once the wall is sensed);
``remnants`` when the pattern ends: seeds sampled uniformly over X_i (from the run's
             generator) estimate what is still unexplored and accessible; if it is worth the
             time left (``worth_covering``) the robot visits those seeds, nearest first, then
             samples again (at most ``seed_rounds`` rounds);
``margin``   otherwise it picks a fresh region in the direction of the complement of its soft
             obstacles B = C U Z (``fresh_region_direction`` / ``fresh_region``) and first
             explores the strip of its margin facing that way (``margins``);
``roam``     when too little time is left for a fresh region, or none can be placed: the nearest
             frontier whose unknown side is outside Z (Z counts as explored);
``done``     nothing accessible is left: stand still.

At start the robot takes an initial region of area A(tau) containing its start and lying ahead
of its heading (robots start facing outward, so the initial regions fan out; they may overlap:
the robots do not know each other yet, and these private regions never enter the history). At a
meeting the leader replaces the members' regions (``SOSStrategy.coordinate``), and after the
reply each member adds the others' regions of its history to Z (eq. 6); Z only grows.

Counters (``stats``): ``soft_crossings`` -- planned paths that had to enter others' regions
because the robot was trapped; ``intrusion_steps`` -- steps the robot stood inside a region of
Z without an excuse (should stay 0); ``excused_steps`` -- steps inside Z on a trapped path or
leaving a region it stood in when it learned of it.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from bullet_search.coordination.fusion import HistoryEntry
from bullet_search.errors import InputError
from bullet_search.maps.cells import OCCUPIED, UNKNOWN
from bullet_search.navigation.follower import PathFollower
from bullet_search.navigation.grid import segment_blocked_m, xy_to_cell, xy_to_cells
from bullet_search.navigation.planner import NavGrid
from bullet_search.navigation.zigzag import sample_seeds, unexplored_estimate, worth_covering
from bullet_search.strategies.base import (
    Action,
    Agent,
    FollowPath,
    Idle,
    RobotView,
    StrategyContext,
)
from bullet_search.strategies.frontier import FrontierAgent
from bullet_search.strategies.sos.margins import (
    facing_side,
    margin_strip,
    rect_dict,
    strip_sweep_steps,
)
from bullet_search.strategies.sos.planning import (
    AgentMasks,
    CachedCoverer,
    Traveller,
    clip_to_world,
    crosses,
    drop_passed,
    nearest_unblocked_m,
    open_share,
    polyline_blocked,
    side_known_mask,
    sides_of,
    unknown_fraction,
    world_inset_m,
)
from bullet_search.strategies.sos.regions import (
    Region,
    fresh_region,
    fresh_region_direction,
    initial_region,
    margin_time_steps,
    region_area_cells,
    regions_mask,
)

REGION_KINDS = ("initial", "meeting", "fresh")


def region_key(region: Region) -> tuple:
    """Identity of a region in Z (owner, step and rounded bounds)."""
    return (region.owner, region.assigned_step,
            *(round(v, 6) for v in (region.x_m, region.y_m, region.width_m, region.height_m)))


def region_from_entry(entry: HistoryEntry) -> Region | None:
    """The Region of a history entry of kind "region" (None for other kinds)."""
    if entry.kind != "region" or "lower_left_m" not in entry.data:
        return None
    x, y = entry.data["lower_left_m"]
    return Region(float(x), float(y), entry.length_m, entry.height_m, entry.robot_id, entry.step)


class _Roamer(FrontierAgent):
    """Frontier exploration for the end of the search, with others' regions counted as known."""

    def __init__(self, owner: SOSAgent) -> None:
        super().__init__(owner.robot_id, owner.ctx, owner.rng, owner.params)
        self.owner = owner

    def nav_grid(self, view: RobotView) -> NavGrid:
        z = self.owner.masks.z
        grid = NavGrid.from_map(view.map.cells, self.ctx.cell_m, int(self.params["block_cells"]),
                                self.ctx.inflate_cells, soft_mask=z if z.any() else None,
                                soft_cost=float(self.params["soft_cost"]))
        if grid.extra_cost is not None:  # B = C U Z: no frontier towards others' regions
            grid.unknown_share = np.where(grid.extra_cost > 0, 0.0, grid.unknown_share)
        return grid

    def plan(self, view: RobotView) -> None:
        super().plan(view)
        self.owner.note_path(view.xy_m, self.follower.path_m)


class SOSAgent(Agent):
    """A robot running the soft obstacle strategy (see the module docstring)."""

    WORKING = ("begin", "cover", "remnants")  # phases still on the current region

    def __init__(self, robot_id: int, ctx: StrategyContext, rng: np.random.Generator,
                 params: dict[str, Any], margin_m: float) -> None:
        super().__init__(robot_id, ctx, rng)
        self.params = params
        self.margin_m = margin_m
        self.cell_m = ctx.cell_m
        self.lane_m = 2.0 * ctx.r_m
        self.step_m = ctx.gamma * ctx.cell_m
        self.inset_m = world_inset_m(ctx)
        self.masks = AgentMasks(ctx)
        self.traveller = Traveller(ctx, int(params["block_cells"]), float(params["soft_cost"]),
                                   float(params["trap_cost"]), float(params["trap_factor"]),
                                   float(params["trap_slack_m"]))
        self.follower = PathFollower(ctx.waypoint_tolerance_m)
        self.phase = "start"
        self.region: Region | None = None
        self.coverer: CachedCoverer | None = None
        self.margin_coverer: CachedCoverer | None = None
        self._goal: np.ndarray | None = None  # goal of the followed soft-aware path
        self._goal_plans = 0
        self.remnants = np.zeros((0, 2))
        self.remnant_target: np.ndarray | None = None
        self.seed_rounds = 0
        self.own_regions: list[Region] = []  # non-initial regions of this robot (never dropped)
        self.records: list[dict] = []
        self.margin_records: list[dict] = []
        self.others: dict[tuple, Region] = {}  # Z: regions known to be assigned to others
        self.z_version = 0
        self._z_dirty = False
        self.excused: set[tuple] = set()  # regions of Z the robot may stand in (see stats)
        self.roamer: _Roamer | None = None
        self.stats = {"soft_crossings": 0, "intrusion_steps": 0, "excused_steps": 0,
                      "remnant_rounds": 0, "fresh_regions": 0, "margins": 0, "stuck": 0}
        self._anchor = (np.zeros(2), 0)
        self._followed = False
        self._plan_revision = -1
        self._begun_step = -1
        self._fresh_step = -1
        self.sides = (False, False, False, False)  # world edges sensed (planning.known_sides)
        self.extent = self.sides  # edges the robot plans with (all four: world_extent "map")

    # --- assignments -------------------------------------------------------------------------
    def assign(self, region: Region, kind: str, step: int, **extra: Any) -> None:
        """Make ``region`` this robot's X_i (kind "initial", "meeting" or "fresh")."""
        assert kind in REGION_KINDS
        region = region.assigned(self.robot_id, step)
        self.region = region
        if kind != "initial":
            self.own_regions.append(region)
        area_cells = region.area_m2 / self.cell_m**2
        self.records.append(rect_dict(region, kind, step, area_cells=area_cells, **extra))
        if kind == "fresh":  # the leader writes meeting regions; the robot its own fresh ones
            self.history.set(HistoryEntry.region(self.robot_id, (region.x_m, region.y_m),
                                                 region.width_m, region.height_m, step,
                                                 kind=kind))
        self.coverer = None
        self.margin_coverer = None
        self.remnants = np.zeros((0, 2))
        self.remnant_target = None
        self.seed_rounds = 0
        self.follower.clear()
        self.phase = "begin"

    def assign_from_meeting(self, region: Region, step: int) -> None:
        """The leader's plan for this robot (Algorithm 2: "gets the exploration region X_j")."""
        m_cells = self.margin_m / self.cell_m
        c = self.ctx
        tau0 = margin_time_steps(m_cells, c.r_cells, c.gamma, c.tau_steps, step, c.meeting_steps)
        self.assign(region, "meeting", step, margin_m=self.margin_m, tau0_steps=tau0)

    def on_map_replaced(self) -> None:
        """After a meeting's reply: learn the others' regions from H (eq. 6), re-plan."""
        for entry in self.history.entries():
            if entry.robot_id == self.robot_id:
                continue
            region = region_from_entry(entry)
            if region is not None and region_key(region) not in self.others:
                self.others[region_key(region)] = region
                self._z_dirty = True
        self.follower.clear()
        if self.roamer is not None:
            self.roamer.on_map_replaced()

    def _inside(self, xy_m: np.ndarray) -> set[tuple]:
        """Keys of the regions of Z that contain a point."""
        row, col = xy_to_cell(xy_m, self.cell_m)
        z = self.masks.z
        if not (0 <= row < z.shape[0] and 0 <= col < z.shape[1] and z[row, col]):
            return set()
        return {k for k, reg in self.others.items() if reg.contains(xy_m)}

    def note_path(self, start_m: np.ndarray, path_m: np.ndarray) -> None:
        """Record which regions of Z a path just planned enters (only when trapped: the
        planner avoids them otherwise); the robot is excused inside those and inside the ones it
        already stands in with an excuse (leaving, or an earlier trapped crossing)."""
        near = self.cell_m * 1.5  # a robot on a region's edge stands in it (cell rounding)
        here = {k for k in self.excused if self.others[k].contains(start_m, tol_m=near)}
        crossed: set[tuple] = set()
        if self.masks.z.any() and len(path_m):
            poly = np.vstack([start_m, path_m])
            for key, reg in self.others.items():
                if key in here:
                    continue
                if crosses(poly, reg.mask(self.ctx.grid_shape, self.cell_m), self.cell_m):
                    crossed.add(key)
        if crossed:
            self.stats["soft_crossings"] += 1
        self.excused = here | crossed

    # --- the step ----------------------------------------------------------------------------
    def act(self, view: RobotView) -> Action:
        if self.phase == "start":
            self._start(view)
        self._watch(view)
        action: Action | None = None
        for _ in range(8):
            action = getattr(self, "_" + self.phase)(view)
            if action is not None:
                break
        if not isinstance(action, FollowPath):
            self._followed = False
            return Idle()
        waypoints = clip_to_world(action.waypoints_m, self.ctx.grid_shape, self.cell_m,
                                  self.inset_m)
        self._followed = True
        return FollowPath(waypoints)

    def _start(self, view: RobotView) -> None:
        """Algorithm 3, lines 1-4: the initial region, from eq. 7 with the whole budget."""
        c = self.ctx
        area_m2 = region_area_cells(c.r_cells, c.gamma, c.tau_steps, view.step) * self.cell_m**2
        region = initial_region(view.xy_m, area_m2, float(view.pose[2]),
                                aspect=float(self.params["initial_aspect"]),
                                lane_spacing_m=self.lane_m, start_inset_m=c.r_m)
        self.assign(region, "initial", view.step)

    def _watch(self, view: RobotView) -> None:
        """Keep Z's masks current, count steps inside others' regions, detect being stuck."""
        pos = view.xy_m
        self.sides = sides_of(view.map.cells)
        self.extent = (True,) * 4 if self.params["world_extent"] == "map" else self.sides
        if self._z_dirty:
            self._z_dirty = False
            self.z_version += 1
            self.masks.set_interference(list(self.others.values()), self.z_version)
            self.excused = self._inside(pos)  # leaving the regions it stands in
        inside = self._inside(pos)
        if inside:
            excused = inside <= self.excused
            self.stats["excused_steps" if excused else "intrusion_steps"] += 1
        anchor_pos, anchor_step = self._anchor
        if not self._followed or math.dist(pos, anchor_pos) > 2 * self.cell_m:
            self._anchor = (pos.copy(), view.step)
        elif view.step - anchor_step >= int(self.params["stuck_steps"]):
            self._anchor = (pos.copy(), view.step)
            self.stats["stuck"] += 1
            self._on_stuck()

    def _on_stuck(self) -> None:
        """No progress for ``stuck_steps``: give up the current target."""
        self.follower.clear()
        if self.phase == "cover" and self.coverer is not None:
            self.coverer.skip_current()
        elif self.phase == "margin" and self.margin_coverer is not None:
            self.margin_coverer.skip_current()
        elif self.phase == "remnants" and len(self.remnants):
            self._drop_remnant()
        elif self.phase == "roam" and self.roamer is not None:
            self.roamer.follower.clear()

    # --- masks and paths ---------------------------------------------------------------------
    def _hard(self, view: RobotView) -> np.ndarray:
        return self.masks.hard(view.map.cells, view.map.obstacle_revision)

    def _plan_to(self, view: RobotView, goal_m: np.ndarray) -> bool:
        """Distance Bug to ``goal_m`` (soft obstacles avoided unless trapped)."""
        hard = self._hard(view)
        goal = clip_to_world(goal_m, self.ctx.grid_shape, self.cell_m, self.inset_m)[0]
        goal = nearest_unblocked_m(goal, hard, self.cell_m)
        if goal is None:
            return False
        path = self.traveller.path(view.xy_m, goal, view.map.cells, hard, self.masks,
                                   self.z_version)
        if path is None or len(path) == 0:
            return False
        self.note_path(view.xy_m, path)
        self.follower.set(path)
        self._plan_revision = view.map.obstacle_revision
        return True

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
        return len(pts) > 2 and polyline_blocked(pts[1], pts[2:], hard, self.cell_m)

    def _follow(self, view: RobotView, goal_m: np.ndarray) -> Action | None:
        """Keep following a soft-aware path to ``goal_m``, re-planning only on events (a new
        goal, a newly sensed obstacle on the path, the path ended short); None if unreachable."""
        goal = clip_to_world(goal_m, self.ctx.grid_shape, self.cell_m, self.inset_m)[0]
        if self._goal is None or not np.array_equal(goal, self._goal):
            self._goal = goal
            self._goal_plans = 0
            self.follower.clear()
        self.follower.advance(view.xy_m)
        self.follower.set(drop_passed(self.follower.path_m, view.xy_m))
        if self.follower.done or self._path_invalid(view):
            self._goal_plans += 1
            if self._goal_plans > int(self.params["max_plans"]) or not self._plan_to(view, goal):
                return None
        return FollowPath(self.follower.path_m)

    # --- phases ------------------------------------------------------------------------------
    def _begin(self, view: RobotView) -> Action | None:
        """Start on the current region: its zigzag from the corner nearest the robot."""
        assert self.region is not None
        self.coverer = self._coverer(self.region, view.xy_m)
        self.follower.clear()
        self._goal = None
        self._begun_step = view.step
        self.phase = "cover"
        return None

    def _coverer(self, region: Region, start_m: np.ndarray) -> CachedCoverer:
        return CachedCoverer(region, self.lane_m, self.cell_m, start_m,
                             clearance_m=self.ctx.inflate_cells * self.cell_m,
                             bug_max_steps=int(self.params["bug_max_steps"]))

    def _coverer_path(self, view: RobotView, cov: CachedCoverer) -> Action | None:
        """The zigzag's next path; None when the pattern is finished.

        Away from the region (farther than r from it) the robot travels to the pattern's next
        point on a soft-aware path; near it, it follows the coverer's lane runs and detours.
        """
        pos = view.xy_m
        cov.use(self.masks, view.map.cells, view.map.obstacle_revision, self.sides)
        reach = cov.reach_tol_m
        # hysteresis: switch to the coverer within r/2 of the region, back beyond 2r
        gap = cov.region.distance_to_m(pos)
        if gap <= self.ctx.r_m / 2.0:
            cov.near = True
        elif gap > 2.0 * self.ctx.r_m:
            cov.near = False
        away = not cov.near
        for _ in range(64):
            if away:
                target = cov.next_target(pos, view.map.cells)
                if target is None:
                    return None
                action = self._follow(view, target)
                if action is not None:
                    return action
                cov.skip_current()  # no path known to that point
                continue
            self._goal = None
            path = cov.next_path(pos, view.map.cells)
            if path is None:
                return None
            clipped = clip_to_world(path, self.ctx.grid_shape, self.cell_m, self.inset_m)
            # a lane point beyond the inset band cannot be reached: the clipped one stands in
            if math.dist(clipped[0], pos) <= reach and math.dist(path[0], pos) > reach:
                cov.skip_current()
                continue
            return FollowPath(clipped)
        return Idle()

    def _out_of_reach(self, region: Region, view: RobotView) -> bool:
        """Whether merely getting to the region would take more than ``reach_share`` of the
        time left (straight-line distance at full speed): then it is not worth the trip."""
        steps = region.distance_to_m(view.xy_m) / self.step_m
        return steps > float(self.params["reach_share"]) * self._time_left(view.step)

    def _inaccessible(self, region: Region, view: RobotView) -> bool:
        """Inaccessible after all: beyond a sensed wall, explored by others or obstacles, less
        than ``min_fraction`` of it left to cover."""
        share = open_share(region, view.map.cells, self.cell_m, self.extent)
        return share < float(self.params["min_fraction"])

    def _travelling_to_nothing(self, view: RobotView) -> bool:
        """On the way to the region (at its start and every 10 steps): is it still worth it?
        If not, it is done without the trip."""
        region = self.region
        if region is None or region.distance_to_m(view.xy_m) <= self.ctx.r_m:
            return False
        if view.step % 10 and view.step != self._begun_step:
            return False
        return self._inaccessible(region, view)

    def _cover(self, view: RobotView) -> Action | None:
        assert self.coverer is not None
        if self._travelling_to_nothing(view):
            self.follower.clear()
            self._region_done(view, seeds=False)
            return None
        action = self._coverer_path(view, self.coverer)
        if action is None:
            self._region_done(view)
        return action

    def _margin(self, view: RobotView) -> Action | None:
        assert self.margin_coverer is not None
        action = self._coverer_path(view, self.margin_coverer)
        if action is None:
            self.margin_coverer = None
            self.phase = "begin"
        return action

    def _time_left(self, step: int) -> float:
        return float(self.ctx.tau_steps - step)

    def _region_done(self, view: RobotView, seeds: bool = True) -> None:
        """The pattern ended: seeds decide between the remnants and a fresh region (III-B).

        ``seeds=False``: the region turned out inaccessible before the robot got there: straight
        to a fresh one.
        """
        assert self.region is not None
        p = self.params
        if seeds and self.seed_rounds < int(p["seed_rounds"]):
            seeds = sample_seeds(self.region, int(p["seeds"]), self.rng)
            _, points = unexplored_estimate(self.region, view.map.cells, seeds, self.cell_m,
                                            from_xy_m=view.xy_m)
            if len(points):
                rows, cols = xy_to_cells(points, self.cell_m)
                points = points[~self.masks.z[rows, cols]]
            fraction = len(points) / int(p["seeds"])
            overhead = 2.0 * self.margin_m / self.step_m
            if worth_covering(fraction, self.region.area_m2, self._time_left(view.step),
                              lane_width_m=self.lane_m, step_m=self.step_m,
                              min_fraction=float(p["min_fraction"]),
                              fresh_overhead_steps=overhead):
                self.seed_rounds += 1
                self.stats["remnant_rounds"] += 1
                self.remnants = points
                self.remnant_target = None
                self.follower.clear()
                self.phase = "remnants"
                return
        self._seek_fresh(view)

    def _drop_remnant(self) -> None:
        if self.remnant_target is not None and len(self.remnants):
            d = np.hypot(*(self.remnants - self.remnant_target).T)
            self.remnants = self.remnants[d > 1e-9]
        self.remnant_target = None
        self.follower.clear()

    def _remnants(self, view: RobotView) -> Action | None:
        """Visit the unexplored accessible seeds, nearest first, until each one is sensed."""
        cells = view.map.cells
        for _ in range(len(self.remnants) + 1):
            if len(self.remnants) == 0:
                break
            rows, cols = xy_to_cells(self.remnants, self.cell_m)
            self.remnants = self.remnants[cells[rows, cols] == UNKNOWN]
            if len(self.remnants) == 0:
                break
            if self.remnant_target is None or not any(
                np.array_equal(self.remnant_target, q) for q in self.remnants
            ):
                d = np.hypot(*(self.remnants - view.xy_m).T)
                self.remnant_target = self.remnants[int(np.argmin(d))].copy()
            action = self._follow(view, self.remnant_target)
            if action is not None:
                return action
            self._drop_remnant()
        self.remnant_target = None
        self._region_done(view)
        return None

    def _seek_fresh(self, view: RobotView) -> None:
        """A fresh region towards the complement of B = C U Z, through the margin (III-A, E)."""
        p = self.params
        c = self.ctx
        step = view.step
        pos = view.xy_m
        if self._time_left(step) < float(p["fresh_min_steps"]) or self._fresh_step == step:
            self._start_roam()
            return
        self._fresh_step = step
        cells = view.map.cells
        known = cells != UNKNOWN
        occupied = cells == OCCUPIED
        soft = known | self.masks.z | regions_mask(self.own_regions, cells.shape, self.cell_m)
        known = side_known_mask(known, self.params["world_extent"] == "map")
        direction = fresh_region_direction(pos, soft, occupied, self.cell_m, known_mask=known,
                                           min_clearance_m=float(p["fresh_clearance_m"]),
                                           max_range_m=float(p["fresh_range_m"]))
        strip, strip_steps = self._margin_for(view, direction)
        area_m2 = region_area_cells(c.r_cells, c.gamma, c.tau_steps,
                                    step + strip_steps) * self.cell_m**2
        forbidden = [*self.others.values(), *self.own_regions]
        try:
            region = fresh_region(pos, area_m2, self.margin_m, c.r_m, soft, occupied, forbidden,
                                  self.cell_m, direction=direction, known_mask=known,
                                  cone_deg=float(p["fresh_cone_deg"]),
                                  aspects=tuple(p["aspects"]), lane_spacing_m=self.lane_m)
        except InputError:
            self._start_roam()
            return
        if self._inaccessible(region, view) or self._out_of_reach(region, view):
            # no room near enough for a fresh region: explore what is left around
            self._start_roam()
            return
        self.stats["fresh_regions"] += 1
        self.assign(region, "fresh", step, margin_m=self.margin_m)
        if strip is not None:
            m_cells = self.margin_m / self.cell_m
            tau0 = margin_time_steps(m_cells, c.r_cells, c.gamma, c.tau_steps, step)
            self.stats["margins"] += 1
            self.margin_records.append(rect_dict(strip, "margin", step, tau0_steps=tau0,
                                                 budget_steps=strip_steps))
            self.margin_coverer = self._coverer(strip, pos)
            self.phase = "margin"

    def _margin_for(self, view: RobotView, direction: np.ndarray) -> tuple[Region | None, float]:
        """The strip of the current region's margin facing ``direction`` and its time budget.

        Used only when the robot is near it, it does not enter a region of Z and at least a
        quarter of it is unexplored; the budget is its sweep time plus the way there, capped by
        tau0 of eq. 9.
        """
        region = self.region
        if region is None:
            return None, 0.0
        strip = margin_strip(region, facing_side(direction), self.margin_m)
        strip = strip.assigned(self.robot_id, view.step)
        reach_m = strip.distance_to_m(view.xy_m)
        if reach_m > 2.0 * self.margin_m:
            return None, 0.0
        if any(strip.overlaps(z) for z in self.others.values()):
            return None, 0.0
        share = unknown_fraction(strip, view.map.cells, self.cell_m)
        if share < 0.25:
            return None, 0.0
        c = self.ctx
        tau0 = margin_time_steps(self.margin_m / self.cell_m, c.r_cells, c.gamma, c.tau_steps,
                                 view.step)
        steps = strip_sweep_steps(strip, share, self.lane_m, self.step_m) + reach_m / self.step_m
        return strip, min(steps, tau0)

    def _start_roam(self) -> None:
        if self.roamer is None:
            self.roamer = _Roamer(self)
        self.roamer.follower.clear()
        self.follower.clear()
        self.phase = "roam"

    def _roam(self, view: RobotView) -> Action | None:
        assert self.roamer is not None
        action = self.roamer.explore(view)
        if isinstance(action, Idle) and self.roamer.exhausted:
            self.phase = "done"
        return action

    def _done(self, view: RobotView) -> Action | None:
        return Idle()

    # --- reporting ---------------------------------------------------------------------------
    def snapshot(self) -> dict[str, Any]:
        return {"phase": self.phase,
                "region": None if self.region is None else self.region.to_dict()}
