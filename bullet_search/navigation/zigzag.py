"""Zigzag (boustrophedon) coverage of a rectangular exploration region (paper section III-F).

Lanes run along the region's longer side, ``lane_spacing_m`` apart (the sensor footprint's
width, 2r); the first lane is half a spacing (r) in from the edge and the last lane is clamped
to half a spacing in from the opposite edge, so ``ceil(short / spacing)`` lanes cover the short
side. Lanes stop ``end_inset_m`` short of the region's ends; the default (1 - 1/sqrt 2) r
(0.29 m for r = 1 m) keeps the swept disks covering 99.9 % of the region while keeping lane ends
off a wall that may run along the region's edge (0 reaches the corners exactly). The pattern
starts at the corner nearest the robot.

Around obstacles (section III-B, "keeps the pattern to the extent possible"): each lane is
sampled into points ``point_step_m`` apart. ``ZigzagCoverer`` walks them in order, on the
robot's own map, with this rule:

* a point is *done* when the robot comes within ``reach_tol_m`` of it;
* a point is *skipped* when its cell is OCCUPIED (or within ``clearance_m`` of an OCCUPIED
  cell), when it lies outside the grid and the robot has sensed the grid edge next to it (the
  edge cell is known: the boundary wall has been seen), or when the straight line to it is
  blocked and it is not reachable through known-free or unknown cells (enclosed);
* otherwise it is the target. If the straight line to it crosses known obstacles the robot
  detours with Distance Bug through non-occupied cells and rejoins the lane at that point --
  the next reachable point of the same lane past the obstacle. A lane with no reachable point
  left is dropped and the pattern moves on to the next lane.

Unknown cells count as passable (optimistic): a point behind unseen obstacles stays a target
until the robot senses what is in the way.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from bullet_search.errors import InputError
from bullet_search.navigation.distance_bug import distance_bug_path
from bullet_search.navigation.grid import (
    FREE,
    OCCUPIED,
    UNKNOWN,
    inflate,
    segment_blocked_m,
    traverse_cells,
    xy_to_cell,
    xy_to_cells,
)
from bullet_search.strategies.sos.regions import Region

_EPS = 1e-9
DEFAULT_END_INSET = 1.0 - 1.0 / math.sqrt(2.0)  # times r = lane_spacing / 2


def lane_offsets_m(short_m: float, lane_spacing_m: float) -> np.ndarray:
    """Cross-lane positions, from 0 at one long edge: r, 3r, ..., last clamped to short - r.

    ``ceil(short / spacing)`` lanes; a region narrower than one spacing gets one central lane.
    """
    if lane_spacing_m <= 0:
        raise InputError(f"lane spacing must be positive, got {lane_spacing_m!r}")
    half = lane_spacing_m / 2.0
    if short_m <= lane_spacing_m + _EPS:
        return np.array([short_m / 2.0])
    n = math.ceil(short_m / lane_spacing_m - _EPS)
    offsets = half + lane_spacing_m * np.arange(n)
    offsets[-1] = min(offsets[-1], short_m - half)
    return offsets


def _lane_segments(
    region: Region,
    lane_spacing_m: float,
    start_xy_m: np.ndarray | None,
    end_inset_m: float | None,
) -> list[np.ndarray]:
    """Each lane as a (2, 2) array [begin, end] in travel order, from the nearest corner."""
    if end_inset_m is None:
        end_inset_m = DEFAULT_END_INSET * lane_spacing_m / 2.0
    along_x = region.width_m >= region.height_m
    if along_x:
        lo, hi, cross0, short = region.x_m, region.x2_m, region.y_m, region.height_m
    else:
        lo, hi, cross0, short = region.y_m, region.y2_m, region.x_m, region.width_m
    inset = min(max(end_inset_m, 0.0), (hi - lo) / 2.0)
    a, b = lo + inset, hi - inset
    cross = cross0 + lane_offsets_m(short, lane_spacing_m)
    best: list[np.ndarray] | None = None
    best_d = math.inf
    for lanes_reversed in (False, True):
        cs = cross[::-1] if lanes_reversed else cross
        for first_forward in (True, False):
            lanes = []
            for k, c in enumerate(cs):
                forward = first_forward == (k % 2 == 0)
                s, e = (a, b) if forward else (b, a)
                seg = np.array([[s, c], [e, c]]) if along_x else np.array([[c, s], [c, e]])
                lanes.append(seg)
            d = 0.0 if start_xy_m is None else float(np.hypot(*(lanes[0][0] - start_xy_m)))
            if d < best_d - _EPS:
                best, best_d = lanes, d
    assert best is not None
    return best


def zigzag_lanes(
    region: Region,
    lane_spacing_m: float,
    start_xy_m: np.ndarray | tuple[float, float] | None = None,
    *,
    end_inset_m: float | None = None,
) -> np.ndarray:
    """(2k, 2) waypoints of the boustrophedon over ``region``: begin and end of each lane.

    Starts at the corner nearest ``start_xy_m`` (lower-left when None); see the module
    docstring for lane placement.
    """
    start = None if start_xy_m is None else np.asarray(start_xy_m, dtype=float).reshape(2)
    return np.concatenate(_lane_segments(region, lane_spacing_m, start, end_inset_m), axis=0)


def _sample_lane(seg: np.ndarray, step_m: float) -> np.ndarray:
    """Points from seg[0] to seg[1] inclusive, at most ``step_m`` apart."""
    length = float(np.hypot(*(seg[1] - seg[0])))
    n = max(1, math.ceil(length / step_m - _EPS))
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    return seg[0] + t * (seg[1] - seg[0])


class ZigzagCoverer:
    """Stateful zigzag over one region that keeps the pattern around obstacles.

    Call ``next_target`` (or ``next_path``) every control step with the robot's position and
    its current map (uint8 UNKNOWN/FREE/OCCUPIED); ``None`` means the pattern is finished.
    The rule is in the module docstring.
    """

    def __init__(
        self,
        region: Region,
        lane_spacing_m: float,
        cell_m: float,
        start_xy_m: np.ndarray | tuple[float, float] | None = None,
        *,
        point_step_m: float | None = None,
        reach_tol_m: float | None = None,
        clearance_m: float = 0.0,
        end_inset_m: float | None = None,
        bug_max_steps: int = 20_000,
    ) -> None:
        self.region = region
        self.lane_spacing_m = float(lane_spacing_m)
        self.cell_m = float(cell_m)
        self.point_step_m = float(point_step_m or lane_spacing_m / 8.0)
        self.reach_tol_m = float(reach_tol_m or max(1.5 * cell_m, self.point_step_m / 2.0))
        self.clearance_cells = max(0, math.ceil(clearance_m / cell_m - _EPS))
        self.bug_max_steps = int(bug_max_steps)
        start = None if start_xy_m is None else np.asarray(start_xy_m, dtype=float).reshape(2)
        segs = _lane_segments(region, lane_spacing_m, start, end_inset_m)
        self.lanes: list[np.ndarray] = [_sample_lane(s, self.point_step_m) for s in segs]
        self.lane_index = 0
        self.point_index = 0
        self.skipped: list[np.ndarray] = []
        self._detour: np.ndarray | None = None
        self._detour_target: tuple[int, int] | None = None
        self._detour_from = 0

    # state ---------------------------------------------------------------------------
    @property
    def done(self) -> bool:
        return self.lane_index >= len(self.lanes)

    @property
    def current_point(self) -> np.ndarray | None:
        """The pending lane point (before any check against the map)."""
        if self.done:
            return None
        return self.lanes[self.lane_index][self.point_index]

    def _advance(self) -> None:
        self.point_index += 1
        if self.point_index >= len(self.lanes[self.lane_index]):
            self.lane_index += 1
            self.point_index = 0
        self._detour = None
        self._detour_target = None

    def skip_current(self) -> None:
        """Give up the pending point (e.g. the caller found it unreachable in practice)."""
        if not self.done:
            self.skipped.append(self.lanes[self.lane_index][self.point_index].copy())
            self._advance()

    # map checks ------------------------------------------------------------------------
    def _blocked(self, known_map: np.ndarray) -> np.ndarray:
        return inflate(known_map == OCCUPIED, self.clearance_cells)

    def _outside_seen(self, point: np.ndarray, known_map: np.ndarray) -> bool | None:
        """None if the point is in the grid; else whether the edge cell next to it is known."""
        row, col = xy_to_cell(point, self.cell_m)
        rows, cols = known_map.shape
        if 0 <= row < rows and 0 <= col < cols:
            return None
        edge = known_map[min(max(row, 0), rows - 1), min(max(col, 0), cols - 1)]
        return bool(edge != UNKNOWN)

    def _reachable(self, position: np.ndarray, point: np.ndarray, blocked: np.ndarray) -> bool:
        """Same 8-connected component of non-blocked cells (unknown counts as passable)."""
        prow, pcol = xy_to_cell(position, self.cell_m)
        trow, tcol = xy_to_cell(point, self.cell_m)
        rows, cols = blocked.shape
        if not (0 <= prow < rows and 0 <= pcol < cols) or blocked[prow, pcol]:
            return True  # robot off-grid or in a clearance zone: cannot judge, assume yes
        _, labels = cv2.connectedComponents((~blocked).astype(np.uint8), connectivity=8)
        return bool(labels[prow, pcol] == labels[trow, tcol])

    # targets ---------------------------------------------------------------------------
    def next_target(
        self, position_m: np.ndarray | tuple[float, float], known_map: np.ndarray
    ) -> np.ndarray | None:
        """The lane point to head for now, or None when the pattern is finished."""
        pos = np.asarray(position_m, dtype=float).reshape(2)
        return self._next_target(pos, known_map, self._blocked(known_map))

    def _next_target(
        self, pos: np.ndarray, known_map: np.ndarray, blocked: np.ndarray
    ) -> np.ndarray | None:
        while not self.done:
            point = self.lanes[self.lane_index][self.point_index]
            if float(np.hypot(*(point - pos))) <= self.reach_tol_m:
                self._advance()
                continue
            seen = self._outside_seen(point, known_map)
            if seen is True:
                self.skip_current()
                continue
            if seen is None:
                row, col = xy_to_cell(point, self.cell_m)
                if blocked[row, col]:
                    self.skip_current()
                    continue
                detouring = self._detour_target == (self.lane_index, self.point_index)
                if (
                    not detouring
                    and segment_blocked_m(pos, point, blocked, self.cell_m)
                    and not self._reachable(pos, point, blocked)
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
        sample). Otherwise a Distance Bug detour to the target, cached while it stays clear.
        """
        pos = np.asarray(position_m, dtype=float).reshape(2)
        blocked = self._blocked(known_map)
        for _ in range(4 * sum(len(lane) for lane in self.lanes) + 1):
            target = self._next_target(pos, known_map, blocked)
            if target is None:
                return None
            if not segment_blocked_m(pos, target, blocked, self.cell_m):
                return self._lane_run(target, blocked)
            path = self._detour_path(pos, target, blocked)
            if path is not None:
                return path
            self.skip_current()
        return None

    def _lane_run(self, target: np.ndarray, blocked: np.ndarray) -> np.ndarray:
        """[target, farthest point of the lane reachable along the lane without a block]."""
        pts = self.lanes[self.lane_index][self.point_index :]
        rows, cols = xy_to_cells(pts, self.cell_m)
        inside = (rows >= 0) & (rows < blocked.shape[0]) & (cols >= 0) & (cols < blocked.shape[1])
        n_in = len(pts) if inside.all() else int(np.argmin(inside))
        if n_in <= 1:
            return target.reshape(1, 2)
        end = pts[n_in - 1]
        rows, cols, t_enter, length = traverse_cells(pts[0] / self.cell_m, end / self.cell_m)
        hit = np.flatnonzero(blocked[rows, cols])
        reach = length * self.cell_m if hit.size == 0 else float(t_enter[hit[0]]) * self.cell_m
        reach -= _EPS
        along = np.hypot(*(pts[:n_in] - pts[0]).T)
        last = int(np.flatnonzero(along <= reach)[-1])
        if last == 0:
            return target.reshape(1, 2)
        return np.stack([target, pts[last]])

    def _detour_path(
        self, pos: np.ndarray, target: np.ndarray, blocked: np.ndarray
    ) -> np.ndarray | None:
        """Remaining waypoints of the cached detour, or a new Distance Bug detour (None: fail)."""
        key = (self.lane_index, self.point_index)
        if self._detour is not None and self._detour_target == key:
            self._detour_from = _progress(self._detour, pos, self._detour_from)
            rest = self._detour[self._detour_from + 1 :]
            if len(rest) and not _path_blocked(np.vstack([pos, rest]), blocked, self.cell_m):
                return rest
        result = distance_bug_path(pos, target, blocked, self.cell_m, self.bug_max_steps)
        if not result.reached:
            self._detour, self._detour_target = None, None
            return None
        self._detour, self._detour_target, self._detour_from = result.path_m, key, 0
        return result.path_m[1:] if len(result.path_m) > 1 else result.path_m


def _progress(path: np.ndarray, pos: np.ndarray, start: int) -> int:
    """Index of the segment of ``path`` nearest to ``pos``, searching forward from ``start``."""
    a, b = path[start:-1], path[start + 1 :]
    if len(a) == 0:
        return start
    ab = b - a
    denom = np.maximum((ab * ab).sum(axis=1), _EPS)
    t = np.clip(((pos - a) * ab).sum(axis=1) / denom, 0.0, 1.0)
    d = np.hypot(*(a + t[:, None] * ab - pos).T)
    return start + int(np.argmin(d))


def _path_blocked(path: np.ndarray, blocked: np.ndarray, cell_m: float) -> bool:
    return any(
        segment_blocked_m(p, q, blocked, cell_m) for p, q in zip(path[:-1], path[1:], strict=False)
    )


# ----------------------------------------------------------------------------- seeds


def sample_seeds(region: Region, n: int, rng: np.random.Generator) -> np.ndarray:
    """(n, 2) points uniform over the region (section III-B: seeds estimate what is unexplored)."""
    if n < 0:
        raise InputError(f"seed count must be >= 0, got {n!r}")
    lo = np.array([region.x_m, region.y_m])
    hi = np.array([region.x2_m, region.y2_m])
    return rng.uniform(lo, hi, size=(n, 2))


def unexplored_estimate(
    region: Region,
    known_map: np.ndarray,
    seeds: np.ndarray,
    cell_m: float,
    from_xy_m: np.ndarray | tuple[float, float] | None = None,
) -> tuple[float, np.ndarray]:
    """(fraction_unexplored, points_unexplored_accessible) from seeds over the region.

    A seed counts when it lies inside the grid, in the region, on an UNKNOWN cell, and is
    accessible: its 8-connected component of non-OCCUPIED cells is the robot's (when
    ``from_xy_m`` is given and on a free cell) or, without a position, contains at least one
    FREE cell -- so unknown pockets sealed by known obstacles (e.g. a box's unseen interior)
    do not count. The fraction is over all seeds, so it estimates the share of the region's
    area still unexplored and accessible.
    """
    seeds = np.asarray(seeds, dtype=float).reshape(-1, 2)
    if len(seeds) == 0:
        return 0.0, np.zeros((0, 2))
    rows, cols = xy_to_cells(seeds, cell_m)
    grid_rows, grid_cols = known_map.shape
    inside = (rows >= 0) & (rows < grid_rows) & (cols >= 0) & (cols < grid_cols)
    x1, y1, x2, y2 = region.bounds_m
    in_region = (
        (seeds[:, 0] >= x1) & (seeds[:, 0] <= x2) & (seeds[:, 1] >= y1) & (seeds[:, 1] <= y2)
    )
    cand = inside & in_region
    cand[cand] = known_map[rows[cand], cols[cand]] == UNKNOWN
    if cand.any():
        passable = (known_map != OCCUPIED).astype(np.uint8)
        _, labels = cv2.connectedComponents(passable, connectivity=8)
        seed_labels = labels[rows[cand], cols[cand]]
        good: np.ndarray
        if from_xy_m is not None:
            prow, pcol = xy_to_cell(from_xy_m, cell_m)
            if 0 <= prow < grid_rows and 0 <= pcol < grid_cols and passable[prow, pcol]:
                good = seed_labels == labels[prow, pcol]
            else:
                good = seed_labels > 0
        else:
            free_labels = np.unique(labels[known_map == FREE])
            good = np.isin(seed_labels, free_labels[free_labels > 0])
        cand[cand] = good
    return float(cand.sum()) / len(seeds), seeds[cand]


def worth_covering(
    fraction_unexplored: float,
    area_m2: float,
    time_left_steps: float,
    *,
    lane_width_m: float,
    step_m: float,
    min_fraction: float = 0.1,
    fresh_overhead_steps: float = 0.0,
) -> bool:
    """Whether to cover a region's remaining unexplored, accessible part (section III-B).

    Rule, with U = fraction * area the unexplored accessible area: nothing left -> False. If
    the time left cannot pay for reaching a fresh region (``time_left_steps <=
    fresh_overhead_steps``: travel plus margin) -> True, the remnants are the only new cells
    within reach. Otherwise cover the remnants when they are significant compared with what a
    fresh region would give: U >= ``min_fraction`` * min(area, lane_width * step * time left)
    -- the second term is what the robot can still sweep (eq. 7), so near the end of the
    search even small remnants are worth it, and early on only sizeable ones are.
    """
    if fraction_unexplored <= 0.0 or time_left_steps <= 0.0:
        return False
    if time_left_steps <= fresh_overhead_steps:
        return True
    unexplored_m2 = fraction_unexplored * area_m2
    sweepable_m2 = lane_width_m * step_m * time_left_steps
    return unexplored_m2 >= min_fraction * min(area_m2, sweepable_m2)
