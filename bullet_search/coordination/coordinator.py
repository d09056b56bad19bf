"""The coordination phase of the tick loop: detect meetings, elect, fuse, plan, reply, freeze.

For each meeting (SPEC section 6; the paper's Algorithms 1 and 2): the leader is elected by
closeness centrality (done by ``MeetingDetector``), maps C and histories H flow to the leader
(``fuse_group``), the strategy's ``coordinate`` plans with the leader's fused knowledge and
writes each member's new assignment into the fused history, the result is replied to every
member (``broadcast``), and the members stand still for ΔT steps (``meeting_steps``), which
counts as interrupted time. Frame unification is the identity: robots share the world frame.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from bullet_search.coordination.fusion import broadcast, fuse_group
from bullet_search.coordination.leader import elect_leader
from bullet_search.coordination.meetings import (
    Meeting,
    MeetingDetector,
    connected_components,
    proximity_graph,
)

if TYPE_CHECKING:
    from bullet_search.simulation.loop import Simulation


class Coordinator:
    """Runs meetings for a simulation whose strategy coordinates."""

    def __init__(self, sim: Simulation, cooldown_steps: int = 100) -> None:
        self.sim = sim
        self.detector = MeetingDetector(sim.ctx.comm_range_m, cooldown_steps=cooldown_steps)
        self.meetings: list[tuple[Meeting, np.ndarray]] = []
        self.scheduled: set[int] = set()  # indices into ``meetings`` of force_meeting ones

    def after_step(self, step: int) -> None:
        """Called once the robots moved and sensed in ``step``; meetings start at ``step + 1``."""
        sim = self.sim
        now = step + 1
        if now >= sim.steps_total:  # a meeting starting after the last step would never happen
            return
        positions = np.stack([r.pose[:2] for r in sim.robots])
        active = np.array([not r.frozen(now) for r in sim.robots])
        scheduled = getattr(sim.strategy, "scheduled_meetings", None)  # e.g. PRS rendezvous
        if scheduled is not None:
            for members in scheduled(now, sim.agents, positions, active):
                self.force_meeting(members, now)
            active = np.array([not r.frozen(now) for r in sim.robots])
        for meeting in self.detector.detect(now, positions, active):
            self.coordinate(meeting, now)

    def force_meeting(self, members: Sequence[int], now: int) -> list[Meeting]:
        """Coordinate ``members`` at ``now`` because the strategy scheduled it (a rendezvous).

        Members already in a meeting are left out; the rest meet as the connected components
        (of two or more) of their proximity graph, each with its closeness leader, exactly like
        a detected meeting. The detector records them (no immediate re-meeting) and
        ``meetings_dicts`` marks them ``"scheduled": true``.
        """
        sim = self.sim
        ids = sorted(int(i) for i in members if not sim.robots[int(i)].frozen(now))
        held: list[Meeting] = []
        if len(ids) < 2:
            return held
        pos = np.stack([sim.robots[i].pose[:2] for i in ids])
        adj = proximity_graph(pos, self.detector.comm_range_m)
        for comp in connected_components(adj):
            if len(comp) < 2:
                continue
            sub = adj[np.ix_(comp, comp)]
            group = tuple(ids[k] for k in comp)
            meeting = Meeting(step=int(now), members=group, adjacency=sub.copy())
            meeting.leader = elect_leader(group, sub)
            self.detector._record(meeting)
            self.scheduled.add(len(self.meetings))
            self.coordinate(meeting, now)
            held.append(meeting)
        return held

    def coordinate(self, meeting: Meeting, now: int) -> None:
        sim = self.sim
        members = list(meeting.members)
        leader = int(meeting.leader)
        maps = {i: sim.robots[i].map.cells for i in members}
        histories = {i: sim.agents[i].history for i in members}
        fused_map, fused_history = fuse_group(members, meeting.adjacency, leader, maps, histories)
        views = {i: v for i, v in sim._views().items() if i in members}
        for i in members:
            views[i].step = now
        sim.strategy.coordinate(
            meeting, {i: sim.agents[i] for i in members}, views, fused_map, fused_history
        )
        broadcast(members, fused_map, fused_history, maps, histories)
        for i in members:
            robot = sim.robots[i]
            robot.map.replace(robot.map.cells)
            robot.frozen_until_step = now + sim.ctx.meeting_steps
            robot.meeting_steps += min(sim.ctx.meeting_steps, sim.steps_total - now)
            sim.agents[i].on_map_replaced()
        self.meetings.append((meeting, sim.robots[leader].pose[:2].copy()))

    def meetings_dicts(self) -> list[dict[str, Any]]:
        out = []
        for k, (meeting, pos) in enumerate(self.meetings):
            d = meeting.to_dict()
            d["position_m"] = [round(float(pos[0]), 4), round(float(pos[1]), 4)]
            if k in self.scheduled:
                d["scheduled"] = True
            out.append(d)
        return out
