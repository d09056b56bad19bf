"""The grid Distance Bug walks on: blocked-cell lookups, free ranges, and its path helpers.

``BugGrid`` answers the two questions ``navigation/distance_bug.py``'s tracer asks thousands
of times per plan -- is this cell blocked, how far is the line towards the goal free (the
free range F of section III-B's leave test) -- in cell units (x = col, y = row,
continuous). ``goal_enclosed`` tells, without a trace, that no free cell comes within the
goal tolerance; ``simplify_path`` and ``path_length_m`` tidy and measure the finished path.
"""

from __future__ import annotations

import math

import numpy as np

from bullet_search.navigation.cell_walks import (
    LONG_WALK_PIECES,
    cells_blocked,
    first_blocked_t,
)

_EPS = 1e-9


class BugGrid:
    """Blocked-cell lookups and ray marching, in cell units (x = col, y = row, continuous).

    Single-cell lookups read a bytes copy of the mask (one byte per cell, row-major): the
    boundary tracer makes thousands per run, and indexing bytes costs a fraction of a numpy
    scalar index (measured ~ 40 ns against ~ 150 ns with ``bool()``).
    """

    def __init__(self, blocked: np.ndarray, outside_blocked: bool) -> None:
        self.blocked = np.asarray(blocked, dtype=bool)
        self.rows, self.cols = self.blocked.shape
        self.outside_blocked = outside_blocked
        self._bytes = np.ascontiguousarray(self.blocked).tobytes()

    def cell_blocked(self, row: int, col: int) -> bool:
        if 0 <= row < self.rows and 0 <= col < self.cols:
            return self._bytes[row * self.cols + col] != 0
        return self.outside_blocked

    def points_blocked(self, pts: np.ndarray) -> np.ndarray:
        rows = np.floor(pts[:, 1]).astype(np.int64)
        cols = np.floor(pts[:, 0]).astype(np.int64)
        return cells_blocked(rows, cols, self.blocked, self.outside_blocked)

    def free_range(self, p: np.ndarray, g: np.ndarray, max_len: float) -> float:
        """Distance one can move from p straight towards g before a blocked cell (<= max_len).

        Exact grid traversal; stops a hair short of the blocked cell's edge.
        """
        return self.free_range_xy(float(p[0]), float(p[1]), float(g[0]), float(g[1]), max_len)

    def free_range_xy(
        self,
        px: float,
        py: float,
        gx: float,
        gy: float,
        max_len: float,
        enough: float = math.inf,
    ) -> float:
        """``free_range`` on Python floats (the same operations, walked by ``first_blocked_t``).

        ``enough``: ``math.inf`` instead of the range once the line is known clear for at least
        ``enough`` - 1e-6 (the walk stops there: callers that compare the range with a
        threshold below that need not trace the rest of a long line)."""
        dx, dy = gx - px, gy - py
        dist = float(np.hypot(dx, dy))
        length = min(max_len, dist)
        if length <= _EPS:
            return 0.0
        scale = length / dist
        t = first_blocked_t(
            px,
            py,
            px + dx * scale,
            py + dy * scale,
            self.blocked,
            self.outside_blocked,
            enough,
            LONG_WALK_PIECES,
        )
        if t is None:
            return length
        return math.inf if t == math.inf else max(0.0, t - 1e-6)


def cell_centre(cell: tuple[int, int]) -> np.ndarray:
    return np.array([cell[1] + 0.5, cell[0] + 0.5])


def cell_of(p: np.ndarray) -> tuple[int, int]:
    return (math.floor(p[1]), math.floor(p[0]))


def simplify_path(path: np.ndarray) -> np.ndarray:
    """Drop repeated points and interior points of straight runs.

    Walked on Python floats (the same differences and products as on numpy scalars; a tenth
    of the cost per point, and a trace has hundreds)."""
    if len(path) <= 2:
        return path
    pts = path.tolist()
    keep = [pts[0]]
    for p in pts[1:]:
        last = keep[-1]
        if math.hypot(p[0] - last[0], p[1] - last[1]) > _EPS:
            keep.append(p)
    if len(keep) <= 2:
        return np.array(keep)
    out = [keep[0]]
    for i in range(1, len(keep) - 1):
        a, b, c = out[-1], keep[i], keep[i + 1]
        ab0, ab1, bc0, bc1 = b[0] - a[0], b[1] - a[1], c[0] - b[0], c[1] - b[1]
        cross = ab0 * bc1 - ab1 * bc0
        if abs(cross) > 1e-9 or ab0 * bc0 + ab1 * bc1 < 0:
            out.append(b)
    out.append(keep[-1])
    return np.array(out)


def path_length_m(path_m: np.ndarray) -> float:
    """Total length of a polyline."""
    path_m = np.asarray(path_m, dtype=float).reshape(-1, 2)
    if len(path_m) < 2:
        return 0.0
    return float(np.hypot(*np.diff(path_m, axis=0).T).sum())


def goal_enclosed(grid: BugGrid, goal: np.ndarray, tol: float) -> bool:
    """Whether every cell that comes within ``tol`` of the goal (cell units) is blocked.

    The tracer stands only in free cells (or on their edges), so then it can never come
    within the goal tolerance: the goal is unreachable, known without a trace. A failed plan
    to such a goal traced both sides of every obstacle in the way first, measured costly
    (benchmarks/results-timings.md).
    """
    gx, gy = float(goal[0]), float(goal[1])
    for row in range(math.floor(gy - tol) - 1, math.floor(gy + tol) + 2):
        dy = max(row - gy, 0.0, gy - (row + 1))
        for col in range(math.floor(gx - tol) - 1, math.floor(gx + tol) + 2):
            dx = max(col - gx, 0.0, gx - (col + 1))
            if math.hypot(dx, dy) <= tol + _EPS and not grid.cell_blocked(row, col):
                return False
    return True
