"""The soft obstacle strategy (SOS), the paper's section III: strategy object and meetings.

Robots (``SOSAgent``) zigzag over rectangular exploration regions sized by what they can still
sense (eq. 7). At a meeting, after the shared machinery elected the leader and fused maps and
histories (Algorithm 1), ``SOSStrategy.coordinate`` is the leader's plan (Algorithm 2):

1. **Area**: every member gets a region of area pi r^2 + 2 gamma r (tau - t - Delta T), t
   the time already spent, the meeting's step (``sizing="eq7"``, issue 34: the - Delta T
   term is the meeting the robots are in); the variant ``"travel"`` takes t the step at which
   each robot reaches its region (``_sized_for_travel``), ``"mean"`` one area after the mean
   way.
2. **Soft obstacles of the group**: B = C U Z with C the fused explored map and Z every region
   the group knows to be assigned (all region entries of the fused history, every member's
   accumulated Z, and the members' own earlier regions) -- a region stays forbidden whatever
   became of it. Known obstacles (fused OCCUPIED cells) are bad too.
3. **Candidate placement** (``placement.candidate_regions``): rectangles of the required area in
   the shapes ``aspects`` (long / short side, both orientations, the short side rounded down to
   whole zigzag lanes of 2r) are centred on rings around the members' centroid (ring step a
   quarter of the short side, centres at most that far apart along each ring). A candidate
   within the margin m of any forbidden region is rejected; the rest are ranked by an
   equivalent driving cost in metres, distance from the meeting point + (share of soft or
   obstacle cells) * area / 2r (the driving a zigzag wastes on them), and picked greedily, each
   pick rejecting the candidates within m of it. So the P regions are pairwise >= m apart and
   >= m from every known region, and the gaps between them are the margins. Cells beyond the
   world's edge count as bad like obstacles with the variant ``world_extent="map"`` (the
   leader's map is the search area's grid), but by default (``"sensed"``) only beyond a side
   the group has sensed -- the paper's robots that do not know the boundaries, which is
   what makes assignments uneven near walls (its X_3). Regions may still stick out of the world
   when it is full (k = 0.6 with N = 8: regions and margins take about all of it). With the
   variant ``meeting_accept="worth"`` candidates more than 1 - ``min_fraction`` bad are not
   placed (the robot's own ``succession.inaccessible`` test).
4. **Assignment**: the Hungarian algorithm (``min_cost_assignment``) minimises the total
   distance from each robot to the corner of its region where its zigzag starts.
5. Each member's region goes into the fused history (kind "region", with the step and
   ``kind="meeting"``), which the coordinator then replies to everyone; each member agent takes
   its region, and after the reply adds the others' regions to its Z (eq. 6).

By default (``reassign="fresh"``, Algorithm 2) every member gets a fresh region. With the
variant ``reassign="keep"`` a member keeps its current region instead (``keeps_region``) when it
is still working on a region it got at a meeting or chose itself, that region overlaps no other
robot's known region and at least ``keep_share`` of it is left to cover. Regions are ``2m``
apart with ``margin_layout="own"`` (each has its own margin M_i, eq. 10), ``m`` with "shared".

Parameters (``--param KEY=VALUE``, JSON values): ``strategies.sos.sos_params.SOSParams`` and the
frontier parameters of the roaming phase (``strategies.frontier``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bullet_search.coordination.fusion import History
from bullet_search.coordination.meetings import Meeting
from bullet_search.maps.cells import OCCUPIED, UNKNOWN
from bullet_search.strategies.base import Agent, RobotView, Strategy, StrategyContext
from bullet_search.strategies.sos.agent import SOSAgent
from bullet_search.strategies.sos.candidates import PlacementError
from bullet_search.strategies.sos.extent import open_share, side_known_mask, sides_of
from bullet_search.strategies.sos.formulas import region_area_cells
from bullet_search.strategies.sos.phases import WORKING
from bullet_search.strategies.sos.placement import (
    PlacementRequest,
    assign_regions,
    candidate_regions,
)
from bullet_search.strategies.sos.region import (
    Region,
    region_entry,
    region_from_entry,
    region_key,
    regions_mask,
)
from bullet_search.strategies.sos.robot_setup import RobotSetup
from bullet_search.strategies.sos.sos_params import SOSParams, sos_params

__all__ = ["DEFAULTS", "PLUS", "SOSPlusStrategy", "SOSStrategy", "sos_params"]

DEFAULTS: dict[str, Any] = SOSParams().to_dict()  # the defaults as a plain dict (read-only use)
PLUS: tuple[tuple[str, Any], ...] = (  # sos-plus: the variants that helped (docs/paper-map.md)
    ("world_extent", "map"),
    ("reassign", "keep"),
    ("travel", "dijkstra"),
    ("margin_layout", "shared"),
    ("sizing", "travel"),  # the defaults before issue 34, kept so sos-plus is what it was
    ("margin_sweep", "strip"),
    ("map_reply", "broadcast"),
)

COUNTED = (  # the per-robot counters (``SOSAgent.stats``) ``outputs`` also sums over the team
    "fresh_regions",
    "margins",
    "trapped_crossings",
    "path_repairs",
    "soft_crossings",
    "intrusion_steps",
    "remnant_rounds",
    "roam_starts",
    "stuck",
    "no_progress_replans",
    "travel_steps",
    "idle_steps",
)


class SOSStrategy(Strategy):
    """SOS: bounded regions with margins, soft obstacles, zigzag, seeds (paper section III)."""

    name = "sos"
    coordinates = True
    description = "soft obstacle strategy: bounded regions, margins, zigzag (the paper's)"
    params_type = SOSParams
    paper_section = "III"

    def __init__(self, ctx: StrategyContext, rng: np.random.Generator) -> None:
        super().__init__(ctx, rng)
        self.params, self.margin_m = sos_params(ctx)
        own = self.params.margin_layout == "own"
        self.separation_m = (2.0 if own else 1.0) * self.margin_m  # between two regions
        self.kept = 0  # members that kept their region at a meeting (reassign="keep")
        self.reassigned = 0  # members given a fresh region at a meeting
        self.placement_failures = 0  # meetings where the regions could not be placed

    def robot_setup(self, robot_id: int) -> RobotSetup:
        """What robot ``robot_id``'s agent and its parts are built from."""
        return RobotSetup(
            robot_id, self.ctx, self.rng, self.params, self.margin_m, self.separation_m
        )

    def make_agent(self, robot_id: int) -> Agent:
        return SOSAgent(self.robot_setup(robot_id))

    def replies_fused_map(self) -> bool:
        return bool(self.params.replies_fused_map())

    # --- meetings ----------------------------------------------------------------------------
    def forbidden_regions(self, fused_history: History, agents: dict[int, Agent]) -> list[Region]:
        """Every region the group knows to be assigned (deduplicated, deterministic order)."""
        found: dict[tuple, Region] = {}
        for entry in fused_history.entries():
            region = region_from_entry(entry)
            if region is not None:
                found.setdefault(region_key(region), region)
        for i in sorted(agents):
            agent = agents[i]
            if isinstance(agent, SOSAgent):
                for region in [*agent.knowledge.regions.values(), *agent.own_regions]:
                    found.setdefault(region_key(region), region)
        return [found[k] for k in sorted(found, key=repr)]

    def keeps_region(self, agent: Agent, forbidden: list[Region], fused_map: np.ndarray) -> bool:
        """Whether a member's current region is still a valid plan for the group: it keeps it.

        True when the member is still working on a region it got at a meeting or chose itself,
        that region overlaps no other robot's region known to the group (the fused history and
        the members' Z), and by the group's fused map at least ``keep_share`` of it is still
        worth covering (``planning.open_share``: unknown, and not beyond a sensed wall). Robots
        that coordinated and meet again while travelling the same way are thus not sent away
        from regions they have barely begun; a region chosen alone that overlaps another's, or
        that the group knows to be inaccessible or explored, is replaced.
        """
        if not isinstance(agent, SOSAgent) or agent.region is None or not agent.own_regions:
            return False
        region = agent.region
        if region is not agent.own_regions[-1] or agent.phase not in WORKING:
            return False
        if any(f.owner != agent.robot_id and region.overlaps(f) for f in forbidden):
            return False
        sides = (True,) * 4 if self.params.world_extent == "map" else sides_of(fused_map)
        share = open_share(region, fused_map, self.ctx.cell_m, sides)
        return share >= self.params.keep_share

    def plan_regions(
        self,
        meeting: Meeting,
        views: dict[int, RobotView],
        fused_map: np.ndarray,
        forbidden: list[Region],
        ids: list[int] | None = None,
    ) -> dict[int, Region]:
        """The leader's regions for ``ids`` (default all members), by Hungarian assignment."""
        c = self.ctx
        ids = sorted(int(i) for i in (meeting.members if ids is None else ids))
        step = int(meeting.step)
        positions = np.stack([views[i].xy_m for i in ids])
        area_m2 = (
            region_area_cells(c.r_cells, c.gamma, c.tau_steps, step, c.meeting_steps) * c.cell_m**2
        )
        known = fused_map != UNKNOWN
        soft = known | regions_mask(forbidden, fused_map.shape, c.cell_m)
        extent = side_known_mask(known, self.params.world_extent == "map")
        worth = self.params.meeting_accept == "worth"
        max_bad = 1.0 - self.params.min_fraction if worth else 1.0

        def place(area: float) -> tuple[list[Region], list[int]]:
            regions = candidate_regions(
                PlacementRequest(
                    positions.mean(axis=0),
                    area,
                    self.separation_m,
                    c.r_m,
                    soft,
                    fused_map == OCCUPIED,
                    forbidden,
                    c.cell_m,
                ),
                len(ids),
                known_mask=extent,
                aspects=self.params.aspects,
                lane_spacing_m=2.0 * c.r_m,
                max_bad_share=max_bad,
                way_overlap=self.params.way_overlap,
            )
            return regions, assign_regions(positions, regions)

        regions, choice = place(area_m2)
        if self.params.sizing != "eq7":  # eq. 7 at the time the robots arrive
            regions, choice = self._sized_for_travel(place, positions, regions, choice, step)
        return {i: regions[choice[k]].assigned(i, step) for k, i in enumerate(ids)}

    def _sized_for_travel(
        self,
        place: Any,
        positions: np.ndarray,
        regions: list[Region],
        choice: list[int],
        step: int,
    ) -> tuple[list[Region], list[int]]:
        """Regions of eq. 7's area at the time each robot reaches its region (issue #15).

        ``regions`` / ``choice`` are the placement of eq. 7's area at the meeting's time. With
        the variant ``sizing="travel"`` the regions are placed again with the area left after the
        shortest straight-line way of that placement, and each is then trimmed (``trimmed``)
        to the area its own robot has left after its own way: t of eq. 7 is the time the robot
        arrives. With the variant ``"mean"`` every region gets the area after the mean way,
        placed again (not trimmed). Measured (grid, N = 8, seeds 0-4, coverage % of A(tau),
        lanes fitted to sensed walls): eq7 / mean / travel on world1 62.9 / 68.1 / 66.7,
        world2 55.7 / 51.6 / 55.5, world3 49.4 / 50.6 / 51.8, open 68.2 / 83.0 / 82.7.
        (Re-measuring the mean way on each new placement, three damped rounds, measured no
        better: open 81.6.)
        """
        c = self.ctx

        def ways(regs: list[Region], ch: list[int]) -> np.ndarray:
            dist = [regs[ch[k]].distance_to_m(p) for k, p in enumerate(positions)]
            return np.asarray(dist) / (c.gamma * c.cell_m)

        def area_m2(after_steps: float) -> float:
            left = step + after_steps
            return region_area_cells(c.r_cells, c.gamma, c.tau_steps, left, c.meeting_steps) * (
                c.cell_m**2
            )

        travel = ways(regions, choice)
        mean = self.params.sizing == "mean"
        result: tuple[list[Region], list[int]] = place(
            area_m2(float(np.mean(travel) if mean else np.min(travel)))
        )
        if mean:
            return result
        regions, choice = list(result[0]), result[1]
        travel = ways(regions, choice)
        for k, p in enumerate(positions):
            regions[choice[k]] = trimmed(regions[choice[k]], area_m2(float(travel[k])), p)
        return regions, choice

    def coordinate(
        self,
        meeting: Meeting,
        agents: dict[int, Agent],
        views: dict[int, RobotView],
        fused_map: np.ndarray,
        fused_history: History,
    ) -> None:
        """Algorithm 2: fresh regions for all members, written into H before the reply."""
        forbidden = self.forbidden_regions(fused_history, agents)
        members = {int(i): agents[int(i)] for i in meeting.members}
        keep = []
        if self.params.reassign == "keep":
            keep = [
                i for i in sorted(members) if self.keeps_region(members[i], forbidden, fused_map)
            ]
        self.kept += len(keep)
        new = [i for i in sorted(members) if i not in keep]
        for i in keep:
            member = members[i]
            assert isinstance(member, SOSAgent) and member.region is not None
            region = member.region
            assert region.assigned_step is not None
            fused_history.set(region_entry(region, int(region.assigned_step), "kept"))
        if not new:
            return
        try:
            plan = self.plan_regions(meeting, views, fused_map, forbidden, new)
        except PlacementError:
            self.placement_failures += 1
            return  # no room for the separated regions: everyone keeps its region
        self.reassigned += len(plan)
        for i, region in plan.items():
            fused_history.set(region_entry(region, int(meeting.step), "meeting"))
            agent = agents[i]
            if isinstance(agent, SOSAgent):
                agent.assign_from_meeting(region, int(meeting.step))

    # --- results -----------------------------------------------------------------------------
    def outputs(self, agents: dict[int, Agent]) -> dict[str, Any]:
        """Every region ever assigned, every margin explored, and the soft-obstacle counters."""
        sos = [a for a in (agents[i] for i in sorted(agents)) if isinstance(a, SOSAgent)]
        regions = sorted((r for a in sos for r in a.records), key=lambda d: (d["step"], d["owner"]))
        margins = sorted(
            (r for a in sos for r in a.margin_records), key=lambda d: (d["step"], d["owner"])
        )
        per_robot = [
            {
                "robot_id": a.robot_id,
                "phase": a.phase.value,
                **a.stats,
                "phase_steps": a.phase_steps,
            }
            for a in sos
        ]
        phase_steps: dict[str, int] = {}
        for a in sos:
            for k, v in a.phase_steps.items():
                phase_steps[k] = phase_steps.get(k, 0) + v
        total = {k: sum(a.stats[k] for a in sos) for k in COUNTED}
        return {
            "regions": regions,
            "margins": margins,
            "margin_m": round(self.margin_m, 6),
            "separation_m": round(self.separation_m, 6),
            "counts": {
                **total,
                "regions_kept": self.kept,
                "regions_reassigned": self.reassigned,
                "placement_failures": self.placement_failures,
            },
            "phase_steps": dict(sorted(phase_steps.items())),
            "soft_crossings": total["soft_crossings"],
            "intrusion_steps": total["intrusion_steps"],
            "robots": per_robot,
        }


def trimmed(region: Region, area_m2: float, robot_xy_m: np.ndarray) -> Region:
    """``region`` shortened along its long side to ``area_m2`` (never grown), keeping the end
    nearest the robot (where its zigzag starts) and the short side (whole lanes)."""
    if area_m2 >= region.area_m2 - 1e-9:
        return region
    if region.width_m >= region.height_m:
        width = max(area_m2 / region.height_m, region.height_m)
        near_low = abs(robot_xy_m[0] - region.x_m) <= abs(robot_xy_m[0] - region.x2_m)
        x = region.x_m if near_low else region.x2_m - width
        return Region(x, region.y_m, width, region.height_m, region.owner, region.assigned_step)
    height = max(area_m2 / region.width_m, region.width_m)
    near_low = abs(robot_xy_m[1] - region.y_m) <= abs(robot_xy_m[1] - region.y2_m)
    y = region.y_m if near_low else region.y2_m - height
    return Region(region.x_m, y, region.width_m, height, region.owner, region.assigned_step)


class SOSPlusStrategy(SOSStrategy):
    """SOS with this code's helpful departures from the paper on (``PLUS``; each is a named
    variant of ``sos``, measured one at a time in ``docs/paper-map.md``); ``--param`` still
    overrides any of them."""

    name = "sos-plus"
    description = "SOS with the measured helpful variants on (not the paper's rules)"
    variant_defaults = PLUS
