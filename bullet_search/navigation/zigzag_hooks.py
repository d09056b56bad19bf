"""What a ``ZigzagCoverer`` is composed of: what blocks, what is outside, what is reachable and
how to detour (``navigation/zigzag.py``), as protocols with their default implementations.

Strategies pass their own (SOS: ``strategies/sos/coverer.py``, which reuses the masks its
agent keeps); the defaults here recompute from the map on every call. The one detour planner,
``BugDetour``, serves both: what differs between them is declared in ``DetourRules``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal, Protocol

import cv2
import numpy as np

from bullet_search.navigation.cell_walks import (
    OCCUPIED,
    UNKNOWN,
    inflate,
    polyline_blocked_m,
    segment_blocked_m,
    xy_to_cell,
)
from bullet_search.navigation.distance_bug import Side, distance_bug_path
from bullet_search.navigation.follower import path_progress


class ObstacleSource(Protocol):
    """The mask of cells a robot may not enter, from its map."""

    def __call__(self, known_map: np.ndarray) -> np.ndarray: ...


class OutsidePolicy(Protocol):
    """None for a point in the grid; else whether it is known to be outside the world."""

    def __call__(self, point_m: np.ndarray, known_map: np.ndarray) -> bool | None: ...


class Reachability(Protocol):
    """Whether ``point_m`` can be reached from ``position_m`` around ``blocked`` cells."""

    def __call__(
        self, position_m: np.ndarray, point_m: np.ndarray, blocked: np.ndarray
    ) -> bool: ...


class DetourPlanner(Protocol):
    """Waypoints round obstacles to a lane point; keeps its own cache per target ``key``."""

    def path(
        self, pos: np.ndarray, target: np.ndarray, blocked: np.ndarray, key: tuple[int, int]
    ) -> np.ndarray | None: ...

    def active_for(self, key: tuple[int, int]) -> bool: ...

    def reset(self) -> None: ...


class InflatedObstacles:
    """OCCUPIED cells grown by ``clearance_cells`` (recomputed on every call)."""

    def __init__(self, clearance_cells: int) -> None:
        self.clearance_cells = int(clearance_cells)

    def __call__(self, known_map: np.ndarray) -> np.ndarray:
        return inflate(known_map == OCCUPIED, self.clearance_cells)


class EdgeCellKnown:
    """Outside the grid: known outside when the grid's edge cell next to the point is known."""

    def __init__(self, cell_m: float) -> None:
        self.cell_m = float(cell_m)

    def __call__(self, point_m: np.ndarray, known_map: np.ndarray) -> bool | None:
        row, col = xy_to_cell(point_m, self.cell_m)
        rows, cols = known_map.shape
        if 0 <= row < rows and 0 <= col < cols:
            return None
        edge = known_map[min(max(row, 0), rows - 1), min(max(col, 0), cols - 1)]
        return bool(edge != UNKNOWN)


class ConnectedComponents:
    """Same 8-connected component of non-blocked cells (unknown counts as passable).

    The components are labelled from ``blocked`` on every call, or taken from ``labels`` when
    the caller keeps them already (SOS: ``AgentMasks.labels``, by obstacle revision).
    """

    def __init__(self, cell_m: float, labels: Callable[[], np.ndarray] | None = None) -> None:
        self.cell_m = float(cell_m)
        self.labels = labels

    def __call__(self, position_m: np.ndarray, point_m: np.ndarray, blocked: np.ndarray) -> bool:
        prow, pcol = xy_to_cell(position_m, self.cell_m)
        trow, tcol = xy_to_cell(point_m, self.cell_m)
        rows, cols = blocked.shape
        if not (0 <= prow < rows and 0 <= pcol < cols) or blocked[prow, pcol]:
            return True  # robot off-grid or in a clearance zone: cannot judge, assume yes
        if self.labels is not None:
            labels = self.labels()
        else:
            _, labels = cv2.connectedComponents((~blocked).astype(np.uint8), connectivity=8)
        return bool(labels[prow, pcol] == labels[trow, tcol])


PathPull = Callable[[np.ndarray, np.ndarray, np.ndarray, float], np.ndarray]
"""Shortens a traced detour: (start_m, rest_m, blocked, cell_m) -> the rest, pulled straight."""


@dataclass(frozen=True)
class DetourRules:
    """How ``BugDetour`` plans a detour and how long it keeps one, declared by its caller.

    ``sides``: ``"auto"`` -- one Distance Bug trace, the side its lookahead picks (the default);
    ``"shorter"`` -- for a new target both sides are traced and the shorter path wins, and
    re-plans for the same target keep that side, so a re-plan after newly sensed cells does
    not turn the robot round (SOS). ``keep_while``: the cached rest is handed back while all of
    it is clear (``"path"``), or while the leg from the robot to its next waypoint is
    (``"leg"``: later legs are checked when they become the current one, obstacles being sensed
    on the way; a leg planned across then-unknown cells of a thin wall is re-planned as soon as
    the wall is seen). ``pull``: shortens a traced path of more than two points (boundary
    tracing moves cell by cell; SOS: ``strategies/sos/planning.py: string_pull``); None keeps it.
    """

    sides: Literal["auto", "shorter"] = "auto"
    keep_while: Literal["path", "leg"] = "path"
    pull: PathPull | None = None


class BugDetour:
    """``DetourPlanner``: Distance Bug detours, cached per target and kept by ``rules``."""

    def __init__(
        self, cell_m: float, max_steps: int = 20_000, rules: DetourRules = DetourRules()
    ) -> None:
        self.cell_m = float(cell_m)
        self.max_steps = int(max_steps)
        self.rules = rules
        self._path: np.ndarray | None = None
        self._key: tuple[int, int] | None = None
        self._from = 0
        self._side: tuple[tuple[int, int], Side] | None = None  # ``"shorter"``: the kept side
        self.replans = 0  # cached detours re-planned because they were no longer clear

    def active_for(self, key: tuple[int, int]) -> bool:
        return self._path is not None and self._key == key

    def reset(self) -> None:
        self._path, self._key, self._from = None, None, 0

    def remaining_m(self, pos: np.ndarray) -> float:
        """Length of the cached detour from ``pos`` to its end (inf without one)."""
        if self._path is None:
            return math.inf
        rest = self._path[path_progress(self._path, pos, self._from) + 1 :]
        if len(rest) == 0:
            return 0.0
        legs = np.diff(rest, axis=0)
        return math.dist(pos, rest[0]) + float(np.hypot(legs[:, 0], legs[:, 1]).sum())

    def _clear(self, pos: np.ndarray, rest: np.ndarray, blocked: np.ndarray) -> bool:
        if self.rules.keep_while == "leg":
            return not segment_blocked_m(pos, rest[0], blocked, self.cell_m)
        return not polyline_blocked_m(np.vstack([pos, rest]), blocked, self.cell_m)

    def _sides_for(self, key: tuple[int, int]) -> tuple[Side, ...]:
        if self.rules.sides == "auto":
            return ("auto",)
        if self._side and self._side[0] == key:
            return (self._side[1],)
        return ("left", "right")

    def path(
        self, pos: np.ndarray, target: np.ndarray, blocked: np.ndarray, key: tuple[int, int]
    ) -> np.ndarray | None:
        if self._path is not None and self._key == key:
            self._from = path_progress(self._path, pos, self._from)
            rest = self._path[self._from + 1 :]
            if len(rest) and self._clear(pos, rest, blocked):
                return rest
            self.replans += 1
        best: tuple[float, Side, np.ndarray] | None = None
        for side in self._sides_for(key):
            result = distance_bug_path(pos, target, blocked, self.cell_m, self.max_steps, side=side)
            if result.reached and (best is None or result.length_m < best[0]):
                best = (result.length_m, side, result.path_m)
        if best is None:
            self.reset()
            return None
        self._side = (key, best[1])
        path = best[2]
        if self.rules.pull is not None and len(path) > 2:
            path = np.vstack([path[:1], self.rules.pull(path[0], path[1:], blocked, self.cell_m)])
        self._path, self._key, self._from = path, key, 0
        return path[1:] if len(path) > 1 else path
