"""The accidental rendezvous strategy, ARS (after Wellman et al. 2011; docs/coordination.md).

Frontier exploration as the paper cites it (``FrontierAgent``, Yamauchi 1997: the nearest
frontier by path distance, re-planned on Yamauchi's events -- goal reached, goal no longer a
frontier, no progress; ``ARSParams``) plus sectors: robots meet only by
accident; at each meeting the leader divides the plane around the meeting point into P
unbounded angular sectors of width 2π/P, one per member (``coordination.sectors.plan_sectors``:
boundaries put between the robots, then the Hungarian algorithm keeps each robot in the sector
nearest its bearing from the apex, or its heading when it stands at the apex). The leader
writes each member's sector into the fused history H (a ``HistoryEntry`` of kind "sector",
equation 8), which the reply (Algorithm 2) copies to every member. Afterwards a robot prefers
the frontiers whose coarse-grid block centre lies in its own, latest sector, and takes a
frontier elsewhere only when none is left reachable in its sector. Sectors ignore walls and
the world's boundary — robots do not know them — which is what makes the assignment uneven
near a wall (the paper's Figure 2b).

The meeting point (the sectors' apex) is the centroid of the members' positions; the
recorded meeting marker is the leader's position (at most the communication range away).

Meetings (shared machinery, ``coordination.meetings.MeetingDetector``; see docs/coordination.md):
robots meet when within communication range (default r); the connected component of the
proximity graph of robots not already in a meeting coordinates together. A pair that has
coordinated may coordinate again only after (a) one of them coordinated without the other,
(b) they were farther apart than 1.2 x the communication range, or (c) 100 steps passed since
their last meeting; a component meets when at least one of its direct links is such an
eligible pair. A meeting lasts ΔT = ``meeting_steps`` steps, during which members stand still
(counted as interrupted "meeting" time).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from bullet_search.coordination.fusion import History
from bullet_search.coordination.meetings import Meeting
from bullet_search.coordination.sectors import Sector, plan_sectors
from bullet_search.navigation.planner import NavGrid
from bullet_search.strategies.base import Agent, RobotView, Strategy, StrategyContext
from bullet_search.strategies.frontier import REPLAN_REASONS, FrontierAgent, MeetingFrontierParams


@dataclass(frozen=True)
class ARSParams(MeetingFrontierParams):
    """ARS's parameters: the frontier explorer's, with Yamauchi's rules as the defaults.

    ``selection="nearest"``, ``replan="events"`` (issue 34). Named variants, measured in
    docs/paper-map.md ("ARS: where the paper is silent, and departures"): ``selection=gain``
    (information gain against path cost) and ``replan=periodic`` (also every
    ``replan_steps``); ``selection=gain replan=periodic replan_steps=4`` is ARS before issue 34.
    """


def sector_of(history: History, robot_id: int) -> Sector | None:
    """The robot's latest sector as recorded in a history (None if it has none)."""
    entry = history.get(robot_id)
    if entry is None or entry.kind != "sector":
        return None
    d = entry.data
    apex = (float(d["apex"][0]), float(d["apex"][1]))
    return Sector(apex, float(d["start_angle"]), float(d["end_angle"]), entry.robot_id, entry.step)


def sector_blocks(sector: Sector, grid: NavGrid) -> np.ndarray:
    """Bool (R, C): blocks of the coarse planning grid whose centre lies in the sector."""
    rows, cols = np.indices(grid.shape)
    centres = grid.centre_m(rows.ravel(), cols.ravel())
    return sector.contains(centres).reshape(grid.shape)


class ARSAgent(FrontierAgent):
    """A frontier robot that prefers the frontiers of its own sector (from its history)."""

    def __init__(
        self,
        robot_id: int,
        ctx: StrategyContext,
        rng: np.random.Generator,
        params: ARSParams,
    ) -> None:
        super().__init__(robot_id, ctx, rng, params)
        self._mask_key: tuple | None = None
        self._mask: np.ndarray | None = None

    @property
    def sector(self) -> Sector | None:
        """This robot's current sector: its own entry of its history H_i."""
        return sector_of(self.history, self.robot_id)

    def preferred_blocks(self, view: RobotView, grid: NavGrid) -> np.ndarray | None:
        sector = self.sector
        if sector is None:
            return None
        key = (sector, grid.shape, grid.block_m)
        if key != self._mask_key:
            self._mask_key = key
            self._mask = sector_blocks(sector, grid)
        return self._mask

    def snapshot(self) -> dict[str, Any]:
        out = super().snapshot()
        sector = self.sector
        out["sector"] = None if sector is None else sector.to_dict()
        return out


def sector_output(sector: Sector) -> dict[str, Any]:
    """The ``outputs["sectors"]`` entry that ``render.plots.draw_overlays`` draws."""
    return {
        "owner": sector.owner,
        "apex_m": [round(float(sector.apex[0]), 6), round(float(sector.apex[1]), 6)],
        "start_rad": round(float(sector.start_angle), 9),
        "end_rad": round(float(sector.end_angle), 9),
        "step": int(sector.step),
    }


class ARSStrategy(Strategy):
    """ARS: frontier exploration; sectors around the meeting point at each accidental meeting."""

    name = "ars"
    coordinates = True
    description = "accidental rendezvous: frontiers, sectors assigned at meetings (Wellman 2011)"
    params_type = ARSParams
    paper_section = "II, Fig. 1"

    def __init__(self, ctx: StrategyContext, rng: np.random.Generator) -> None:
        super().__init__(ctx, rng)
        self.params = ctx.params_as(ARSParams)
        self.sector_plans = 0  # meetings at which the leader divided the plane
        self.sectors_assigned = 0  # members given a sector (first or new)
        self.sector_reassignments = 0  # ... of them, members that already had one

    def make_agent(self, robot_id: int) -> Agent:
        return ARSAgent(robot_id, self.ctx, self.rng, self.params)

    def replies_fused_map(self) -> bool:
        return bool(self.params.replies_fused_map())

    def coordinate(
        self,
        meeting: Meeting,
        agents: dict[int, Agent],
        views: dict[int, RobotView],
        fused_map: np.ndarray,
        fused_history: History,
    ) -> None:
        """The leader's plan (Algorithm 2): one sector per member, written into H."""
        ids = sorted(int(i) for i in meeting.members)
        positions = np.stack([views[i].pose[:2] for i in ids])
        headings = np.array([float(views[i].pose[2]) for i in ids])
        apex = positions.mean(axis=0)
        sectors = plan_sectors(apex, ids, positions, headings, int(meeting.step))
        self.sector_plans += 1
        for i in ids:
            self.sectors_assigned += 1
            self.sector_reassignments += int(sector_of(fused_history, i) is not None)
            fused_history.set(sectors[i].history_entry())

    def outputs(self, agents: dict[int, Agent]) -> dict[str, Any]:
        """Every robot's latest sector (for the plots) and the counters of the ARS rules.

        ``counts``: ``sector_plans`` (meetings whose leader divided the plane),
        ``sectors_assigned`` (members given a sector), ``sector_reassignments`` (members that
        had one already), ``plans_outside_sector`` (frontier goals taken outside the robot's
        own sector because none was reachable inside it), ``replans_<reason>`` (frontier plans
        by the event that asked for them: ``frontier.REPLAN_REASONS``); per robot in ``robots``.
        """
        sectors = []
        robots = []
        for i in sorted(agents):
            sector = sector_of(agents[i].history, i)
            if sector is not None:
                sectors.append(sector_output(sector))
            agent = agents[i]
            if isinstance(agent, ARSAgent):
                robots.append(
                    {"robot_id": i, "plans_outside_sector": agent.plans_outside_preferred}
                    | {f"replans_{k}": agent.replans.get(k, 0) for k in REPLAN_REASONS}
                )
        return {
            "sectors": sectors,
            "counts": {
                "sector_plans": self.sector_plans,
                "sectors_assigned": self.sectors_assigned,
                "sector_reassignments": self.sector_reassignments,
                "plans_outside_sector": sum(r["plans_outside_sector"] for r in robots),
            }
            | {f"replans_{k}": sum(r[f"replans_{k}"] for r in robots) for k in REPLAN_REASONS},
            "robots": robots,
        }
