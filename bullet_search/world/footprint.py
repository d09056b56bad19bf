"""What one robot sensed in one step: a window of the world grid (free and occupied cells).

Backends produce footprints, maps and the coverage tracker consume them; the type lives here,
below all of them (docs/design.md, "Layers").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Footprint:
    """What one robot sensed in one step, as a window of the world grid.

    ``free`` and ``occupied`` are boolean arrays of the same shape (h, w); the window's
    top-left cell is ``[row0, col0]`` of the world grid. A cell is in at most one of them.
    """

    row0: int
    col0: int
    free: np.ndarray
    occupied: np.ndarray

    @property
    def slices(self) -> tuple[slice, slice]:
        h, w = self.free.shape
        return (slice(self.row0, self.row0 + h), slice(self.col0, self.col0 + w))
