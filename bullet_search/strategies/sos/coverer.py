"""The zigzag coverer an SOS robot drives (paper section III-F), on the robot's cached masks.

``ZigzagCoverer`` (``navigation.zigzag``) with three changes for running every control step in
a simulation: it plans on the agent's per-revision obstacle mask (with the body clearance on
bullet) instead of inflating the whole map at each call; its straight lane runs are cached
until the pending lane point or the known obstacles change; and its Distance Bug detours keep
the following side chosen for a target (the shorter of both sides the first time), so a re-plan
after newly sensed obstacle cells does not turn the robot round. Lane points outside the grid
are skipped once the robot has sensed that side of the world (``extent.known_sides``).
"""

from __future__ import annotations

import numpy as np

from bullet_search.navigation.distance_bug import distance_bug_path
from bullet_search.navigation.grid import segment_blocked_m, xy_to_cell
from bullet_search.navigation.zigzag import ZigzagCoverer, _progress
from bullet_search.strategies.sos.planning import AgentMasks, string_pull


class CachedCoverer(ZigzagCoverer):
    """ZigzagCoverer that plans on the agent's cached hard-obstacle mask.

    The base class inflates the whole map on every call; here the agent hands in the mask it
    already keeps per obstacle revision (``use``), which also carries the body clearance.
    """

    near = False  # the robot is at the region: the coverer's own paths (else travel)
    _detour_mask: np.ndarray | None = None  # the obstacle mask the cached detour was checked on
    _side_for: dict = {}  # Distance Bug side chosen for the current target (replaced, not mutated)

    def use(
        self,
        masks: AgentMasks,
        cells: np.ndarray,
        obstacle_revision: int,
        sides: tuple[bool, bool, bool, bool],
    ) -> None:
        self._masks = masks
        self._hard = masks.clear(cells, obstacle_revision)
        self._sides = sides

    def next_path(
        self, position_m: np.ndarray | tuple[float, float], known_map: np.ndarray
    ) -> np.ndarray | None:
        """The base class's next path, with its straight lane runs cached: a run is rebuilt
        only when the pending lane point or the known obstacles change."""
        pos = np.asarray(position_m, dtype=float).reshape(2)
        self._advance_along(pos)
        target = self._next_target(pos, known_map, self._hard)
        if target is None:
            return None
        key = (id(self._hard), self.lane_index, self.point_index)
        if key == getattr(self, "_run_key", None):
            return self._run
        path = super().next_path(pos, known_map)
        is_run = (
            path is not None
            and self._detour is None
            and key == (id(self._hard), self.lane_index, self.point_index)
        )
        self._run_key, self._run = (key, path) if is_run else (None, None)
        return path

    def _advance_along(self, pos: np.ndarray, lateral_m: float = 0.3) -> None:
        """Count as done the lane points the robot has driven past on the lane: it is within
        ``lateral_m`` of the lane line and beyond them along the lane. A body following the
        lane run (bullet: pure pursuit skips passed waypoints) need not come within the reach
        tolerance of each point; without this the pattern would wait for one behind it."""
        lane_index = self.lane_index
        while not self.done and self.lane_index == lane_index:
            lane = self.lanes[self.lane_index]
            if len(lane) < 2:
                return
            unit = (lane[-1] - lane[0]) / max(float(np.hypot(*(lane[-1] - lane[0]))), 1e-12)
            rel = pos - lane[self.point_index]
            lateral = abs(rel[0] * unit[1] - rel[1] * unit[0])
            if lateral > lateral_m or float(rel @ unit) < 0.0:
                return
            self._advance()

    def _outside_seen(self, point: np.ndarray, known_map: np.ndarray) -> bool | None:
        """None inside the grid; outside, whether the robot has sensed that side (any part)."""
        row, col = xy_to_cell(point, self.cell_m)
        rows, cols = known_map.shape
        if 0 <= row < rows and 0 <= col < cols:
            return None
        south, north, west, east = self._sides
        return (
            (row < 0 and south)
            or (row >= rows and north)
            or (col < 0 and west)
            or (col >= cols and east)
        )

    def _blocked(self, known_map: np.ndarray) -> np.ndarray:
        return self._hard

    def _detour_path(
        self, pos: np.ndarray, target: np.ndarray, blocked: np.ndarray
    ) -> np.ndarray | None:
        """The base class's cached Distance Bug detour, with the following side kept per target.

        For a new target both sides are traced and the shorter path wins; re-plans for the same
        target (newly sensed obstacle cells) keep that side, so the robot does not dither
        between going round an obstacle one way and the other. Paths are pulled straight.
        """
        key = (self.lane_index, self.point_index)
        if self._detour is not None and self._detour_target == key:
            self._detour_from = _progress(self._detour, pos, self._detour_from)
            rest = self._detour[self._detour_from + 1 :]
            # kept while the leg being driven is clear: a later leg is checked when it
            # becomes the current one (obstacles are sensed on the way)
            if len(rest) and (
                self._detour_mask is blocked
                or not segment_blocked_m(pos, rest[0], blocked, self.cell_m)
            ):
                self._detour_mask = blocked
                return rest
        sides = [self._side_for[key]] if key in self._side_for else ["left", "right"]
        best: tuple[float, str, np.ndarray] | None = None
        for side in sides:
            result = distance_bug_path(
                pos, target, blocked, self.cell_m, self.bug_max_steps, side=side
            )
            if result.reached and (best is None or result.length_m < best[0]):
                best = (result.length_m, side, result.path_m)
        if best is None:
            self._detour, self._detour_target = None, None
            return None
        self._side_for = {key: best[1]}
        path = best[2]
        if len(path) > 2:  # boundary tracing moves cell by cell: pull it straight
            path = np.vstack([path[:1], string_pull(path[0], path[1:], blocked, self.cell_m)])
        self._detour, self._detour_target, self._detour_from = path, key, 0
        self._detour_mask = blocked
        return path[1:] if len(path) > 1 else path

    def _reachable(self, position: np.ndarray, point: np.ndarray, blocked: np.ndarray) -> bool:
        prow, pcol = xy_to_cell(position, self.cell_m)
        trow, tcol = xy_to_cell(point, self.cell_m)
        rows, cols = blocked.shape
        if not (0 <= prow < rows and 0 <= pcol < cols) or blocked[prow, pcol]:
            return True
        labels = self._masks.labels()
        return bool(labels[prow, pcol] == labels[trow, tcol])
