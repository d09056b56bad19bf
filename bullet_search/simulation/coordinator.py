"""The meeting phase of the tick: detect meetings, elect, fuse, plan, reply, freeze.

For each meeting (the paper's Algorithms 1 and 2; docs/design.md, "The tick"): the leader is
elected by closeness centrality (``coordination.meetings``), maps C and histories H flow to the
leader along the fusion tree (``coordination.fusion.fuse_along_tree``), the strategy's
``coordinate`` plans with the leader's fused knowledge and writes each member's new assignment
into the fused history, the plan is replied to every member (``reply``: H and X_j; each member
keeps the map Algorithm 1 left it; with a strategy's variant ``map_reply="broadcast"``,
``Strategy.replies_fused_map``, the leader's fused map too: ``broadcast``), and the members
stand still for ΔT steps (``meeting_steps``), which counts as interrupted time. Frame
unification is the identity: robots share the world frame. The pure parts live in
``coordination/``; this module applies them to the simulation's state.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from bullet_search.coordination.fusion import broadcast, fuse_along_tree, reply
from bullet_search.coordination.meetings import (
    COOLDOWN_STEPS,
    Meeting,
    MeetingDetector,
    group_meetings,
)
from bullet_search.simulation.robot_state import RobotState
from bullet_search.strategies.base import Agent, RobotView, Strategy


class Coordinator:
    """Runs the meetings of one run whose strategy coordinates."""

    def __init__(
        self,
        strategy: Strategy,
        agents: dict[int, Agent],
        robots: list[RobotState],
        views: Callable[[], dict[int, RobotView]],
        comm_range_m: float,
        meeting_steps: int,
        steps_total: int,
        cooldown_steps: int = COOLDOWN_STEPS,
    ) -> None:
        self.strategy = strategy
        self.agents = agents
        self.robots = robots
        self.views = views
        self.meeting_steps = meeting_steps
        self.steps_total = steps_total
        self.detector = MeetingDetector(comm_range_m, cooldown_steps=cooldown_steps)
        self.meetings: list[tuple[Meeting, np.ndarray]] = []
        self.scheduled: set[int] = set()  # indices into ``meetings`` of scheduled ones

    def _active(self, now: int) -> np.ndarray:
        return np.array([not r.frozen(now) for r in self.robots])

    def after_step(self, step: int) -> None:
        """Called once the robots moved and sensed in ``step``; meetings start at ``step + 1``."""
        now = step + 1
        if now >= self.steps_total:  # a meeting starting after the last step would never happen
            return
        positions = np.stack([r.pose[:2] for r in self.robots])
        active = self._active(now)
        groups = self.strategy.scheduled_meetings(now, self.agents, positions, active)
        if groups:  # e.g. PRS rendezvous (the strategy's declared hook; default none)
            for members in groups:
                self.force_meeting(members, now)
            active = self._active(now)
        for meeting in self.detector.detect(now, positions, active):
            self.coordinate(meeting, now)

    def force_meeting(self, members: Sequence[int], now: int) -> list[Meeting]:
        """Coordinate ``members`` at ``now`` because the strategy scheduled it (a rendezvous).

        Members already in a meeting are left out; the rest meet as the connected components
        (of two or more) of their proximity graph (``group_meetings``). The detector records
        them (no immediate re-meeting) and ``meetings_dicts`` marks them ``"scheduled": true``.
        """
        ids = sorted(int(i) for i in members if not self.robots[int(i)].frozen(now))
        if len(ids) < 2:
            return []
        pos = np.stack([self.robots[i].pose[:2] for i in ids])
        held = group_meetings(now, ids, pos, self.detector.comm_range_m)
        for meeting in held:
            self.detector.record(meeting)
            self.scheduled.add(len(self.meetings))
            self.coordinate(meeting, now)
        return held

    def coordinate(self, meeting: Meeting, now: int) -> None:
        """Fuse, plan (the strategy), reply and freeze the members of one meeting."""
        members = list(meeting.members)
        leader = int(meeting.leader) if meeting.leader is not None else members[0]
        maps = {i: self.robots[i].map.cells for i in members}
        histories = {i: self.agents[i].history for i in members}
        tree_maps, fused_history = fuse_along_tree(
            members, meeting.adjacency, leader, maps, histories
        )
        fused_map = tree_maps[leader]
        views = {i: v for i, v in self.views().items() if i in members}
        for i in members:
            views[i].step = now
        self.strategy.coordinate(
            meeting, {i: self.agents[i] for i in members}, views, fused_map, fused_history
        )
        if self.strategy.replies_fused_map():
            broadcast(members, fused_map, fused_history, maps, histories)
        else:
            reply(members, tree_maps, fused_history, maps, histories)
        for i in members:
            robot = self.robots[i]
            robot.map.replace(robot.map.cells)
            robot.frozen_until_step = now + self.meeting_steps
            robot.meeting_steps += min(self.meeting_steps, self.steps_total - now)
            self.agents[i].on_map_replaced()
        self.meetings.append((meeting, self.robots[leader].pose[:2].copy()))

    def meetings_dicts(self) -> list[dict[str, Any]]:
        """The meetings of result.json: step, members, leader, position_m (and scheduled)."""
        out = []
        for k, (meeting, pos) in enumerate(self.meetings):
            d = meeting.to_dict()
            d["position_m"] = [round(float(pos[0]), 4), round(float(pos[1]), 4)]
            if k in self.scheduled:
                d["scheduled"] = True
            out.append(d)
        return out
