"""The soft obstacle strategy (SOS), the paper's section III: strategy object and meetings.

Robots (``SOSAgent``) zigzag over rectangular exploration regions sized by what they can still
sense (eq. 7). At a meeting, after the shared machinery elected the leader and fused maps and
histories (Algorithm 1), ``SOSStrategy.coordinate`` is the leader's plan (Algorithm 2):

1. **Area**: every member gets a region of area pi r^2 + 2 gamma r (tau - t - Delta T).
2. **Soft obstacles of the group**: B = C U Z with C the fused explored map and Z every region
   the group knows to be assigned (all region entries of the fused history, every member's
   accumulated Z, and the members' own earlier regions) -- a region stays forbidden whatever
   became of it. Known obstacles (fused OCCUPIED cells) are bad too.
3. **Candidate placement** (``regions.candidate_regions``): rectangles of the required area in
   the shapes ``aspects`` (long / short side, both orientations, the short side rounded down to
   whole zigzag lanes of 2r) are centred on rings around the members' centroid (ring step a
   quarter of the short side, centres at most that far apart along each ring). A candidate
   within the margin m of any forbidden region is rejected; the rest are ranked by an
   equivalent driving cost in metres, distance from the meeting point + (share of soft or
   obstacle cells) * area / 2r (the driving a zigzag wastes on them), and picked greedily, each
   pick rejecting the candidates within m of it. So the P regions are pairwise >= m apart and
   >= m from every known region, and the gaps between them are the margins. Cells beyond the
   world's edge count as bad like obstacles with ``world_extent="map"`` (the default: the
   leader's map is the search area's grid), but only beyond a side the group has sensed with
   ``world_extent="sensed"`` -- the paper's robots that do not know the boundaries, which is
   what makes assignments uneven near walls (its X_3). Regions may still stick out of the world
   when it is full (k = 0.6 with N = 8: regions and margins take about all of it).
4. **Assignment**: the Hungarian algorithm (``linear_sum_assignment``) minimises the total
   distance from each robot to the corner of its region where its zigzag starts.
5. Each member's region goes into the fused history (kind "region", with the step and
   ``kind="meeting"``), which the coordinator then replies to everyone; each member agent takes
   its region, and after the reply adds the others' regions to its Z (eq. 6).

A member keeps its current region instead (``keeps_region``) when it is still working on a
region it got at a meeting or chose itself, that region overlaps no other robot's known region
and at least ``keep_share`` of it is left to cover: robots that coordinated and meet again on
the way (they leave a meeting together) are not sent away from regions they have barely begun.

Parameters (``--param KEY=VALUE``, JSON values): ``margin_cells`` m (default 2r; m < 2r is an
InputError), ``aspects``, ``initial_aspect``, ``seeds``, ``seed_rounds``, ``min_fraction``,
``fresh_cone_deg``, ``fresh_clearance_m``, ``fresh_range_m``, ``fresh_min_steps``,
``reach_share``, ``stuck_steps``, ``keep_share``, ``max_plans``, ``bug_max_steps``,
``world_extent``, ``soft_cost``, ``trap_factor``, ``trap_slack_m``, ``trap_cost`` (see
``DEFAULTS``), and the frontier parameters of the roaming phase (``strategies.frontier``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bullet_search.coordination.fusion import History, HistoryEntry
from bullet_search.coordination.meetings import Meeting
from bullet_search.errors import InputError
from bullet_search.maps.cells import OCCUPIED, UNKNOWN
from bullet_search.strategies.base import Agent, RobotView, Strategy, StrategyContext
from bullet_search.strategies.params import parse_params
from bullet_search.strategies.sos.agent import SOSAgent
from bullet_search.strategies.sos.extent import open_share, side_known_mask, sides_of
from bullet_search.strategies.sos.knowledge import region_from_entry, region_key
from bullet_search.strategies.sos.params import SOSParams
from bullet_search.strategies.sos.regions import (
    Region,
    assign_regions,
    candidate_regions,
    region_area_cells,
    regions_mask,
)

DEFAULTS: dict[str, Any] = SOSParams().to_dict()  # the defaults as a plain dict (read-only use)


def sos_params(ctx: StrategyContext) -> tuple[SOSParams, float]:
    """Validated parameters and the margin width m in metres (InputError when m < 2r)."""
    params = parse_params(SOSParams, ctx.params, "sos")
    m_cells = params.margin_cells
    if m_cells is None:
        m_cells = 2.0 * ctx.r_cells
    if m_cells < 2.0 * ctx.r_cells - 1e-9:
        raise InputError(
            f"margin_cells m = {m_cells:g} must be >= 2r = {2.0 * ctx.r_cells:g} cells "
            "(paper section III-E)"
        )
    return params, float(m_cells) * ctx.cell_m


class SOSStrategy(Strategy):
    """SOS: bounded regions with margins, soft obstacles, zigzag, seeds (paper section III)."""

    name = "sos"
    coordinates = True
    description = "soft obstacle strategy: bounded regions, margins, zigzag (the paper's)"
    params_type = SOSParams

    def __init__(self, ctx: StrategyContext, rng: np.random.Generator) -> None:
        super().__init__(ctx, rng)
        self.params, self.margin_m = sos_params(ctx)

    def make_agent(self, robot_id: int) -> Agent:
        return SOSAgent(robot_id, self.ctx, self.rng, self.params, self.margin_m)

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
        if region is not agent.own_regions[-1] or agent.phase not in SOSAgent.WORKING:
            return False
        if any(f.owner != agent.robot_id and region.overlaps(f) for f in forbidden):
            return False
        sides = (True,) * 4 if self.params["world_extent"] == "map" else sides_of(fused_map)
        share = open_share(region, fused_map, self.ctx.cell_m, sides)
        return share >= float(self.params["keep_share"])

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
        extent = side_known_mask(known, self.params["world_extent"] == "map")
        regions = candidate_regions(
            positions.mean(axis=0),
            len(ids),
            area_m2,
            self.margin_m,
            c.r_m,
            soft,
            fused_map == OCCUPIED,
            forbidden,
            c.cell_m,
            known_mask=extent,
            aspects=tuple(self.params["aspects"]),
            lane_spacing_m=2.0 * c.r_m,
        )
        choice = assign_regions(positions, regions)
        return {i: regions[choice[k]].assigned(i, step) for k, i in enumerate(ids)}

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
        keep = [i for i in sorted(members) if self.keeps_region(members[i], forbidden, fused_map)]
        new = [i for i in sorted(members) if i not in keep]
        for i in keep:
            region = members[i].region
            fused_history.set(
                HistoryEntry.region(
                    i,
                    (region.x_m, region.y_m),
                    region.width_m,
                    region.height_m,
                    int(region.assigned_step),
                    kind="kept",
                )
            )
        if not new:
            return
        try:
            plan = self.plan_regions(meeting, views, fused_map, forbidden, new)
        except InputError:
            return  # no room for the separated regions: everyone keeps its region
        for i, region in plan.items():
            fused_history.set(
                HistoryEntry.region(
                    i,
                    (region.x_m, region.y_m),
                    region.width_m,
                    region.height_m,
                    int(meeting.step),
                    kind="meeting",
                )
            )
            agent = agents[i]
            if isinstance(agent, SOSAgent):
                agent.assign_from_meeting(region, int(meeting.step))

    # --- results -----------------------------------------------------------------------------
    def outputs(self, agents: dict[int, Agent]) -> dict[str, Any]:
        """Every region ever assigned, every margin explored, and the soft-obstacle counters."""
        sos = [agents[i] for i in sorted(agents) if isinstance(agents[i], SOSAgent)]
        regions = sorted((r for a in sos for r in a.records), key=lambda d: (d["step"], d["owner"]))
        margins = sorted(
            (r for a in sos for r in a.margin_records), key=lambda d: (d["step"], d["owner"])
        )
        per_robot = [{"robot_id": a.robot_id, "phase": a.phase, **a.stats} for a in sos]
        return {
            "regions": regions,
            "margins": margins,
            "margin_m": round(self.margin_m, 6),
            "soft_crossings": sum(a.stats["soft_crossings"] for a in sos),
            "intrusion_steps": sum(a.stats["intrusion_steps"] for a in sos),
            "robots": per_robot,
        }
