"""The zigzag an SOS robot drives (paper section III-F), composed on the robot's cached masks.

``SOSCoverer`` wraps a ``navigation.zigzag.ZigzagCoverer`` and hands it the SOS collaborators:

* ``AgentObstacles`` -- the agent's per-revision obstacle mask (with the body clearance on
  bullet) instead of inflating the whole map at each call;
* ``SensedSides`` -- a lane point outside the grid is skipped once the robot has sensed that
  side of the world (``extent.sides_of``);
* ``ConnectedComponents`` (``zigzag_hooks``) on the connected components the agent's masks
  already keep (``AgentMasks.labels``);
* ``SOS_DETOUR`` -- the rules of the navigation's one detour planner (``zigzag_hooks.BugDetour``)
  for SOS: Distance Bug detours that keep the following side chosen for a target (the shorter
  of both sides the first time), so a re-plan after newly sensed obstacle cells does not turn
  the robot round; the leg being driven is checked on every call (a leg planned across
  then-unknown cells of a thin wall is re-planned as soon as the wall is seen); traced paths
  pulled straight (``planning.string_pull``).

The wrapper also caches the straight lane runs until the pending lane point or the known
obstacles (their revision) change, and counts as done the lane points a body drove past.
"""

from __future__ import annotations

import math

import numpy as np

from bullet_search.navigation.cell_walks import xy_to_cell
from bullet_search.navigation.zigzag import ZigzagCoverer
from bullet_search.navigation.zigzag_hooks import BugDetour, ConnectedComponents, DetourRules
from bullet_search.strategies.sos.planning import AgentMasks, string_pull
from bullet_search.strategies.sos.region import Region

_EPS = 1e-9
WALL_OVERLAP_CELLS = 2  # a lane r inside a wall, less this: its disk senses the wall's cells
DEFER_DETOUR_LANES: float | None = 2.0  # a detour this many lane spacings longer: defer
REVISIT_DEFERRED = True
RESTART_AFTER_FIT = True
SOS_DETOUR = DetourRules(sides="shorter", keep_while="leg", pull=string_pull)  # module docstring


class AgentObstacles:
    """``ObstacleSource``: the mask the agent set for this step."""

    def __init__(self, shape: tuple[int, int]) -> None:
        self.mask = np.zeros(shape, dtype=bool)
        self.revision = -1

    def __call__(self, known_map: np.ndarray) -> np.ndarray:
        return self.mask


class SensedSides:
    """``OutsidePolicy``: outside the grid, known outside once that side was sensed."""

    def __init__(self, cell_m: float) -> None:
        self.cell_m = cell_m
        self.sides = (False, False, False, False)  # south, north, west, east

    def __call__(self, point_m: np.ndarray, known_map: np.ndarray) -> bool | None:
        row, col = xy_to_cell(point_m, self.cell_m)
        rows, cols = known_map.shape
        if 0 <= row < rows and 0 <= col < cols:
            return None
        south, north, west, east = self.sides
        return (
            (row < 0 and south)
            or (row >= rows and north)
            or (col < 0 and west)
            or (col >= cols and east)
        )


def fit_lanes_to_sides(
    zz: ZigzagCoverer, sides: tuple[bool, bool, bool, bool], shape: tuple[int, int]
) -> bool:
    """Move the pending lanes off the sensed sides of the world: r inside a known wall.

    A lane (or the part of one) that runs closer than r to a side the robot has sensed, or
    beyond it, would sense the world's outside (``outside`` loss, docs/metrics.md); it is
    moved to r inside that side, where its sensing disk just reaches the wall. A lane beyond a
    side by more than 3r/4 of its neighbour's reach is left to be skipped as outside (its
    neighbour already senses to within r/4 of the wall). Returns whether a lane point moved.
    Measured (open, N = 2, seeds 0-4): the ``outside`` bucket 6.6 -> 1.9 points of A(tau).
    """
    half = zz.lane_spacing_m / 2.0
    reach = half - WALL_OVERLAP_CELLS * zz.cell_m  # the disk just over the wall's cells
    rows, cols = shape
    size = (cols * zz.cell_m, rows * zz.cell_m)
    south, north, west, east = sides
    lows = (reach if west else -math.inf, reach if south else -math.inf)
    highs = (size[0] - reach if east else math.inf, size[1] - reach if north else math.inf)
    moved = False
    for k in range(zz.lane_index, len(zz.lanes)):
        lane = zz.lanes[k]
        if len(lane) < 1:
            continue
        across = 1 if len(lane) < 2 or abs(lane[-1, 1] - lane[0, 1]) < _EPS else 0
        along = 1 - across
        c = float(lane[0, across])
        lo, hi = lows[across], highs[across]
        if c > hi + _EPS:
            if c >= hi + 1.25 * half:  # beyond the wall: skipped as outside
                continue
            lane[:, across] = hi
            moved = True
        elif c < lo - _EPS:
            if c <= lo - 1.25 * half:
                continue
            lane[:, across] = lo
            moved = True
        a = np.clip(lane[:, along], lows[along], highs[along])
        if not np.array_equal(a, lane[:, along]):
            lane[:, along] = a
            moved = True
        if moved:  # points pushed onto one another: keep one of each
            start = zz.point_index if k == zz.lane_index else 0
            rest = lane[start:]
            keep = np.ones(len(rest), dtype=bool)
            keep[1:] = np.hypot(*np.diff(rest, axis=0).T) > _EPS
            zz.lanes[k] = np.concatenate([lane[:start], rest[keep]])
    return moved


class SOSCoverer:
    """A zigzag over one region on the agent's masks (module docstring)."""

    def __init__(
        self,
        region: Region,
        lane_spacing_m: float,
        cell_m: float,
        start_xy_m: np.ndarray,
        masks: AgentMasks,
        *,
        clearance_m: float = 0.0,
        bug_max_steps: int = 3_000,
    ) -> None:
        self.obstacles = AgentObstacles(masks.shape)
        self.outside = SensedSides(cell_m)
        self.detours = BugDetour(cell_m, bug_max_steps, SOS_DETOUR)
        self.masks = masks
        self.zigzag = ZigzagCoverer(
            region,
            lane_spacing_m,
            cell_m,
            start_xy_m,
            clearance_m=clearance_m,
            defer_detour_m=None
            if DEFER_DETOUR_LANES is None
            else DEFER_DETOUR_LANES * lane_spacing_m,
            revisit_deferred=REVISIT_DEFERRED,
            obstacles=self.obstacles,
            outside=self.outside,
            reachable=ConnectedComponents(cell_m, masks.labels),
            detours=self.detours,
        )
        self.near = False  # the robot is at the region: the coverer's own paths (else travel)
        self._run_key: tuple[int, int, int] | None = None
        self._run: np.ndarray | None = None
        self._units: dict[int, np.ndarray] = {}  # lane index -> unit vector along the lane

    @property
    def region(self) -> Region:
        region = self.zigzag.region
        assert isinstance(region, Region)
        return region

    @property
    def reach_tol_m(self) -> float:
        return self.zigzag.reach_tol_m

    def use(
        self,
        cells: np.ndarray,
        obstacle_revision: int,
        sides: tuple[bool, bool, bool, bool],
        position_m: np.ndarray | None = None,
    ) -> None:
        """This step's obstacle mask (by revision) and sensed sides.

        When the lanes move off a sensed side before the pattern has begun, it starts again at
        the lane end nearest the robot (``position_m``): the corner was chosen on lanes that ran
        beyond the wall. Measured (open, N = 2, seed 2): a margin strip reaching 6 m past the
        east wall had its start chosen at the west end, 6.5 m away through the robot's own
        lanes, instead of the east end it stood at after the fit.
        """
        self.obstacles.mask = self.masks.clear(cells, obstacle_revision)
        self.obstacles.revision = obstacle_revision
        if sides != self.outside.sides:
            self.outside.sides = sides
            if fit_lanes_to_sides(self.zigzag, sides, cells.shape):
                if position_m is not None and RESTART_AFTER_FIT:
                    self.zigzag.restart_nearest(position_m)
                self._units.clear()  # moved lanes: their directions are computed afresh
                self.invalidate()

    def invalidate(self) -> None:
        """Forget the cached lane run and detour: the next call plans afresh."""
        self._run_key, self._run = None, None
        self.detours.reset()

    def skip_current(self) -> None:
        self.invalidate()
        self.zigzag.skip_current()

    def next_target(self, position_m: np.ndarray, known_map: np.ndarray) -> np.ndarray | None:
        return self.zigzag.next_target(position_m, known_map)

    def next_path(self, position_m: np.ndarray, known_map: np.ndarray) -> np.ndarray | None:
        """The zigzag's next path, with its straight lane runs cached: a run is rebuilt only
        when the pending lane point or the known obstacles change."""
        pos = np.asarray(position_m, dtype=float).reshape(2)
        zz = self.zigzag
        self._advance_along(pos)
        if zz.next_target(pos, known_map) is None:
            return None
        key = (self.obstacles.revision, zz.lane_index, zz.point_index)
        if key == self._run_key:
            return self._run
        path = zz.next_path(pos, known_map)
        is_run = (
            path is not None
            and not zz.detouring
            and key == (self.obstacles.revision, zz.lane_index, zz.point_index)
        )
        self._run_key, self._run = (key, path) if is_run else (None, None)
        return path

    def _advance_along(self, pos: np.ndarray, lateral_m: float = 0.3) -> None:
        """Count as done the lane points the robot has driven past on the lane: it is within
        ``lateral_m`` of the lane line and beyond them along the lane. A body following the
        lane run (bullet: pure pursuit skips passed waypoints) need not come within the reach
        tolerance of each point; without this the pattern would wait for one behind it."""
        zz = self.zigzag
        lane_index = zz.lane_index
        while not zz.done and zz.lane_index == lane_index:
            lane = zz.lanes[zz.lane_index]
            if len(lane) < 2:
                return
            unit = self._units.get(zz.lane_index)
            if unit is None:  # a lane's direction, once per lane (was once per step)
                unit = (lane[-1] - lane[0]) / max(float(np.hypot(*(lane[-1] - lane[0]))), 1e-12)
                self._units[zz.lane_index] = unit
            rel = pos - lane[zz.point_index]
            lateral = abs(rel[0] * unit[1] - rel[1] * unit[0])
            if lateral > lateral_m or float(rel @ unit) < 0.0:
                return
            zz.advance()
