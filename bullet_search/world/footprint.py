"""What one robot sensed in one step: a window of the world grid (free and occupied cells).

Backends produce footprints, maps and the coverage tracker consume them; the type lives here,
below all of them (docs/design.md, "Layers").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Footprint:
    """What one robot sensed in one step, as a window of the world grid.

    ``free`` and ``occupied`` are boolean arrays of the same shape (h, w); the window's
    top-left cell is ``[row0, col0]`` of the world grid. A cell is in at most one of them.
    ``sensed_mask`` (optional) is ``free | occupied`` when the backend has it at hand (the grid's
    disk): ``sensed`` then hands it out instead of computing it again.
    """

    row0: int
    col0: int
    free: np.ndarray
    occupied: np.ndarray
    sensed_mask: np.ndarray | None = field(default=None, compare=False, repr=False)

    @property
    def sensed(self) -> np.ndarray:
        """Bool (h, w): every cell sensed, free or occupied (do not write to it)."""
        if self.sensed_mask is not None:
            return self.sensed_mask
        return self.free | self.occupied

    @property
    def slices(self) -> tuple[slice, slice]:
        h, w = self.free.shape
        return (slice(self.row0, self.row0 + h), slice(self.col0, self.col0 + w))
