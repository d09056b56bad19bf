"""What follows a region whose pattern ended: its remnants, a fresh region, or roaming (III-B, E).

When the zigzag over X_i ends (or X_i turns out inaccessible on the way), ``Succession.after``
decides, for one robot:

1. **Remnants** -- seeds sampled uniformly over X_i from the run's generator estimate what is
   still unexplored and accessible (``remnants.remnant_seeds``); when it is worth the time left
   the robot visits them (at most ``seed_rounds`` rounds per region);
2. otherwise a **fresh region** towards the complement of B = C U Z (``fresh.FreshPlanner``:
   through the strip of its margin facing that way when X_i was partly inaccessible);
3. **roaming** when no fresh region is taken, for a reason counted in ``refused``: ``time``
   (fewer than ``fresh_min_steps`` left), ``again`` (one was refused this very step),
   ``no_room``, ``inaccessible`` (beyond a sensed side, explored or obstacle: less than
   ``min_fraction`` of it left) or ``out_of_reach`` (getting there takes more than
   ``fresh_reach_share`` of the time left).

The decision is returned, not applied: ``SOSAgent._region_done`` starts the remnant visits,
assigns the fresh region or roams. The counters (``remnant_rounds``, ``fresh_regions``,
``refused``) are reported in the agent's ``stats``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bullet_search.strategies.base import RobotView
from bullet_search.strategies.sos.coverer import SOSCoverer
from bullet_search.strategies.sos.extent import open_share
from bullet_search.strategies.sos.fresh import FreshPlan, FreshPlanner
from bullet_search.strategies.sos.planning import AgentMasks
from bullet_search.strategies.sos.region import Region
from bullet_search.strategies.sos.remnants import remnant_seeds
from bullet_search.strategies.sos.robot_setup import RobotSetup


@dataclass(frozen=True)
class Remnants:
    """Visit these seeds of X_i (metres, nearest first is the visitor's rule)."""

    points: np.ndarray


@dataclass(frozen=True)
class Fresh:
    """Take this fresh region (and its margin strip, if any)."""

    plan: FreshPlan


@dataclass(frozen=True)
class Roam:
    """No fresh region, for ``reason`` (module docstring): roam."""

    reason: str


Outcome = Remnants | Fresh | Roam


@dataclass(frozen=True)
class RegionEnd:
    """A robot at the end of its region X_i: what ``Succession.after`` decides from."""

    view: RobotView
    region: Region
    coverer: SOSCoverer | None  # the pattern that ended (None: never begun)
    masks: AgentMasks
    known_regions: list[Region]  # the others' regions the robot knows (Z)
    own_regions: list[Region]
    extent: tuple[bool, bool, bool, bool]  # the world's sides the robot plans with


def inaccessible(
    region: Region,
    view: RobotView,
    cell_m: float,
    extent: tuple[bool, bool, bool, bool],
    min_fraction: float,
) -> bool:
    """Inaccessible after all: beyond a sensed wall, explored by others or obstacles, less than
    ``min_fraction`` of it left to cover."""
    return open_share(region, view.map.cells, cell_m, extent) < min_fraction


def partly_inaccessible(
    region: Region,
    coverer: SOSCoverer | None,
    grid_shape: tuple[int, int],
    cell_m: float,
    extent: tuple[bool, bool, bool, bool] = (True, True, True, True),
) -> bool:
    """Whether X_i turned out partly inaccessible (section III-A): it reaches beyond a side of
    the world the robot knows (``extent``: south, north, west, east, as ``extent.sides_of``;
    a robot knows the boundary only where it sensed it, issue 34), or its zigzag skipped lane
    points (obstacles, outside, enclosed)."""
    rows, cols = grid_shape
    south, north, west, east = extent
    outside = (
        (west and region.x_m < 0.0)
        or (south and region.y_m < 0.0)
        or (east and region.x2_m > cols * cell_m)
        or (north and region.y2_m > rows * cell_m)
    )
    skipped = coverer is not None and len(coverer.zigzag.skipped) > 0
    return outside or skipped


class Succession:
    """One robot's choice of what follows each region (module docstring)."""

    def __init__(self, setup: RobotSetup) -> None:
        ctx = setup.ctx
        self.robot_id = setup.robot_id
        self.ctx = ctx
        self.rng = setup.rng
        self.params = setup.params
        self.margin_m = setup.margin_m
        self.lane_m = 2.0 * ctx.r_m
        self.step_m = ctx.gamma * ctx.cell_m
        self.fresh = FreshPlanner(setup)
        self.seed_rounds = 0  # remnant rounds on the current region
        self.remnant_rounds = 0
        self.fresh_regions = 0
        self.refused: dict[str, int] = {}  # why no fresh region was taken, by reason
        self._fresh_step = -1

    def new_region(self) -> None:
        """A region was assigned: its remnant rounds start again."""
        self.seed_rounds = 0

    def time_left(self, step: int) -> float:
        return float(self.ctx.tau_steps - step)

    def after(self, end: RegionEnd, seeds: bool = True) -> Outcome:
        """What follows ``end.region`` (module docstring). ``seeds=False``: it turned out
        inaccessible before the robot got there, so no remnants: a fresh region or roaming."""
        p = self.params
        view = end.view
        if seeds and self.seed_rounds < p.seed_rounds:
            points = remnant_seeds(
                end.region,
                view,
                self.rng,
                end.masks.z,
                seeds=p.seeds,
                min_fraction=p.min_fraction,
                time_left=self.time_left(view.step),
                lane_m=self.lane_m,
                step_m=self.step_m,
                fresh_overhead_steps=2.0 * self.margin_m / self.step_m,
            )
            if points is not None:
                self.seed_rounds += 1
                self.remnant_rounds += 1
                return Remnants(points)
        return self._fresh(end)

    def _fresh(self, end: RegionEnd) -> Fresh | Roam:
        """A fresh region towards the complement of B = C U Z, through the margin (III-A, E);
        roaming instead when too little time is left or no region fits within reach."""
        view, step = end.view, end.view.step
        if self.time_left(step) < self.params.fresh_min_steps or (self._fresh_step == step):
            return self._refuse("time" if self._fresh_step != step else "again")
        self._fresh_step = step
        plan = self.fresh.plan(
            view,
            self.robot_id,
            end.region,
            end.known_regions,
            end.own_regions,
            end.masks,
            partly_inaccessible(
                end.region,
                end.coverer,
                view.map.cells.shape,
                self.ctx.cell_m,
                (True,) * 4 if self.params.edges == "grid" else end.extent,
            ),
        )
        min_fraction = self.params.min_fraction
        if plan is None:
            return self._refuse("no_room")
        if inaccessible(plan.region, view, self.ctx.cell_m, end.extent, min_fraction):
            return self._refuse("inaccessible")
        if self._out_of_reach(plan.region, view):
            return self._refuse("out_of_reach")
        self.fresh_regions += 1
        return Fresh(plan)

    def _refuse(self, reason: str) -> Roam:
        self.refused[reason] = self.refused.get(reason, 0) + 1
        return Roam(reason)

    def _out_of_reach(self, region: Region, view: RobotView) -> bool:
        """Whether merely getting to the region would take more than ``fresh_reach_share`` of
        the time left (straight-line distance at full speed): then it is not worth the trip."""
        steps = region.distance_to_m(view.xy_m) / self.step_m
        return steps > self.params.fresh_reach_share * self.time_left(view.step)
