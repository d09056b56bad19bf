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

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from bullet_search.coordination.fusion import History
from bullet_search.coordination.meetings import Meeting, connected_components, proximity_graph
from bullet_search.coordination.sectors import Sector, assign_sectors, make_sectors, plan_sectors
from bullet_search.maps.cells import UNKNOWN
from bullet_search.navigation.planner import (
    Lattice,
    NavGrid,
    ShortestPaths,
    path_blocked,
    shortest_paths,
)
from bullet_search.strategies.ars import sector_blocks, sector_output
from bullet_search.strategies.base import (
    Action,
    Agent,
    FollowPath,
    Idle,
    RobotView,
    Strategy,
    StrategyContext,
)
from bullet_search.strategies.frontier import FrontierAgent, FrontierParams
from bullet_search.strategies.params import param
from bullet_search.strategies.prs_schedule import (
    FIRST_A_STEPS,
    Rendezvous,
    balanced_offset,
    rendezvous_point,
    rendezvous_time_steps,
    return_steps_needed,
    travel_steps,
)


@dataclass(frozen=True)
class PRSParams(FrontierParams):
    """Parameters of periodic rendezvous (besides the frontier ones)."""

    b_steps: int = param(100, ge=0, doc="exploration allowance b of t_r = 2a + b")
    first_a_steps: int = param(FIRST_A_STEPS, ge=0, doc="a for the first rendezvous")
    grace_steps: int = param(
        30, ge=0, doc="how long the team waits at the point for a late member after t_r"
    )
    margin_steps: int = param(10, ge=0, doc="safety margin of the turn-back rule, steps")
    margin_rel: float = param(0.1, ge=0, doc="... plus this share of the estimated driving time")
    return_unknown_cost: float = param(
        4.0, ge=0, doc="extra metres a metre through unknown cells costs on the way back"
    )
    refresh_steps: int = param(
        20, ge=0, doc="re-run Dijkstra from the point at most this often while exploring"
    )
    outbound_interrupted: bool = param(
        False, doc="also count the drive out from the point as travel"
    )
    serendipity: bool = param(
        False, doc="a whole team together before t_r holds the rendezvous at once"
    )
    balance_sectors: bool = param(
        True, doc="sectors at a rendezvous share the unknown within reach evenly"
    )
    balance_offsets: int = param(72, ge=1, doc="rotations of the sector boundaries tried")


DEFAULTS: dict[str, Any] = PRSParams().to_dict()  # the defaults as a plain dict (read-only use)


EXPLORING, RETURNING, WAITING = "exploring", "returning", "waiting"


class PRSAgent(FrontierAgent):
    """A frontier robot with a team schedule: explores its sector, returns in time, waits."""

    def __init__(
        self,
        robot_id: int,
        ctx: StrategyContext,
        rng: np.random.Generator,
        params: Mapping[str, Any],
    ) -> None:
        super().__init__(robot_id, ctx, rng, params)
        self.team: tuple[int, ...] = (robot_id,)
        self.rendezvous: Rendezvous | None = None
        self.sector: Sector | None = None
        self.rendezvous_count = 0  # schedules this robot has been part of (a = 50 only at 0)
        self.mode = EXPLORING
        self.step_m = ctx.max_speed_mps * ctx.dt_s
        self.arrive_m = 0.5 * ctx.comm_range_m
        self.turned_back_steps: list[int] = []  # when it started back (for tests and plots)
        self.arrived_steps: list[int] = []
        self.drops: list[dict[str, int]] = []  # schedules it gave up on: {"index", "step"}
        self.outbound_steps = 0  # steps driven out from a point before sensing anything new
        self.stuck_replans = 0  # return paths re-planned after a step without progress
        self._outbound_rev: int | None = None
        self._outbound = False
        self._field: ShortestPaths | None = None
        self._field_key: tuple | None = None
        self._field_rev = -1
        self._field_map_rev = -1
        self._field_step = -(10**9)
        self._return_rev = -1
        self._mask_key: tuple | None = None
        self._mask: np.ndarray | None = None

    # --- the leader's reply -----------------------------------------------------------------
    def assign(
        self,
        rendezvous: Rendezvous | None,
        team: tuple[int, ...],
        sector: Sector | None,
        fresh: bool,
    ) -> None:
        """Take the team's schedule (``fresh``: a newly planned one, so head out again)."""
        self.team = tuple(sorted(int(t) for t in team))
        if rendezvous is not None and rendezvous != self.rendezvous:
            self.rendezvous_count += 1
        self.rendezvous = rendezvous
        self.sector = sector
        self.follower.clear()
        if fresh or rendezvous is None:
            self.mode = EXPLORING
            self._outbound = True
            self._outbound_rev = None

    def leave_team(self, step: int) -> None:
        """Give up a schedule nobody renewed: explore alone until the next meeting."""
        if self.rendezvous is not None:
            self.drops.append({"index": self.rendezvous.index, "step": int(step)})
        self.rendezvous = None
        self.team = (self.robot_id,)
        self.sector = None
        self.mode = EXPLORING
        self.follower.clear()

    # --- frontier preference ----------------------------------------------------------------
    def preferred_blocks(self, view: RobotView, grid: NavGrid) -> np.ndarray | None:
        if self.sector is None:
            return None
        key = (self.sector, grid.shape, grid.block_m)
        if key != self._mask_key:
            self._mask_key = key
            self._mask = sector_blocks(self.sector, grid)
        return self._mask

    # --- distance back to the point ---------------------------------------------------------
    def _refresh_field(self, view: RobotView) -> ShortestPaths:
        rv = self.rendezvous
        assert rv is not None
        cost = float(self.params["return_unknown_cost"])
        if cost > 0:
            # the way back runs over known ground where it can: a path through unknown cells
            # may end at a wall found on the way, too late (world3, N = 2, seed 8: 3 m of
            # detour found while returning, the robot came after t_r + grace, the team broke up)
            cells = view.map.cells
            grid = NavGrid.from_map(
                cells,
                self.ctx.cell_m,
                int(self.params["block_cells"]),
                self.ctx.inflate_cells,
                soft_mask=cells == UNKNOWN,
                soft_cost=cost,
                inflation=self.inflation,
            )
        else:
            grid = self.nav_grid(view)
        if self.lattice is None or self.lattice.shape != grid.shape:
            self.lattice = Lattice(grid.shape)
        self._field = shortest_paths(grid, np.asarray(rv.point_m), self.lattice)
        self._field_key = (rv.index, rv.point_m)
        self._field_rev = view.map.obstacle_revision
        self._field_map_rev = view.map.revision
        self._field_step = view.step
        return self._field

    def _lookup(self, field: ShortestPaths, xy: np.ndarray) -> tuple[float, int]:
        """(path distance in metres from the point to ``xy``, block to start back from).

        The best of the robot's own block and its 8 neighbours: the field's distance to the
        block's centre plus the straight stretch from the robot to that centre. (inf, -1) when
        none is reachable.
        """
        grid = field.grid
        r0, c0 = grid.node_of(xy)
        rows, cols = grid.shape
        x, y = float(xy[0]), float(xy[1])
        size = grid.block_m
        best, best_node = math.inf, -1
        for r in range(max(r0 - 1, 0), min(r0 + 2, rows)):  # row-major: lowest index on ties
            for c in range(max(c0 - 1, 0), min(c0 + 2, cols)):
                node = r * cols + c
                d = float(field.dist[node])
                if d == math.inf:
                    continue
                cx = (c + grid.origin[1] + 0.5) * size
                cy = (r + grid.origin[0] + 0.5) * size
                total = d + math.hypot(x - cx, y - cy)
                if total < best:
                    best, best_node = total, node
        return best, best_node

    def distance_back_m(self, view: RobotView) -> float:
        """Path distance from the robot to the rendezvous point on its own map (metres; a
        metre through unknown cells counts 1 + ``return_unknown_cost``)."""
        rv = self.rendezvous
        assert rv is not None
        field = self._field
        stale = field is None or self._field_key != (rv.index, rv.point_m)
        if stale:
            field = self._refresh_field(view)
        assert field is not None
        dist, _ = self._lookup(field, view.xy_m)
        soft = float(self.params["return_unknown_cost"]) > 0
        changed = view.map.obstacle_revision != self._field_rev or (
            soft and view.map.revision != self._field_map_rev
        )
        if not stale and changed:
            # obstacles lengthen paths, newly known cells (with the unknown's extra cost)
            # shorten them: refresh when the field is old, or every refresh/4 steps once the
            # turn-back may be near, and (extra cost) before the rule fires on a stale field
            left = rv.step - view.step
            need = self.steps_needed(dist)
            refresh = int(self.params["refresh_steps"])
            age = view.step - self._field_step
            if (
                age >= refresh
                or (need + refresh >= left and age >= max(refresh // 4, 1))
                or (soft and need >= left and age > 0)
            ):
                field = self._refresh_field(view)
                dist, _ = self._lookup(field, view.xy_m)
        elif not math.isfinite(dist) and self._field_step != view.step:
            field = self._refresh_field(view)
            dist, _ = self._lookup(field, view.xy_m)
        return dist

    def steps_needed(self, distance_m: float) -> float:
        """Steps to drive back ``distance_m``: only to within ``arrive_m`` of the point."""
        return return_steps_needed(
            max(distance_m - self.arrive_m, 0.0),
            self.step_m,
            int(self.params["margin_steps"]),
            float(self.params["margin_rel"]),
        )

    def must_return(self, view: RobotView) -> bool:
        """The turn-back rule: steps needed to drive back (with margin) >= steps left to t_r."""
        rv = self.rendezvous
        assert rv is not None
        left = rv.step - view.step
        dist = self.distance_back_m(view)
        if not math.isfinite(dist):
            return False  # no known way back: keep exploring (the team will drop this robot)
        return self.steps_needed(dist) >= left

    def _return_path(self, view: RobotView) -> np.ndarray:
        rv = self.rendezvous
        assert rv is not None
        field = self._field
        if (
            field is None
            or self._field_key != (rv.index, rv.point_m)
            or self._field_rev != view.map.obstacle_revision
        ):
            field = self._refresh_field(view)
        _, node = self._lookup(field, view.xy_m)
        if self._stalled_steps >= 2:
            # stuck (e.g. the straight stretch to a neighbouring block cuts an obstacle's
            # corner): go through the centre of the robot's own block, as FrontierAgent does
            row, col = field.grid.node_of(view.xy_m)
            own = row * field.grid.shape[1] + col
            if math.isfinite(float(field.dist[own])):
                node = own
        if node < 0:
            return np.asarray([rv.point_m], dtype=float)  # unknown way: head straight for it
        return np.ascontiguousarray(field.path_m(node, drop_first=False)[::-1])

    # --- decision ---------------------------------------------------------------------------
    def _explore_step(self, view: RobotView) -> Action:
        action = self.explore(view)
        if self._outbound:
            if self._outbound_rev is None:
                self._outbound_rev = view.map.revision
            if view.map.revision != self._outbound_rev:
                self._outbound = False
            elif isinstance(action, FollowPath):
                self.outbound_steps += 1
                if self.params["outbound_interrupted"]:
                    return FollowPath(action.waypoints_m, True, "rendezvous_travel")
        return action

    def act(self, view: RobotView) -> Action:
        rv = self.rendezvous
        if rv is not None and view.step >= rv.step + int(self.params["grace_steps"]):
            self.leave_team(view.step)
            rv = None
        if rv is None:
            return self._explore_step(view)
        if self.mode == EXPLORING:
            if not self.must_return(view):
                return self._explore_step(view)
            self.mode = RETURNING
            self._outbound = False
            self.turned_back_steps.append(int(view.step))
            self.follower.clear()
            self._last_xy = None
        if self.mode == RETURNING:
            if float(np.hypot(*(view.xy_m - np.asarray(rv.point_m)))) <= self.arrive_m:
                self.mode = WAITING
                self.arrived_steps.append(int(view.step))
                self._last_xy = None
            else:
                # the first step without progress re-plans, the second starts from the own
                # block's centre (a robot stood 171 steps against a corner, missed the
                # rendezvous and broke up its team: world3, N = 2, seed 4)
                self._track_progress(view)
                self._last_xy = view.pose.copy()
                self.follower.advance(view.xy_m)
                replan = self.follower.done or self._stalled_steps > 0
                if replan:
                    self.stuck_replans += int(self._stalled_steps > 0)
                if not replan and view.map.obstacle_revision != self._return_rev:
                    replan = path_blocked(self.nav_grid(view), self.follower.path_m)
                self._return_rev = view.map.obstacle_revision
                if replan:
                    self.follower.set(self._return_path(view))
                if self.follower.done:
                    self.follower.set(np.asarray([rv.point_m], dtype=float))
                return FollowPath(self.follower.path_m, True, "rendezvous_travel")
        return Idle(True, "rendezvous_wait")

    def on_map_replaced(self) -> None:
        super().on_map_replaced()
        self._field = None

    def snapshot(self) -> dict[str, Any]:
        out = super().snapshot()
        out["mode"] = self.mode
        out["team"] = list(self.team)
        out["rendezvous"] = None if self.rendezvous is None else self.rendezvous.to_dict()
        out["sector"] = None if self.sector is None else self.sector.to_dict()
        return out


# ---------------------------------------------------------------------------------------------
# The strategy: the leader's planning and the scheduled meetings


class PRSStrategy(Strategy):
    """PRS: teams, rendezvous every 2a + b steps, sectors around the point in between."""

    name = "prs"
    coordinates = True
    description = "periodic rendezvous: teams meet every t_r = 2a + b (Hourani et al. 2013)"
    params_type = PRSParams

    def __init__(self, ctx: StrategyContext, rng: np.random.Generator) -> None:
        super().__init__(ctx, rng)
        self.params = self.parse_params(ctx.params)
        self.log: list[dict[str, Any]] = []  # every rendezvous scheduled, with its outcome
        self.first_a_used = 0  # schedules planned with the first rendezvous's a

    def make_agent(self, robot_id: int) -> Agent:
        return PRSAgent(robot_id, self.ctx, self.rng, self.params)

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
        grace = int(self.params["grace_steps"])
        early = bool(self.params["serendipity"])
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
        grace = int(self.params["grace_steps"])
        held = {a.rendezvous.index: a.rendezvous for a in prs.values() if a.rendezvous}
        early = bool(self.params["serendipity"])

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
            int(self.params["block_cells"]),
            self.ctx.inflate_cells,
        )
        rendezvous = None
        start = now + self.ctx.meeting_steps
        first = all(a.rendezvous_count == 0 for a in prs.values())
        area = int(np.count_nonzero(fused_map != UNKNOWN))
        b = int(self.params["b_steps"])
        a_steps = int(self.params["first_a_steps"]) if first else travel_steps(area, self.ctx.gamma)
        t_r = rendezvous_time_steps(
            start, first, area, self.ctx.gamma, b, int(self.params["first_a_steps"])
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
        if bool(self.params["balance_sectors"]) and point is not None and rendezvous is not None:
            # reach: half the time to t_r driven out (then back), plus the sensing range
            reach_m = 0.5 * (t_r - start) * self.ctx.max_speed_mps * self.ctx.dt_s + self.ctx.r_m
            offset = balanced_offset(
                fused_map,
                self.ctx.cell_m,
                np.asarray(point, dtype=float),
                len(ids),
                reach_m,
                int(self.params["balance_offsets"]),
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
