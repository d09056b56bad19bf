"""Keeping a path: drop the waypoints a robot has reached, find how far along it a robot is."""

from __future__ import annotations

import numpy as np

_EPS = 1e-9


class PathFollower:
    """Holds a robot's current path and trims it as the robot advances."""

    def __init__(self, tolerance_m: float) -> None:
        self.tolerance_m = tolerance_m
        self.path_m = np.zeros((0, 2))

    def set(self, path_m: np.ndarray) -> None:
        self.path_m = np.asarray(path_m, dtype=float).reshape(-1, 2)

    def clear(self) -> None:
        self.path_m = np.zeros((0, 2))

    @property
    def done(self) -> bool:
        return len(self.path_m) == 0

    def advance(self, xy_m: np.ndarray) -> np.ndarray:
        """Drop reached waypoints (and any before the last reached one); return what is left."""
        if len(self.path_m):
            d = np.hypot(self.path_m[:, 0] - xy_m[0], self.path_m[:, 1] - xy_m[1])
            reached = np.flatnonzero(d <= self.tolerance_m)
            if len(reached):
                self.path_m = self.path_m[reached[-1] + 1 :]
        return self.path_m


def path_progress(path: np.ndarray, pos: np.ndarray, start: int) -> int:
    """Index of the segment of ``path`` nearest to ``pos``, searching forward from ``start``."""
    a, b = path[start:-1], path[start + 1 :]
    if len(a) == 0:
        return start
    ab = b - a
    denom = np.maximum((ab * ab).sum(axis=1), _EPS)
    t = np.clip(((pos - a) * ab).sum(axis=1) / denom, 0.0, 1.0)
    d = np.hypot(*(a + t[:, None] * ab - pos).T)
    return start + int(np.argmin(d))
