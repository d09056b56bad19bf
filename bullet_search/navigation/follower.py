"""Keeping a path: drop the waypoints a robot has reached."""

from __future__ import annotations

import numpy as np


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
