"""After a region: a fresh one without a meeting, through the margin, or roaming (III-A, III-E).

``FreshPlanner.plan``: when the accessible part of X_i is done, the robot "follows a direction
leading to the complement of the soft obstacles" B = C U Z (``fresh_region_direction``: the
nearest open area at least ``fresh_clearance_m`` clear of B, within ``fresh_range_m``); when
X_i was partly inaccessible it first explores its margin M_i entirely (``margin_sweep="ring"``,
section III-E: the ring's pieces that are unexplored and clear of Z, ``margins.margin_ring``,
ending with the side facing the fresh region; the variant ``"strip"`` sweeps only that side,
``margins.margin_strip``). The fresh region has eq. 7's area with t the time already spent
(``sizing="eq7"``; eq. 10 adds the margin's tau0 on top: M_i U X_i); the variant
``sizing="travel"`` sizes it for the time left after the margin and the way there.
``fresh_region`` places it in a cone around the direction, at least m from the robot and from
every known region (Z and its own).

``Roamer``: frontier exploration for when no fresh region fits (too little time left, or no
room within reach): frontier goals by information gain, as ARS's (``selection="gain"``,
re-planned every ``replan_steps`` = 4; ``SOSParams``), with Z counted as explored -- so B = C U
Z is what the frontiers avoid -- and paths through Z costing extra.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from bullet_search.maps.cells import OCCUPIED, UNKNOWN
from bullet_search.navigation.planner import NavGrid
from bullet_search.strategies.base import RobotView
from bullet_search.strategies.frontier import FrontierAgent
from bullet_search.strategies.sos.candidates import PlacementError
from bullet_search.strategies.sos.extent import side_known_mask, unknown_fraction
from bullet_search.strategies.sos.formulas import margin_time_steps, region_area_cells
from bullet_search.strategies.sos.margins import (
    facing_side,
    margin_ring,
    margin_strip,
    ring_order,
    strip_sweep_steps,
)
from bullet_search.strategies.sos.placement import (
    PlacementRequest,
    fresh_region,
    fresh_region_direction,
)
from bullet_search.strategies.sos.planning import AgentMasks
from bullet_search.strategies.sos.region import Region, regions_mask
from bullet_search.strategies.sos.robot_setup import RobotSetup
from bullet_search.strategies.sos.sos_params import SOSParams


@dataclass(frozen=True)
class FreshPlan:
    """A fresh region and the margin pieces explored first, in order (none: straight there)."""

    region: Region
    strips: tuple[Region, ...]
    strip_steps: float  # the margin's sweep time (<= tau0)
    tau0_steps: float  # eq. 9 at this time


class FreshPlanner:
    """Places a robot's fresh region (module docstring)."""

    def __init__(self, setup: RobotSetup) -> None:
        ctx = setup.ctx
        self.ctx = ctx
        self.params = setup.params
        self.margin_m = setup.margin_m
        self.separation_m = setup.separation_m
        self.lane_m = 2.0 * ctx.r_m
        self.step_m = ctx.gamma * ctx.cell_m

    def tau0(self, step: int, delta_t: float = 0.0) -> float:
        """Eq. 9: the time to explore a margin of width m from ``step`` on."""
        c = self.ctx
        return margin_time_steps(
            self.margin_m / c.cell_m, c.r_cells, c.gamma, c.tau_steps, step, delta_t
        )

    def plan(
        self,
        view: RobotView,
        robot_id: int,
        current: Region | None,
        others: list[Region],
        own: list[Region],
        masks: AgentMasks,
        partly_inaccessible: bool = True,
    ) -> FreshPlan | None:
        """The fresh region for a robot at ``view`` (None when none can be placed)."""
        p = self.params
        c = self.ctx
        cells = view.map.cells
        known = cells != UNKNOWN
        occupied = cells == OCCUPIED
        soft = known | masks.z | regions_mask(own, cells.shape, c.cell_m)
        known = side_known_mask(known, p.world_extent == "map")
        direction = fresh_region_direction(
            view.xy_m,
            soft,
            occupied,
            c.cell_m,
            known_mask=known,
            min_clearance_m=p.fresh_clearance_m,
            max_range_m=p.fresh_range_m,
        )
        strips, strip_steps = self.margin_for(
            view, robot_id, current, direction, others, partly_inaccessible
        )
        travel = p.sizing != "eq7"  # eq. 7 after the margin and the way (variants)

        def place(after_steps: float) -> Region | None:
            area_m2 = (
                region_area_cells(c.r_cells, c.gamma, c.tau_steps, view.step + after_steps)
                * c.cell_m**2
            )
            try:
                return fresh_region(
                    PlacementRequest(
                        view.xy_m,
                        area_m2,
                        self.separation_m,
                        c.r_m,
                        soft,
                        occupied,
                        others,
                        c.cell_m,
                    ),
                    direction=direction,
                    known_mask=known,
                    cone_deg=p.fresh_cone_deg,
                    aspects=p.aspects,
                    lane_spacing_m=self.lane_m,
                    owner=robot_id,
                    assigned_step=view.step,
                    max_bad_share=1.0 - p.min_fraction,
                    own=own,
                    own_gap_m=self.margin_m,
                )
            except PlacementError:
                return None

        region = place(strip_steps if travel else 0.0)
        if region is not None and travel:  # eq. 7 after the way there
            region = place(strip_steps + region.distance_to_m(view.xy_m) / self.step_m)
        if region is None:
            return None
        return FreshPlan(region, strips, strip_steps, self.tau0(view.step))

    def margin_for(
        self,
        view: RobotView,
        robot_id: int,
        current: Region | None,
        direction: np.ndarray,
        others: list[Region],
        partly_inaccessible: bool = True,
    ) -> tuple[tuple[Region, ...], float]:
        """The pieces of the current region's margin to explore, in order, and their time.

        Section III-E: margins "are to be used by robots whose exploration regions are partly
        inaccessible"; "once in a margin, the robot ... explores it entirely before moving to
        its fresh exploration region"; "a margin is a path from the current location of the
        robot to its new exploration region". So only when ``partly_inaccessible``, and only
        when the robot is at most the region's long side plus m from the margin (it is in it,
        or on the way). ``margin_sweep="ring"``: every piece of the ring (``margin_ring``)
        that enters no region of Z and is at least a quarter unexplored, ending with the side
        facing ``direction``; ``"strip"``: that side only. The time is the pieces' sweep time
        plus the way to the first, capped by tau0 of eq. 9.
        """
        if current is None or not partly_inaccessible:
            return (), 0.0
        last = facing_side(direction)
        if self.params.margin_sweep == "strip":
            pieces = {last: margin_strip(current, last, self.margin_m)}
        else:
            pieces = margin_ring(current, self.margin_m)
        cells = view.map.cells
        shares: dict[str, float] = {}
        for side, piece in pieces.items():
            share = unknown_fraction(piece, cells, self.ctx.cell_m)
            if share >= 0.25 and not any(piece.overlaps(z) for z in others):
                shares[side] = share
        kept = {s: pieces[s].assigned(robot_id, view.step) for s in shares}
        if not kept:
            return (), 0.0
        order = ring_order(kept, view.xy_m, last)
        reach_m = kept[order[0]].distance_to_m(view.xy_m)
        if reach_m > current.long_side_m + self.margin_m:
            return (), 0.0
        steps = reach_m / self.step_m + sum(
            strip_sweep_steps(kept[s], shares[s], self.lane_m, self.step_m) for s in order
        )
        return tuple(kept[s] for s in order), min(steps, self.tau0(view.step))


class Roamer(FrontierAgent):
    """Frontier exploration with others' regions counted as explored (module docstring)."""

    def __init__(
        self,
        setup: RobotSetup,
        masks: AgentMasks,
        on_path: Callable[[np.ndarray, np.ndarray], None],
    ) -> None:
        super().__init__(setup.robot_id, setup.ctx, setup.rng, setup.params)
        self.params: SOSParams = setup.params
        self.masks = masks
        self.on_path = on_path

    def nav_grid(self, view: RobotView) -> NavGrid:
        z = self.masks.z
        grid = NavGrid.from_map(
            view.map.cells,
            self.ctx.cell_m,
            self.params.block_cells,
            self.ctx.inflate_cells,
            soft_mask=z if z.any() else None,
            soft_cost=self.params.soft_cost,
        )
        if grid.extra_cost is not None:  # B = C U Z: no frontier towards others' regions
            grid.unknown_share = np.where(grid.extra_cost > 0, 0.0, grid.unknown_share)
        return grid

    def plan(self, view: RobotView) -> None:
        super().plan(view)
        self.on_path(view.xy_m, self.follower.path_m)
