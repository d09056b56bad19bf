"""A robot's own occupancy map on the world grid (docs/metrics.md).

Each robot keeps one; maps are fused only at meetings. Cells are UNKNOWN, FREE or OCCUPIED
(``bullet_search.maps.cells``). Once a cell is known occupied it stays occupied: a later
free reading (a rasterisation edge) never clears an obstacle.
"""

from __future__ import annotations

import numpy as np

from bullet_search.maps.cells import FREE, OCCUPIED, UNKNOWN
from bullet_search.world.footprint import Footprint

assert UNKNOWN < FREE < OCCUPIED  # integrate() raises cells with np.maximum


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
        """Add one sensed footprint; return how many cells became known.

        With UNKNOWN < FREE < OCCUPIED a reading raises a cell to its code and never lowers
        it (occupied stays occupied): the window becomes ``max(window, code)``, and the cells
        that change are those the reading raises (three numpy calls when nothing is new).
        """
        window = self.cells[footprint.slices]
        code = footprint.free.view(np.uint8) * np.uint8(FREE)
        np.copyto(code, np.uint8(OCCUPIED), where=footprint.occupied)
        raised = code > window
        gained = int(np.count_nonzero(raised))
        if not gained:
            return 0
        if np.any(raised & footprint.occupied):
            self.obstacle_revision += 1
        np.maximum(window, code, out=window)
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
