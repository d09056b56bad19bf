"""The periodic rendezvous strategy, PRS (after Hourani et al. 2013; paper section IV-A).

Robots that meet form a **team** (the members plus the teams they already belong to, as far as
they know: each agent keeps its team and its schedule in its own memory, and the leader also
writes them, with each member's sector, into the fused history H of equation 8). The leader
(closeness centrality, ``coordination.leader``) schedules a **rendezvous**:

- the point (``rendezvous_point``): on the coarse planning grid of the team's fused map, the
  block that is wholly known and free (no unknown cell, not blocked) and reachable from every
  present member on that map, whose centre is nearest the centroid of the shared explored
  region C (every known cell of the fused map); ties go to the lowest block index;
- the time ``t_r = now + 2a + b`` (``rendezvous_time_steps``), where ``now`` is the step the
  meeting ends (its start + ΔT), ``a = 50`` steps for a team's first rendezvous and afterwards
  ``a = ceil(sqrt(A) / γ)`` steps (``travel_steps``), A the shared explored area in cells: the
  side of the square of that area, travelled at γ cells per step — an estimate (from above,
  since robots explore around the point) of the path between the point and the members; ``b``
  is the exploration allowance (``b_steps``, default 100 steps = 10 s = 5 m of driving). No
  rendezvous is scheduled that would leave fewer than b steps of search after it (the robots
  know τ): they explore to the end instead.

Between rendezvous each member explores with frontiers, preferring its own sector: the plane
around the rendezvous point split among the members into equal sectors, rotated so that they
share the unknown cells within reach of the point evenly (``balanced_offset``; reach = half
the time to t_r driven out, plus r) and assigned to the members by bearing (Hungarian, as ARS;
``balance_sectors = False``: ``coordination.sectors.plan_sectors`` as ARS). Each robot keeps
the path distance from the point to every block of its own map
(Dijkstra from the point, refreshed as obstacles appear) and turns back as soon as
``ceil(d / v (1 + margin_rel)) + margin_steps >= t_r - t`` (``return_steps_needed``), d its
path distance to within ``arrive_m`` of the point, v the distance it drives per step. The way
back prefers known ground: a metre through unknown cells counts ``1 + return_unknown_cost``
(4) metres, for a way planned through the unknown can end at a wall found too late to arrive
by t_r + grace (measured on world1-3, N = 2, seeds 0-9, with the stuck re-plan below: two of
30 teams broke up that way before; none after). A robot making no progress on its way back
re-plans at once and, still stuck, starts from the centre of its own block.
Driving back is interrupted time (``FollowPath(..., interrupted=True,
reason="rendezvous_travel")``), so is standing at the point until the team meets
(``Idle(interrupted=True, reason="rendezvous_wait")``): a robot has arrived when within half
the communication range of the point (so any two arrived robots can talk). The time spent
driving out again from the point before sensing anything new is reported per robot
(``outputs()["outbound_steps"]``) and counted as travel only with ``outbound_interrupted``.

The rendezvous itself is a meeting the strategy schedules (``scheduled_meetings``, called by
``Coordinator.after_step``): the members within communication range of the point (and not in
another meeting) coordinate at t_r if all the team is there (robots that come early wait), as
soon as the last one arrives between t_r and ``t_r + grace_steps``, or at ``t_r +
grace_steps`` with whoever came (at least two). Maps and histories are fused as at any meeting
and the leader plans the next rendezvous. A member absent at the deadline is dropped from the
team's new schedule; on its side, a robot whose schedule was not renewed by ``t_r +
grace_steps`` leaves its team and explores alone (plain frontiers) until it meets someone.

At an accidental meeting (shared machinery: maps and histories are fused) a pending schedule
stands: the leader keeps the earliest one among the members', adds the present robots to it
(so a robot alone, or of another team, joins), members already in it keep their sectors and
newcomers get none until the rendezvous. A meeting *is* a schedule's rendezvous — and the
leader plans the next one and sectors for the present robots — when all its members are
present at or after t_r, or at the deadline t_r + grace. With no schedule among the members
(robots alone, or past the last rendezvous) the leader plans a fresh one.

``serendipity`` (default off; a simplification of Hourani et al.'s serendipitous meetings,
without their path forecasting): a whole team that is together before t_r — by accident or
all back early — holds the rendezvous at once, which cuts interrupted time.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from bullet_search.coordination.fusion import History
from bullet_search.coordination.meetings import Meeting, connected_components, proximity_graph
from bullet_search.coordination.sectors import assign_sectors, make_sectors, plan_sectors
from bullet_search.maps.cells import UNKNOWN
from bullet_search.strategies.ars import sector_output
from bullet_search.strategies.base import (
    Agent,
    RobotView,
    Strategy,
    StrategyContext,
)
from bullet_search.strategies.prs_agent import EXPLORING, PRSAgent, PRSParams
from bullet_search.strategies.prs_schedule import (
    Rendezvous,
    balanced_offset,
    rendezvous_point,
    rendezvous_time_steps,
    travel_steps,
)

__all__ = ["PRSAgent", "PRSParams", "PRSStrategy"]


# ---------------------------------------------------------------------------------------------
# The strategy: the leader's planning and the scheduled meetings


class PRSStrategy(Strategy):
    """PRS: teams, rendezvous every 2a + b steps, sectors around the point in between."""

    name = "prs"
    coordinates = True
    description = "periodic rendezvous: teams meet every t_r = 2a + b (Hourani et al. 2013)"
    params_type = PRSParams
    paper_section = "II"

    def __init__(self, ctx: StrategyContext, rng: np.random.Generator) -> None:
        super().__init__(ctx, rng)
        self.params = ctx.params_as(PRSParams)
        self.log: list[dict[str, Any]] = []  # every rendezvous scheduled, with its outcome
        self.first_a_used = 0  # schedules planned with the first rendezvous's a

    def make_agent(self, robot_id: int) -> Agent:
        return PRSAgent(robot_id, self.ctx, self.rng, self.params)

    def replies_fused_map(self) -> bool:
        return bool(self.params.replies_fused_map())

    # --- scheduled meetings (called by the coordinator every step) --------------------------
    def scheduled_meetings(
        self, step: int, agents: dict[int, Agent], positions_m: np.ndarray, active: np.ndarray
    ) -> list[tuple[int, ...]]:
        """Groups to coordinate now at their rendezvous point.

        The holders of one schedule that are within communication range of its point, not in
        another meeting and (before t_r) back for it — driving back or waiting: at t_r (or
        later) once all its members are there and linked (a connected proximity graph), or at
        t_r + grace with whoever came (>= 2).
        With ``serendipity`` all members there before t_r meet at once.
        """
        grace = self.params.grace_steps
        early = self.params.serendipity
        present: dict[int, list[int]] = {}
        expected: dict[int, set[int]] = {}  # members as the present holders know them
        deadline: dict[int, int] = {}
        for i in sorted(agents):
            agent = agents[i]
            if not isinstance(agent, PRSAgent):
                continue
            rv = agent.rendezvous
            if rv is None or not active[i] or step > rv.step + grace:
                continue
            if step < rv.step and agent.mode == EXPLORING:
                continue  # before t_r only the robots that came back for it attend
            if float(np.hypot(*(positions_m[i] - np.asarray(rv.point_m)))) <= self.ctx.comm_range_m:
                present.setdefault(rv.index, []).append(i)
                expected.setdefault(rv.index, set()).update(rv.members)
                deadline[rv.index] = rv.step + grace
        out = []
        for index in sorted(present):
            here = present[index]
            due = early or step >= deadline[index] - grace  # t_r (any time with serendipity)
            adj = proximity_graph(positions_m[here], self.ctx.comm_range_m)
            linked = len(connected_components(adj)) == 1  # can all talk (bodies may crowd)
            everyone = set(here) >= expected[index] and linked
            if len(here) >= 2 and (due and everyone or step >= deadline[index]):
                out.append(tuple(here))
        return out

    # --- the leader's plan ------------------------------------------------------------------
    def coordinate(
        self,
        meeting: Meeting,
        agents: dict[int, Agent],
        views: dict[int, RobotView],
        fused_map: np.ndarray,
        fused_history: History,
    ) -> None:
        """Keep the team's pending schedule, or (at its rendezvous) plan the next one."""
        now = int(meeting.step)
        ids = sorted(int(i) for i in meeting.members)
        present = set(ids)
        prs = {i: a for i in ids if isinstance(a := agents[i], PRSAgent)}
        grace = self.params.grace_steps
        held = {a.rendezvous.index: a.rendezvous for a in prs.values() if a.rendezvous}
        early = self.params.serendipity

        def holds(rv: Rendezvous) -> bool:
            """Whether this meeting is rv's rendezvous (else rv stays pending)."""
            if now >= rv.step + grace:
                return True  # the deadline: whoever is here
            everyone = set(rv.members) <= present
            return everyone and (early or now >= rv.step)

        pending = [rv for rv in held.values() if not holds(rv)]
        if pending:
            kept = min(pending, key=lambda rv: (rv.step, rv.index))
            members = tuple(sorted(set(kept.members) | present))
            merged = replace(kept, members=members)
            self.log[kept.index]["members"] = list(members)
            for a in prs.values():
                own = a.rendezvous is not None and a.rendezvous.index == kept.index
                # a newcomer (alone, or of another team) heads out and returns for this one
                a.assign(merged, members, a.sector if own else None, fresh=not own)
            return
        team = set(ids)
        for a in prs.values():
            team |= set(a.team)
        for rv in held.values():  # superseded by the plan below: held (early, on time or late)
            entry = self.log[rv.index]
            if entry.get("held_step") is None:
                entry["held_step"] = now
                entry["attended"] = sorted(present & set(rv.members))
        positions = np.stack([views[i].pose[:2] for i in ids])
        headings = np.array([float(views[i].pose[2]) for i in ids])
        point = rendezvous_point(
            fused_map,
            self.ctx.cell_m,
            positions,
            self.params.block_cells,
            self.ctx.inflate_cells,
        )
        rendezvous = None
        start = now + self.ctx.meeting_steps
        first = all(a.rendezvous_count == 0 for a in prs.values())
        area = int(np.count_nonzero(fused_map != UNKNOWN))
        b = self.params.b_steps
        a_steps = self.params.first_a_steps if first else travel_steps(area, self.ctx.gamma)
        t_r = rendezvous_time_steps(
            start, first, area, self.ctx.gamma, b, self.params.first_a_steps
        )
        if point is not None and t_r + self.ctx.meeting_steps + b <= self.ctx.tau_steps:
            rendezvous = Rendezvous(
                index=len(self.log),
                point_m=(float(point[0]), float(point[1])),
                step=t_r,
                members=tuple(ids),
                scheduled_at=now,
                leader=int(meeting.leader if meeting.leader is not None else ids[0]),
                a_steps=a_steps,
                b_steps=b,
            )
            self.log.append({**rendezvous.to_dict(), "held_step": None, "attended": []})
            self.first_a_used += int(first)
            team_ids = tuple(ids)
        else:
            team_ids = tuple(sorted(team))
        apex = tuple(float(v) for v in (positions.mean(axis=0) if point is None else point))
        if self.params.balance_sectors and point is not None and rendezvous is not None:
            # reach: half the time to t_r driven out (then back), plus the sensing range
            reach_m = 0.5 * (t_r - start) * self.ctx.max_speed_mps * self.ctx.dt_s + self.ctx.r_m
            offset = balanced_offset(
                fused_map,
                self.ctx.cell_m,
                np.asarray(point, dtype=float),
                len(ids),
                reach_m,
                self.params.balance_offsets,
            )
            made = make_sectors(apex, len(ids), offset, now)
            order = assign_sectors(apex, made, positions, headings)
            sectors = {i: replace(made[k], owner=i) for i, k in zip(ids, order, strict=True)}
        else:
            sectors = plan_sectors(apex, ids, positions, headings, now)
        plan = None if rendezvous is None else rendezvous.to_dict()
        for i in ids:
            given = sectors[i].history_entry()  # eq. 8, plus the team and its schedule
            fused_history.set(
                replace(given, data={**given.data, "team": list(team_ids), "rendezvous": plan})
            )
            if i in prs:
                prs[i].assign(rendezvous, team_ids, sectors[i], fresh=True)

    def outputs(self, agents: dict[int, Agent]) -> dict[str, Any]:
        """The rendezvous log, the latest sectors, drops, and the counters of the PRS rules.

        ``counts``: ``rendezvous_scheduled``; ``rendezvous_held`` (a meeting was that
        rendezvous: at t_r with everyone, late, or at the deadline) of which
        ``rendezvous_complete`` (every expected member attended); ``rendezvous_missed``
        (scheduled, never held); ``members_absent`` (expected members missing at the held
        ones); ``members_dropped`` (robots that left a schedule nobody renewed);
        ``turn_backs`` (robots that turned back for a rendezvous); ``first_a_used`` (schedules
        with the first rendezvous's a); ``plans_outside_sector`` (frontier goals taken outside
        the robot's sector, none being reachable inside). ``a_steps`` and ``interval_steps``
        (2a + b: t_r minus the end of the meeting that planned it) list the values used, one
        per schedule.
        """
        sectors = []
        outbound = {}
        drops = []
        turn_backs = outside = stuck = 0
        for i in sorted(agents):
            a = agents[i]
            if isinstance(a, PRSAgent):
                if a.sector is not None:
                    sectors.append(sector_output(a.sector))
                outbound[str(i)] = int(a.outbound_steps)
                drops += [{"robot": i, **d} for d in a.drops]
                turn_backs += len(a.turned_back_steps)
                outside += a.plans_outside_preferred
                stuck += a.stuck_replans
        held = [e for e in self.log if e.get("held_step") is not None]
        delta = int(self.ctx.meeting_steps)
        return {
            "rendezvous": [dict(e) for e in self.log],
            "sectors": sectors,
            "dropped": drops,
            "outbound_steps": outbound,
            "counts": {
                "rendezvous_scheduled": len(self.log),
                "rendezvous_held": len(held),
                "rendezvous_complete": sum(
                    1 for e in held if set(e["attended"]) >= set(e["members"])
                ),
                "rendezvous_missed": len(self.log) - len(held),
                "members_absent": sum(len(set(e["members"]) - set(e["attended"])) for e in held),
                "members_dropped": len(drops),
                "turn_backs": turn_backs,
                "first_a_used": self.first_a_used,
                "plans_outside_sector": outside,
                "return_stuck_replans": stuck,
            },
            "a_steps": [int(e["a_steps"]) for e in self.log],
            "interval_steps": [int(e["step"]) - int(e["scheduled_at"]) - delta for e in self.log],
        }
