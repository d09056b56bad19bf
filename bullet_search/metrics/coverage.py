"""Ground-truth coverage kept by the simulator, not by the robots (docs/metrics.md).

A cell is *sensed* by a robot when it lies in one of its footprints (sensed free or occupied).
Two readings of what a robot contributed: ``coverage_i`` counts the truly free cells robot i
sensed first of the team, ``explored_i`` every world cell, free or occupied, robot i sensed
first (the area that A(τ) bounds). ``sensed_i`` is the number of distinct truly free cells
robot i sensed itself. When several robots sense a new cell in the same step, the lowest id is
credited (deterministic).
"""

from __future__ import annotations

import numpy as np

from bullet_search.world.footprint import Footprint


class CoverageTracker:
    """Per-robot sensed sets and first-sensed credit on the world grid."""

    def __init__(self, truth_free: np.ndarray, n_robots: int) -> None:
        self.truth_free = truth_free
        self.first_any = np.full(truth_free.shape, -1, dtype=np.int16)
        self.sensed_any = np.zeros((n_robots, *truth_free.shape), dtype=bool)
        self.coverage_cells = np.zeros(n_robots, dtype=np.int64)
        self.explored_cells = np.zeros(n_robots, dtype=np.int64)
        self.sensed_cells = np.zeros(n_robots, dtype=np.int64)
        self.last_split = np.zeros((n_robots, 3), dtype=np.int64)
        """The last update's new-to-self cells per robot: covered, obstacle, others."""

    @property
    def first_by(self) -> np.ndarray:
        """(rows, cols) int16: the robot credited with each free cell, -1 none (or occupied)."""
        return np.where(self.truth_free, self.first_any, np.int16(-1)).astype(np.int16)

    def update(self, footprints: list[Footprint]) -> np.ndarray:
        """Add one step's footprints; return each robot's newly first-sensed free cell count."""
        gained = np.zeros(len(footprints), dtype=np.int64)
        for i, fp in enumerate(footprints):
            sl = fp.slices
            free_truth = self.truth_free[sl]
            mine = self.sensed_any[i][sl]
            new = (fp.free | fp.occupied) & ~mine
            mine[new] = True
            first = self.first_any[sl]
            new_first = new & (first < 0)
            first[new_first] = i
            n_new = int(np.count_nonzero(new))
            explored = int(np.count_nonzero(new_first))
            covered = int(np.count_nonzero(new_first & free_truth))
            self.sensed_cells[i] += int(np.count_nonzero(new & free_truth))
            self.explored_cells[i] += explored
            self.last_split[i] = (covered, explored - covered, n_new - explored)
            gained[i] = covered
        self.coverage_cells += gained
        return gained

    @property
    def union_cells(self) -> int:
        """Free cells sensed by anyone: every such cell is credited to exactly one robot."""
        return int(self.coverage_cells.sum())
