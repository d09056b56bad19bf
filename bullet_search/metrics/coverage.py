"""Ground-truth coverage kept by the simulator, not by the robots (SPEC section 5).

Only cells that are truly free count: ``sensed_i`` is the number of distinct free cells robot i
sensed itself, ``coverage_i`` the number of free cells robot i sensed first of the team. When
several robots sense a new cell in the same step, the lowest id is credited (deterministic).
"""

from __future__ import annotations

import numpy as np

from bullet_search.world.footprint import Footprint


class CoverageTracker:
    """Per-robot sensed sets and first-sensed credit on the world grid."""

    def __init__(self, truth_free: np.ndarray, n_robots: int) -> None:
        self.truth_free = truth_free
        self.first_by = np.full(truth_free.shape, -1, dtype=np.int16)
        self.sensed = np.zeros((n_robots, *truth_free.shape), dtype=bool)
        self.coverage_cells = np.zeros(n_robots, dtype=np.int64)
        self.sensed_cells = np.zeros(n_robots, dtype=np.int64)

    def update(self, footprints: list[Footprint]) -> np.ndarray:
        """Add one step's footprints; return each robot's newly first-sensed cell count."""
        gained = np.zeros(len(footprints), dtype=np.int64)
        for i, fp in enumerate(footprints):
            sl = fp.slices
            seen = fp.free & self.truth_free[sl]
            mine = self.sensed[i][sl]
            new_mine = seen & ~mine
            mine[new_mine] = True
            self.sensed_cells[i] += int(np.count_nonzero(new_mine))
            first = self.first_by[sl]
            new_first = new_mine & (first < 0)
            first[new_first] = i
            gained[i] = int(np.count_nonzero(new_first))
        self.coverage_cells += gained
        return gained

    @property
    def union_cells(self) -> int:
        """Cells sensed by anyone: every such cell is credited to exactly one robot."""
        return int(self.coverage_cells.sum())
