"""One robot's side of the soft obstacle strategy (paper Algorithm 3, section III).

An ``SOSAgent`` always owns one exploration region X_i and works through phases
(``phases.Phase``, each with its handler in ``SOSAgent.HANDLERS``):

``cover``    the zigzag over X_i from its corner nearest the robot (``ZigzagCoverer``: keeps
             the pattern around obstacles with Distance Bug detours, skips lane points outside
             the world once that wall is sensed). While farther than r from X_i the robot
             *travels* to the pattern's next point (``travel.Navigator``: a straight line with
             Distance Bug round obstacles and B = C U Z, crossed only when trapped); a region that
             turns out inaccessible on the way (beyond a wall, explored, obstacles) is given up
             before arriving;
``remnants`` when the pattern ends, seeds sampled over X_i show what is still unexplored and
             accessible; the robot visits those worth the trip, nearest first (``remnants``);
``margin``   else a fresh region towards the complement of B = C U Z (the X_3 case), through
             the strip of its margin facing it when X_i was partly inaccessible (``fresh``);
``roam``     else (too little time, no room within reach): frontier goals by information gain
             with Z counted as explored (``Roamer``), a phase the paper does not describe.
             Which of the three follows a region, and why: ``succession``;
``done``     nothing accessible is left: stand still.

At start the robot takes an initial region of area A(tau) containing its start and lying ahead
of its heading (robots start close together; the initial regions may overlap: the robots do not
know each other yet, and these private regions never enter the history). At a meeting the
leader replaces the members' regions (``SOSStrategy.coordinate``), and after the reply each
member adds the others' regions of its history to Z (eq. 6); Z only grows. A robot standing in
the clearance of an obstacle (bullet) first steps out of it.

Counters (``stats``, summed per run in ``outputs()["counts"]``): ``fresh_regions``,
``margins``, ``trapped_crossings`` (travel plans that crossed B because trapped),
``path_repairs`` (travel paths rerouted round a newly sensed obstacle, ``travel.py``),
``roam_starts`` and ``fresh_refused_<reason>``, ``no_progress_replans``, ``travel_steps`` and
``idle_steps``; ``soft_crossings`` -- planned paths that entered others' regions (trapped, or
the Dijkstra variant's trapped rule); ``intrusion_steps`` -- steps the robot stood inside a
region of Z without an excuse (should stay 0); ``excused_steps`` -- steps inside Z on a
trapped path or leaving a region it stood in when it learned of it; ``stuck`` -- targets given
up after no progress for ``stuck_steps``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, ClassVar

import numpy as np

from bullet_search.strategies.base import Action, Agent, FollowPath, Idle, RobotView
from bullet_search.strategies.sos.coverer import SOSCoverer
from bullet_search.strategies.sos.drive import PatternDriver
from bullet_search.strategies.sos.extent import sides_of
from bullet_search.strategies.sos.formulas import (
    augmented_area_cells,
    margin_time_steps,
    region_area_cells,
)
from bullet_search.strategies.sos.fresh import FreshPlan, Roamer
from bullet_search.strategies.sos.knowledge import Interference
from bullet_search.strategies.sos.margins import rect_dict
from bullet_search.strategies.sos.phases import PHASE_CALLS_PER_ACT, Phase
from bullet_search.strategies.sos.planning import (
    AgentMasks,
    clip_to_world,
    world_inset_m,
)
from bullet_search.strategies.sos.region import Region, region_entry
from bullet_search.strategies.sos.remnants import TRIP_SHARE, RemnantVisits
from bullet_search.strategies.sos.robot_setup import RobotSetup
from bullet_search.strategies.sos.shapes import initial_region
from bullet_search.strategies.sos.succession import (
    Fresh,
    RegionEnd,
    Remnants,
    Succession,
    inaccessible,
)
from bullet_search.strategies.sos.travel import Navigator
from bullet_search.strategies.sos.watch import ProgressWatch

REGION_KINDS = ("initial", "meeting", "fresh")
REMNANT_TRIP_SHARE: float | None = TRIP_SHARE  # None: every remnant seed is visited


class SOSAgent(Agent):
    """A robot running the soft obstacle strategy (see the module docstring)."""

    HANDLERS: ClassVar[dict[Phase, Callable[[SOSAgent, RobotView], Action | None]]]

    def __init__(self, setup: RobotSetup) -> None:
        robot_id, ctx, rng, params = setup.robot_id, setup.ctx, setup.rng, setup.params
        super().__init__(robot_id, ctx, rng)
        self.setup = setup
        self.params = params
        self.margin_m = setup.margin_m
        self.cell_m = ctx.cell_m
        self.lane_m = 2.0 * ctx.r_m
        self.step_m = ctx.gamma * ctx.cell_m
        self.inset_m = world_inset_m(ctx)
        self.masks = AgentMasks(ctx)
        self.knowledge = Interference(robot_id, self.masks, ctx.cell_m)  # Z_i (eq. 6)
        self.nav = Navigator(ctx, params, self.masks, self.knowledge)
        self.driver = PatternDriver(ctx, self.nav, self.masks, self.inset_m)
        self.phase: Phase = Phase.START
        self.region: Region | None = None
        self.coverer: SOSCoverer | None = None
        self.margin_coverer: SOSCoverer | None = None
        self.visits = RemnantVisits(ctx, params.block_cells, REMNANT_TRIP_SHARE)
        self.succession = Succession(setup)
        self.own_regions: list[Region] = []  # non-initial regions of this robot (never dropped)
        self.records: list[dict] = []
        self.margin_records: list[dict] = []  # one per piece of a margin swept
        self.margins_swept = 0  # margins (rings, or strips) the robot went into
        self.margin_queue: list[Region] = []  # the margin's pieces after the current one
        self.roamer: Roamer | None = None
        self.roam_starts = 0
        self.travel_steps = 0  # steps travelling to a region (farther than r/2 from it)
        self.idle_steps = 0  # steps with no path to follow
        self.phase_steps: dict[str, int] = {}  # steps decided per phase ("travel": to a region)
        self.watch = ProgressWatch(
            self.cell_m, self.step_m, params.stuck_steps, self._replan, self._on_stuck
        )
        self._last_pos = np.full(2, np.inf)
        self._followed = False
        self._begun_step = -1
        self.sides = (False, False, False, False)  # world edges sensed (planning.known_sides)
        self.extent = self.sides  # edges the robot plans with (all four: world_extent "map")
        self.edge_extent = self.extent  # ... for clipping lane points (all four: edges "grid")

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
            self.history.set(region_entry(region, step, kind))
        self.coverer = None
        self.margin_coverer = None
        self.margin_queue = []
        self.visits.start(np.zeros((0, 2)))
        self.succession.new_region()
        self.nav.clear()
        self.phase = Phase.BEGIN

    def assign_from_meeting(self, region: Region, step: int) -> None:
        """The leader's plan for this robot (Algorithm 2: "gets the exploration region X_j").

        Its record carries the margin's eq. 9 time tau0 and the augmented region's eq. 10 area.
        """
        m_cells = self.margin_m / self.cell_m
        c = self.ctx
        args = (m_cells, c.r_cells, c.gamma, c.tau_steps, step, c.meeting_steps)
        self.assign(
            region,
            "meeting",
            step,
            margin_m=self.margin_m,
            tau0_steps=margin_time_steps(*args),
            augmented_area_cells=augmented_area_cells(*args),
        )

    def on_map_replaced(self) -> None:
        """After a meeting's reply: learn the others' regions from H (eq. 6), re-plan."""
        self.knowledge.learn(self.history)
        self.masks.focus(None)  # the fused map may hold new obstacles anywhere
        self.nav.clear()
        if self.roamer is not None:
            self.roamer.on_map_replaced()

    # --- the step ----------------------------------------------------------------------------
    def act(self, view: RobotView) -> Action:
        """The current phase's handler (``HANDLERS``), and the next one's while a handler
        changes the phase without acting, at most ``phases.PHASE_CALLS_PER_ACT`` of them."""
        if self.phase is Phase.START:
            self._start(view)
        self._watch(view)
        action: Action | None = None
        for _ in range(PHASE_CALLS_PER_ACT):
            action = self.HANDLERS[self.phase](self, view)
            if action is not None:
                break
        self._last_pos = view.xy_m.copy()
        if not isinstance(action, FollowPath):
            self._followed = False
            if self.phase is not Phase.DONE:
                self.idle_steps += 1
            self._count_step("idle" if self.phase is not Phase.DONE else Phase.DONE.value)
            return Idle()
        cov = self.margin_coverer if self.phase is Phase.MARGIN else self.coverer
        if self.phase in (Phase.COVER, Phase.MARGIN) and cov is not None and not cov.near:
            self.travel_steps += 1
            self._count_step("travel")
        else:
            self._count_step(self.phase.value)
        # the action contract (docs/design.md, the conformance kit): waypoints lie in the world.
        # This is the boundary stopping the robot, not knowledge it plans with: decisions use
        # only the sides it sensed (``self.extent``: drive.py, succession.partly_inaccessible)
        waypoints = clip_to_world(
            action.waypoints_m, self.ctx.grid_shape, self.cell_m, self.inset_m
        )
        self._followed = True
        return FollowPath(waypoints)

    def _count_step(self, what: str) -> None:
        self.phase_steps[what] = self.phase_steps.get(what, 0) + 1

    def _start(self, view: RobotView) -> None:
        """Algorithm 3, lines 1-4: the initial region, from eq. 7 with the whole budget."""
        c = self.ctx
        area_m2 = region_area_cells(c.r_cells, c.gamma, c.tau_steps, view.step) * self.cell_m**2
        region = initial_region(
            view.xy_m,
            area_m2,
            float(view.pose[2]),
            aspect=self.params.initial_aspect,
            lane_spacing_m=self.lane_m,
            start_inset_m=c.r_m,
        )
        self.assign(region, "initial", view.step)

    def _watch(self, view: RobotView) -> None:
        """Keep Z's masks current, count steps inside others' regions, watch for progress."""
        pos = view.xy_m
        self.masks.hard(view.map.cells, view.map.obstacle_revision)  # catch up, then track
        self.masks.focus(pos)  # from now on the map changes only around the robot
        self.sides = sides_of(view.map.cells)
        self.extent = (True,) * 4 if self.params.world_extent == "map" else self.sides
        self.edge_extent = (True,) * 4 if self.params.edges == "grid" else self.extent
        self.knowledge.refresh(pos)
        self.knowledge.count(pos)
        self.watch.observe(view, self._followed, self._last_pos, self._lane_coverer())

    def _lane_coverer(self) -> SOSCoverer | None:
        """The coverer whose lane points the robot works through (cover and margin phases)."""
        if self.phase is Phase.MARGIN:
            return self.margin_coverer
        return self.coverer if self.phase is Phase.COVER else None

    @property
    def stuck(self) -> int:
        """Targets given up for lack of progress (``watch.ProgressWatch``)."""
        return self.watch.stuck

    @property
    def no_progress_replans(self) -> int:
        """Re-plans on a first step without progress (``watch.ProgressWatch``)."""
        return self.watch.no_progress_replans

    def _replan(self) -> None:
        """Forget the cached paths (travel, lane run, detour): the next step plans afresh."""
        self.nav.clear()
        for cov in (self.coverer, self.margin_coverer):
            if cov is not None:
                cov.invalidate()
        if self.roamer is not None:
            self.roamer.follower.clear()

    def _on_stuck(self) -> None:
        """No progress for ``stuck_steps``: give up the current target."""
        self.nav.clear()
        if self.phase is Phase.COVER and self.coverer is not None:
            self.coverer.skip_current()
        elif self.phase is Phase.MARGIN and self.margin_coverer is not None:
            self.margin_coverer.skip_current()
        elif self.phase is Phase.REMNANTS and len(self.visits.points):
            self._drop_remnant()
        elif self.phase is Phase.ROAM and self.roamer is not None:
            self.roamer.follower.clear()

    # --- travel ------------------------------------------------------------------------------
    def _follow(self, view: RobotView, goal_m: np.ndarray) -> Action | None:
        waypoints = self.nav.follow(view, goal_m)
        return None if waypoints is None else FollowPath(waypoints)

    # --- phases ------------------------------------------------------------------------------
    def _begin(self, view: RobotView) -> Action | None:
        """Start on the current region: its zigzag from the corner nearest the robot."""
        assert self.region is not None
        self.coverer = self._coverer(self.region, view.xy_m)
        self.nav.clear()
        self._begun_step = view.step
        self.phase = Phase.COVER
        return None

    def _coverer(self, region: Region, start_m: np.ndarray) -> SOSCoverer:
        return SOSCoverer(
            region,
            self.lane_m,
            self.cell_m,
            start_m,
            self.masks,
            clearance_m=self.ctx.inflate_cells * self.cell_m,
            bug_max_steps=self.params.bug_max_steps,
        )

    def _travelling_to_nothing(self, view: RobotView) -> bool:
        """On the way to the region (at its start and every 10 steps): is it still worth it?
        If not, it is done without the trip."""
        region = self.region
        if region is None or region.distance_to_m(view.xy_m) <= self.ctx.r_m:
            return False
        if view.step % 10 and view.step != self._begun_step:
            return False
        return inaccessible(region, view, self.cell_m, self.extent, self.params.min_fraction)

    def _cover(self, view: RobotView) -> Action | None:
        assert self.coverer is not None
        if self._travelling_to_nothing(view):
            self.nav.clear()
            self._region_done(view, seeds=False)
            return None
        action = self.driver.path(view, self.coverer, self.sides, self.edge_extent)
        if action is None:
            self._region_done(view)
        return action

    def _margin(self, view: RobotView) -> Action | None:
        """Sweep the margin's pieces in turn (section III-E), then travel to the fresh region."""
        assert self.margin_coverer is not None
        action = self.driver.path(view, self.margin_coverer, self.sides, self.edge_extent)
        while action is None and self.margin_queue:
            self.margin_coverer = self._coverer(self.margin_queue.pop(0), view.xy_m)
            action = self.driver.path(view, self.margin_coverer, self.sides, self.edge_extent)
        if action is None:
            self.margin_coverer = None
            self.phase = Phase.BEGIN
        return action

    def _region_done(self, view: RobotView, seeds: bool = True) -> None:
        """The pattern ended: its remnants, a fresh region or roaming (``succession.py``).

        ``seeds=False``: the region turned out inaccessible before the robot got there.
        """
        assert self.region is not None
        end = RegionEnd(
            view,
            self.region,
            self.coverer,
            self.masks,
            list(self.knowledge.regions.values()),
            self.own_regions,
            self.extent,
        )
        outcome = self.succession.after(end, seeds)
        if isinstance(outcome, Remnants):
            self.visits.start(outcome.points)
            self.nav.clear()
            self.phase = Phase.REMNANTS
        elif isinstance(outcome, Fresh):
            self._take_fresh(outcome.plan, view)
        else:
            self._start_roam()

    def _drop_remnant(self) -> None:
        self.visits.drop_target()
        self.nav.clear()

    def _remnants(self, view: RobotView) -> Action | None:
        """Visit the unexplored accessible seeds, nearest first, until each one is sensed."""
        assert self.region is not None
        for _ in range(len(self.visits.points) + 1):
            target = self.visits.next_target(view, self.region)
            if target is None:
                break
            action = self._follow(view, target)
            if action is not None:
                return action
            self._drop_remnant()
        self.visits.target = None
        self._region_done(view)
        return None

    def _take_fresh(self, plan: FreshPlan, view: RobotView) -> None:
        """Make the fresh region X_i; first the margin's pieces, if the plan has any."""
        step = view.step
        self.assign(plan.region, "fresh", step, margin_m=self.margin_m)
        if plan.strips:
            self.margins_swept += 1
            for strip in plan.strips:
                self.margin_records.append(
                    rect_dict(
                        strip,
                        "margin",
                        step,
                        tau0_steps=plan.tau0_steps,
                        budget_steps=plan.strip_steps,
                    )
                )
            self.margin_coverer = self._coverer(plan.strips[0], view.xy_m)
            self.margin_queue = list(plan.strips[1:])
            self.phase = Phase.MARGIN

    def _start_roam(self) -> None:
        if self.roamer is None:
            self.roamer = Roamer(self.setup, self.masks, self.knowledge.note_path)
        self.roamer.follower.clear()
        self.nav.clear()
        if self.phase is not Phase.ROAM:
            self.roam_starts += 1
        self.phase = Phase.ROAM

    def _roam(self, view: RobotView) -> Action | None:
        assert self.roamer is not None
        action = self.roamer.explore(view)
        if isinstance(action, Idle) and self.roamer.exhausted:
            self.phase = Phase.DONE
        return action

    def _done(self, view: RobotView) -> Action | None:
        return Idle()

    # --- reporting ---------------------------------------------------------------------------
    @property
    def stats(self) -> dict[str, int]:
        """The counters reported in ``outputs`` (module docstring)."""
        k = self.knowledge
        succ = self.succession
        return {
            "fresh_regions": succ.fresh_regions,
            "margins": self.margins_swept,
            "trapped_crossings": self.nav.trapped_crossings,
            "path_repairs": self.nav.repairs,
            "soft_crossings": k.crossings,
            "intrusion_steps": k.intrusion_steps,
            "excused_steps": k.excused_steps,
            "remnant_rounds": succ.remnant_rounds,
            "roam_starts": self.roam_starts,
            "stuck": self.stuck,
            "no_progress_replans": self.no_progress_replans,
            "travel_steps": self.travel_steps,
            "idle_steps": self.idle_steps,
            **{f"fresh_refused_{r}": v for r, v in sorted(succ.refused.items())},
        }

    def snapshot(self) -> dict[str, Any]:
        return {
            "phase": self.phase.value,
            "region": None if self.region is None else self.region.to_dict(),
        }


SOSAgent.HANDLERS = {  # the phase table, built once: each phase but START to its handler
    Phase.BEGIN: SOSAgent._begin,
    Phase.COVER: SOSAgent._cover,
    Phase.REMNANTS: SOSAgent._remnants,
    Phase.MARGIN: SOSAgent._margin,
    Phase.ROAM: SOSAgent._roam,
    Phase.DONE: SOSAgent._done,
}
