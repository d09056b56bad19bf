"""A robot's own occupancy map on the world grid (docs/metrics.md).

Each robot keeps one; maps are fused only at meetings. Cells are UNKNOWN, FREE or OCCUPIED
(``bullet_search.maps.cells``). Once a cell is known occupied it stays occupied: a later
free reading (a rasterisation edge) never clears an obstacle.
"""

from __future__ import annotations

import numpy as np

from bullet_search.maps.cells import FREE, OCCUPIED, UNKNOWN
from bullet_search.world.footprint import Footprint


class OccupancyMap:
    """A uint8 grid (rows, cols) plus a revision counter bumped whenever an obstacle appears."""

    def __init__(self, shape: tuple[int, int], cell_m: float) -> None:
        self.cells = np.full(shape, UNKNOWN, dtype=np.uint8)
        self.cell_m = cell_m
        self.obstacle_revision = 0
        self.revision = 0

    @property
    def shape(self) -> tuple[int, int]:
        rows, cols = self.cells.shape
        return rows, cols

    def integrate(self, footprint: Footprint) -> int:
        """Add one sensed footprint; return how many cells became known."""
        window = self.cells[footprint.slices]
        unknown = window == UNKNOWN
        new_free = footprint.free & unknown
        new_occ = footprint.occupied & (window != OCCUPIED)
        window[new_free] = FREE
        n_occ = int(np.count_nonzero(new_occ))
        if n_occ:
            window[new_occ] = OCCUPIED
            self.obstacle_revision += 1
        gained = int(np.count_nonzero(new_free)) + n_occ
        if gained:
            self.revision += 1
        return gained

    def replace(self, cells: np.ndarray) -> None:
        """Take a fused map (meetings); bumps both revisions."""
        self.cells = cells.astype(np.uint8, copy=True)
        self.revision += 1
        self.obstacle_revision += 1

    def known(self) -> np.ndarray:
        """The explored set C: every cell whose state is known."""
        return self.cells != UNKNOWN

    def cell_of(self, xy_m: np.ndarray) -> tuple[int, int]:
        """(row, col) of a point, clipped to the grid."""
        rows, cols = self.shape
        col = int(np.clip(np.floor(xy_m[0] / self.cell_m), 0, cols - 1))
        row = int(np.clip(np.floor(xy_m[1] / self.cell_m), 0, rows - 1))
        return row, col
