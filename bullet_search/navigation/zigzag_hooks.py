"""What a ``ZigzagCoverer`` is composed of: what blocks, what is outside, what is reachable and
how to detour (``navigation/zigzag.py``), as protocols with their default implementations.

Strategies pass their own (SOS: ``strategies/sos/coverer.py``, which reuses the masks its
agent keeps); the defaults here recompute from the map on every call.
"""

from __future__ import annotations

from typing import Protocol

import cv2
import numpy as np

from bullet_search.navigation.distance_bug import distance_bug_path
from bullet_search.navigation.follower import path_progress
from bullet_search.navigation.grid import (
    OCCUPIED,
    UNKNOWN,
    inflate,
    polyline_blocked_m,
    xy_to_cell,
)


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
    """Same 8-connected component of non-blocked cells (unknown counts as passable)."""

    def __init__(self, cell_m: float) -> None:
        self.cell_m = float(cell_m)

    def __call__(self, position_m: np.ndarray, point_m: np.ndarray, blocked: np.ndarray) -> bool:
        prow, pcol = xy_to_cell(position_m, self.cell_m)
        trow, tcol = xy_to_cell(point_m, self.cell_m)
        rows, cols = blocked.shape
        if not (0 <= prow < rows and 0 <= pcol < cols) or blocked[prow, pcol]:
            return True  # robot off-grid or in a clearance zone: cannot judge, assume yes
        _, labels = cv2.connectedComponents((~blocked).astype(np.uint8), connectivity=8)
        return bool(labels[prow, pcol] == labels[trow, tcol])


class BugDetour:
    """Distance Bug detours, the remaining legs kept while the whole rest stays clear."""

    def __init__(self, cell_m: float, max_steps: int = 20_000) -> None:
        self.cell_m = float(cell_m)
        self.max_steps = int(max_steps)
        self._path: np.ndarray | None = None
        self._key: tuple[int, int] | None = None
        self._from = 0

    def active_for(self, key: tuple[int, int]) -> bool:
        return self._path is not None and self._key == key

    def reset(self) -> None:
        self._path, self._key, self._from = None, None, 0

    def path(
        self, pos: np.ndarray, target: np.ndarray, blocked: np.ndarray, key: tuple[int, int]
    ) -> np.ndarray | None:
        if self._path is not None and self._key == key:
            self._from = path_progress(self._path, pos, self._from)
            rest = self._path[self._from + 1 :]
            if len(rest) and not polyline_blocked_m(np.vstack([pos, rest]), blocked, self.cell_m):
                return rest
        result = distance_bug_path(pos, target, blocked, self.cell_m, self.max_steps)
        if not result.reached:
            self.reset()
            return None
        self._path, self._key, self._from = result.path_m, key, 0
        return result.path_m[1:] if len(result.path_m) > 1 else result.path_m
