"""Each robot's map pooled to crop pixels, kept up to date incrementally (the ``map`` channel).

The crop pixels form a fixed grid of ``scale`` x ``scale`` cell blocks aligned with the world's
origin; a pixel holds the "worst" state of its cells (occupied > unknown > free; cells beyond
the world are occupied). Pooling the whole map each step would cost more than a grid step of
the simulation, so a robot's pooled map is rebuilt whole only at reset and when a meeting
replaced its map, and otherwise only over the blocks within sensing reach of its pose — the
only cells one step's sensing can change (``reach_cells`` = r + a rasterisation margin).
``tests/env`` checks the incremental map against a full rebuild at every step, both backends.
"""

from __future__ import annotations

import cv2
import numpy as np

from bullet_search.maps.cells import OCCUPIED

WORST = OCCUPIED ^ 1  # the pooled "badness" of an occupied cell (see ``to_badness``)


def to_badness(cells: np.ndarray) -> np.ndarray:
    """Cell states to their order free 0 < unknown 1 < occupied 3 (XOR 1, its own inverse)."""
    return cells ^ 1


def block_max(window: np.ndarray, scale: int) -> np.ndarray:
    """Maximum over each ``scale`` x ``scale`` block of a uint8 window (sides multiples of it).

    A dilation with the block as kernel, anchored at its corner, sampled every ``scale``
    cells: several times faster than a numpy reduction over two strided axes.
    """
    if scale == 1:
        return window
    grown = cv2.dilate(window, _kernel(scale), anchor=(0, 0), borderType=cv2.BORDER_REPLICATE)
    return grown[::scale, ::scale]


def _kernel(scale: int) -> np.ndarray:
    return np.ones((scale, scale), dtype=np.uint8)


def window(cells: np.ndarray, r0: int, c0: int, h: int, w: int, fill: int) -> np.ndarray:
    """cells[r0:r0+h, c0:c0+w] with the part outside the grid set to ``fill``."""
    out = np.full((h, w), fill, dtype=cells.dtype)
    paste(out, cells, r0, c0)
    return out


def paste(out: np.ndarray, cells: np.ndarray, r0: int, c0: int) -> None:
    """Copy into ``out`` the part of the grid it covers when its corner is cell (r0, c0)."""
    rows, cols = cells.shape
    h, w = out.shape
    a0, a1 = max(r0, 0), min(r0 + h, rows)
    b0, b1 = max(c0, 0), min(c0 + w, cols)
    if a0 < a1 and b0 < b1:
        out[a0 - r0 : a1 - r0, b0 - c0 : b1 - c0] = cells[a0:a1, b0:b1]


class PooledMap:
    """One robot's occupancy map pooled to ``scale``-cell pixels (as badness, ``to_badness``).

    The pooled map sits inside a border of ``pad_px`` occupied pixels, so a crop of up to
    2 ``pad_px`` pixels is one slice.
    """

    def __init__(
        self, shape: tuple[int, int], scale: int, reach_cells: int, pad_px: int = 64
    ) -> None:
        self.scale = scale
        self.reach = reach_cells
        self.pad = pad_px
        rows, cols = shape
        self.blocks = (-(-rows // scale), -(-cols // scale))
        h, w = self.blocks
        self.padded = np.full((h + 2 * pad_px, w + 2 * pad_px), WORST, dtype=np.uint8)
        self.pooled = self.padded[pad_px : pad_px + h, pad_px : pad_px + w]

    def rebuild(self, cells: np.ndarray) -> None:
        """Pool the whole map."""
        s = self.scale
        h, w = self.blocks
        self.pooled[:] = block_max(to_badness(window(cells, 0, 0, h * s, w * s, OCCUPIED)), s)

    def refresh_near(self, cells: np.ndarray, row: int, col: int) -> None:
        """Re-pool the blocks within ``reach_cells`` of cell (row, col)."""
        s = self.scale
        h, w = self.blocks
        b0, b1 = max((row - self.reach) // s, 0), min((row + self.reach) // s + 1, h)
        d0, d1 = max((col - self.reach) // s, 0), min((col + self.reach) // s + 1, w)
        r0, r1, c0, c1 = b0 * s, b1 * s, d0 * s, d1 * s
        rows, cols = cells.shape
        if r1 <= rows and c1 <= cols:  # inside the grid: no padded copy needed
            part = to_badness(cells[r0:r1, c0:c1])
        else:
            part = to_badness(window(cells, r0, c0, r1 - r0, c1 - c0, OCCUPIED))
        self.pooled[b0:b1, d0:d1] = block_max(part, s)

    def crop(self, row: int, col: int, size_px: int) -> np.ndarray:
        """The (size_px, size_px) pixels centred on the block of cell (row, col), as states."""
        if size_px > 2 * self.pad:
            half = size_px // 2
            s = self.scale
            out = window(self.pooled, row // s - half, col // s - half, size_px, size_px, WORST)
            out ^= 1
            return out
        r0 = row // self.scale - size_px // 2 + self.pad
        c0 = col // self.scale - size_px // 2 + self.pad
        return np.bitwise_xor(self.padded[r0 : r0 + size_px, c0 : c0 + size_px], 1)


def covered_crop(
    first_by: np.ndarray, robot_id: int, row: int, col: int, size_px: int, scale: int
) -> np.ndarray:
    """1 where a cell of the pixel is credited to ``robot_id`` (same pixel grid as the map)."""
    half = size_px // 2
    r0, c0 = (row // scale - half) * scale, (col // scale - half) * scale
    n = size_px * scale
    mine = (window(first_by, r0, c0, n, n, -1) == robot_id).view(np.uint8)
    return block_max(mine, scale)


def refresh_near_many(
    maps: list[PooledMap], cells: list[np.ndarray], where: list[tuple[int, int]]
) -> None:
    """``maps[k].refresh_near(cells[k], *where[k])`` for all k, pooled in one batch.

    The parts are stacked into one buffer so the conversion and the dilation run once for the
    whole team (the per-call overhead, not the pixels, is what a small part costs).
    """
    if not maps:
        return
    if len(maps) == 1:
        maps[0].refresh_near(cells[0], *where[0])
        return
    s, reach = maps[0].scale, maps[0].reach
    side = (2 * (-(-reach // s)) + 2) * s  # enough blocks for any cell's reach
    stack = np.full((len(maps) * side, side), OCCUPIED, dtype=np.uint8)
    spans = []
    for k, (pooled, grid, (row, col)) in enumerate(zip(maps, cells, where, strict=True)):
        h, w = pooled.blocks
        b0, b1 = max((row - reach) // s, 0), min((row + reach) // s + 1, h)
        d0, d1 = max((col - reach) // s, 0), min((col + reach) // s + 1, w)
        rows, cols = grid.shape
        r0, c0 = b0 * s, d0 * s
        r1, c1 = min(b1 * s, rows), min(d1 * s, cols)
        stack[k * side : k * side + r1 - r0, : c1 - c0] = grid[r0:r1, c0:c1]
        spans.append((b0, b1, d0, d1))
    pooled_all = block_max(to_badness(stack), s)
    per = side // s
    for k, (pooled, (b0, b1, d0, d1)) in enumerate(zip(maps, spans, strict=True)):
        pooled.pooled[b0:b1, d0:d1] = pooled_all[k * per : k * per + b1 - b0, : d1 - d0]
