"""Zigzag (boustrophedon) coverage of a rectangular exploration region (paper section III-F).

The lanes (``navigation/lanes.py``: 2r apart along the longer side, from the corner nearest
the robot) are walked by ``ZigzagCoverer``.

Around obstacles (section III-B, "keeps the pattern to the extent possible"): each lane is
sampled into points ``point_step_m`` apart. ``ZigzagCoverer`` walks them in order, on the
robot's own map, with this rule:

* a point is *done* when the robot comes within ``reach_tol_m`` of it;
* a point is *skipped* when its cell is OCCUPIED (or within ``clearance_m`` of an OCCUPIED
  cell), when it lies outside the grid and the robot has sensed the grid edge next to it (the
  edge cell is known: the boundary wall has been seen), or when the straight line to it is
  blocked and it is not reachable through known-free or unknown cells (enclosed);
* otherwise it is the target. If the straight line to it crosses known obstacles the robot
  detours (``DetourPlanner``, default Distance Bug) through non-occupied cells and rejoins
  the lane at that point -- the next reachable point of the same lane past the obstacle. A
  lane with no reachable point left is dropped and the pattern moves on to the next lane.

Unknown cells count as passable (optimistic): a point behind unseen obstacles stays a target
until the robot senses what is in the way.

With ``defer_detour_m`` (SOS: 2 lane spacings) a detour longer than the straight line by more
than that -- round the end of a wall that cuts the region -- is not driven at once: the lane
points behind it are deferred and the pattern goes on with the next lane on the robot's side;
the deferred pieces are covered afterwards as extra lanes, nearest end first
(``_defer_long_detour``, ``_begin_pass``). The lanes are the same; only their order changes.
"""

from __future__ import annotations

import math

import numpy as np

from bullet_search.navigation.cell_walks import (
    first_blocked_t,
    segment_blocked_m,
    xy_to_cell,
    xy_to_cells,
)
from bullet_search.navigation.lanes import Rect, lane_segments, sample_lane
from bullet_search.navigation.zigzag_hooks import (
    BugDetour,
    ConnectedComponents,
    DetourPlanner,
    EdgeCellKnown,
    InflatedObstacles,
    ObstacleSource,
    OutsidePolicy,
    Reachability,
)

_EPS = 1e-9


class ZigzagCoverer:
    """Stateful zigzag over one region that keeps the pattern around obstacles.

    Call ``next_target`` (or ``next_path``) every control step with the robot's position and
    its current map (uint8 UNKNOWN/FREE/OCCUPIED); ``None`` means the pattern is finished.
    The rule is in the module docstring. Its collaborators come through the constructor:
    ``obstacles`` (what blocks, default the OCCUPIED cells grown by ``clearance_m``),
    ``outside`` (which points are known to lie outside the world, default ``EdgeCellKnown``),
    ``reachable`` (default ``ConnectedComponents``) and ``detours`` (default ``BugDetour`` with
    the default ``DetourRules``; SOS declares its own, ``strategies/sos/coverer.py``).
    """

    def __init__(
        self,
        region: Rect,
        lane_spacing_m: float,
        cell_m: float,
        start_xy_m: np.ndarray | tuple[float, float] | None = None,
        *,
        point_step_m: float | None = None,
        reach_tol_m: float | None = None,
        clearance_m: float = 0.0,
        end_inset_m: float | None = None,
        bug_max_steps: int = 20_000,
        defer_detour_m: float | None = None,
        defer_passes: int = 3,
        revisit_deferred: bool = True,
        obstacles: ObstacleSource | None = None,
        outside: OutsidePolicy | None = None,
        reachable: Reachability | None = None,
        detours: DetourPlanner | None = None,
    ) -> None:
        self.region = region
        self.lane_spacing_m = float(lane_spacing_m)
        self.cell_m = float(cell_m)
        self.point_step_m = float(point_step_m or lane_spacing_m / 8.0)
        self.reach_tol_m = float(reach_tol_m or max(1.5 * cell_m, self.point_step_m / 2.0))
        clearance_cells = max(0, math.ceil(clearance_m / cell_m - _EPS))
        self.obstacles: ObstacleSource = obstacles or InflatedObstacles(clearance_cells)
        self.outside: OutsidePolicy = outside or EdgeCellKnown(cell_m)
        self.reachable: Reachability = reachable or ConnectedComponents(cell_m)
        self.detours: DetourPlanner = detours or BugDetour(cell_m, bug_max_steps)
        start = None if start_xy_m is None else np.asarray(start_xy_m, dtype=float).reshape(2)
        segs = lane_segments(region, lane_spacing_m, start, end_inset_m)
        self.lanes: list[np.ndarray] = [sample_lane(s, self.point_step_m) for s in segs]
        self.lane_index = 0
        self.point_index = 0
        self.skipped: list[np.ndarray] = []
        self.defer_detour_m = defer_detour_m
        self.defer_passes = int(defer_passes)
        self.revisit_deferred = bool(revisit_deferred)
        self.deferred: list[np.ndarray] = []  # lane pieces behind long detours, for later
        self.passes = 0  # passes over deferred pieces begun
        self.deferrals = 0  # lane pieces deferred
        self._pos = np.zeros(2) if start is None else start.copy()  # the robot when last asked

    # state ---------------------------------------------------------------------------
    @property
    def done(self) -> bool:
        return self.lane_index >= len(self.lanes)

    @property
    def key(self) -> tuple[int, int]:
        """(lane, point) of the pending lane point."""
        return (self.lane_index, self.point_index)

    @property
    def current_point(self) -> np.ndarray | None:
        """The pending lane point (before any check against the map)."""
        if self.done:
            return None
        return self.lanes[self.lane_index][self.point_index]

    @property
    def detouring(self) -> bool:
        """Whether the pending point is being reached on a detour."""
        return self.detours.active_for(self.key)

    def advance(self) -> None:
        """Count the pending point as done."""
        self.point_index += 1
        if self.point_index >= len(self.lanes[self.lane_index]):
            self._next_lane()
        self.detours.reset()

    def _next_lane(self) -> None:
        self.lane_index += 1
        self.point_index = 0
        if self.done and self.deferred:
            if self.revisit_deferred:
                self._begin_pass()
            else:  # left to the caller (SOS: the remnants, sampled by seeds)
                self.skipped.extend(p for piece in self.deferred for p in piece)
                self.deferred = []

    def restart_nearest(self, position_m: np.ndarray) -> bool:
        """Before the pattern has begun: start it at the lane end nearest ``position_m`` (the
        lanes in reverse order and/or every lane reversed, the pattern kept). For lanes moved
        after they were laid out (SOS moves them off sensed walls: a region reaching beyond
        the world); returns whether the order changed."""
        if self.lane_index or self.point_index or self.passes or self.deferred or not self.lanes:
            return False
        pos = np.asarray(position_m, dtype=float).reshape(2)
        best = (float(np.hypot(*(self.lanes[0][0] - pos))), False, False)
        for rev in (False, True):
            for flip in (False, True):
                first = self.lanes[-1 if rev else 0]
                d = float(np.hypot(*((first[-1] if flip else first[0]) - pos)))
                if d < best[0] - _EPS:
                    best = (d, rev, flip)
        _, rev, flip = best
        if not (rev or flip):
            return False
        lanes = self.lanes[::-1] if rev else self.lanes
        self.lanes = [lane[::-1].copy() for lane in lanes] if flip else list(lanes)
        self.detours.reset()
        return True

    def skip_current(self) -> None:
        """Give up the pending point (e.g. the caller found it unreachable in practice)."""
        if not self.done:
            self.skipped.append(self.lanes[self.lane_index][self.point_index].copy())
            self.advance()

    # targets ---------------------------------------------------------------------------
    def next_target(
        self, position_m: np.ndarray | tuple[float, float], known_map: np.ndarray
    ) -> np.ndarray | None:
        """The lane point to head for now, or None when the pattern is finished."""
        pos = np.asarray(position_m, dtype=float).reshape(2)
        self._pos = pos.copy()
        return self._next_target(pos, known_map, self.obstacles(known_map))

    def _next_target(
        self, pos: np.ndarray, known_map: np.ndarray, blocked: np.ndarray
    ) -> np.ndarray | None:
        while not self.done:
            point = self.lanes[self.lane_index][self.point_index]
            if float(np.hypot(*(point - pos))) <= self.reach_tol_m:
                self.advance()
                continue
            seen = self.outside(point, known_map)
            if seen is True:
                self.skip_current()
                continue
            if seen is None:
                row, col = xy_to_cell(point, self.cell_m)
                if blocked[row, col]:
                    self.skip_current()
                    continue
                if (
                    not self.detouring
                    and segment_blocked_m(pos, point, blocked, self.cell_m)
                    and not self.reachable(pos, point, blocked)
                ):
                    self.skip_current()
                    continue
            return point.copy()
        return None

    def next_path(
        self, position_m: np.ndarray | tuple[float, float], known_map: np.ndarray
    ) -> np.ndarray | None:
        """(k, 2) waypoints to follow now, or None when the pattern is finished.

        On a clear line: the straight run along the current lane up to the last consecutive
        point that is still clear (so the robot drives the lane without stopping at every
        sample). Otherwise a detour to the target (``detours``), kept while it stays clear.
        """
        pos = np.asarray(position_m, dtype=float).reshape(2)
        self._pos = pos.copy()
        blocked = self.obstacles(known_map)
        for _ in range(4 * sum(len(lane) for lane in self.lanes) + 1):
            target = self._next_target(pos, known_map, blocked)
            if target is None:
                return None
            if not segment_blocked_m(pos, target, blocked, self.cell_m):
                return self._lane_run(target, blocked)
            path = self.detours.path(pos, target, blocked, self.key)
            if path is not None:
                if self._defer_long_detour(pos, target, path, blocked):
                    continue
                return path
            self.skip_current()
        return None

    # deferral ------------------------------------------------------------------------------
    def _defer_long_detour(
        self, pos: np.ndarray, target: np.ndarray, path: np.ndarray, blocked: np.ndarray
    ) -> bool:
        """Leave for later the lane points behind a long detour; True when some were deferred.

        A detour longer than the straight line by more than ``defer_detour_m`` (round the end
        of a wall that cuts the region) re-senses the robot's own cells all the way there and,
        on the next lane, all the way back: a region cut by a wall would cost that once per
        lane. Instead the points of this lane from the pending one up to the first point the
        robot sees in a straight line are deferred; with none such, the rest of the lane is,
        and the pattern turns onto the next lane on the robot's side. When the lanes are done
        the deferred pieces are covered as a new pass (``_begin_pass``), at most
        ``defer_passes`` times; after that a detour is always taken.
        """
        if self.defer_detour_m is None or self.passes >= self.defer_passes:
            return False
        pts = np.vstack([pos.reshape(1, 2), path])
        length = float(np.hypot(*np.diff(pts, axis=0).T).sum())
        if length - float(np.hypot(*(target - pos))) <= self.defer_detour_m:
            return False
        lane = self.lanes[self.lane_index]
        j = self.point_index + 1
        while j < len(lane) and segment_blocked_m(pos, lane[j], blocked, self.cell_m):
            j += 1
        self.deferred.append(lane[self.point_index : j].copy())
        self.deferrals += 1
        self.detours.reset()
        if j < len(lane):
            self.point_index = j
        else:
            self._next_lane()
        return True

    def _begin_pass(self) -> None:
        """The deferred pieces become the next lanes: nearest end first, from the end of the
        previous one (the robot is there when it gets to them), each driven from that end."""
        pieces = self.deferred
        self.deferred = []
        self.passes += 1
        at = self._pos
        while pieces:
            starts = np.array([p[0] for p in pieces])
            ends = np.array([p[-1] for p in pieces])
            d0 = np.hypot(*(starts - at).T)
            d1 = np.hypot(*(ends - at).T)
            k = int(np.argmin(np.minimum(d0, d1)))
            piece = pieces.pop(k)
            if d1[k] < d0[k] - _EPS:
                piece = piece[::-1].copy()
            self.lanes.append(piece)
            at = piece[-1]

    def _lane_run(self, target: np.ndarray, blocked: np.ndarray) -> np.ndarray:
        """[target, farthest point of the lane reachable along the lane without a block]."""
        pts = self.lanes[self.lane_index][self.point_index :]
        rows, cols = xy_to_cells(pts, self.cell_m)
        inside = (rows >= 0) & (rows < blocked.shape[0]) & (cols >= 0) & (cols < blocked.shape[1])
        n_in = len(pts) if inside.all() else int(np.argmin(inside))
        if n_in <= 1:
            return target.reshape(1, 2)
        end = pts[n_in - 1]
        (px, py), (qx, qy) = (pts[0] / self.cell_m).tolist(), (end / self.cell_m).tolist()
        t_hit = first_blocked_t(px, py, qx, qy, blocked, False)  # the lane lies in the grid
        length = math.hypot(qx - px, qy - py)  # traverse_cells' length of the same segment
        reach = length * self.cell_m if t_hit is None else t_hit * self.cell_m
        reach -= _EPS
        along = np.hypot(*(pts[:n_in] - pts[0]).T)
        # none within reach: the lane enters a blocked cell at once (its first point lies on
        # the edge of that cell, whose neighbour holds the point: world1, N = 10, seed 0)
        within = np.flatnonzero(along <= reach)
        last = int(within[-1]) if within.size else 0
        if last == 0:
            return target.reshape(1, 2)
        return np.array([target, pts[last]])
