"""Occupancy-grid conventions shared by the navigation modules (SPEC section 5).

A map is a uint8 array ``(rows, cols)`` with ``UNKNOWN = 0``, ``FREE = 1``, ``OCCUPIED = 2``,
indexed ``[row, col]`` with ``row = floor(y / cell_m)`` and ``col = floor(x / cell_m)``; positions
are metres in the world frame (origin lower-left). The grid is the world's extent: a cell
outside it is outside the search area.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

UNKNOWN = 0
FREE = 1
OCCUPIED = 2


def xy_to_cell(xy_m: np.ndarray | tuple[float, float], cell_m: float) -> tuple[int, int]:
    """(row, col) of the cell holding a point; may lie outside the grid."""
    return (int(math.floor(float(xy_m[1]) / cell_m)), int(math.floor(float(xy_m[0]) / cell_m)))


def xy_to_cells(points_m: np.ndarray, cell_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Vectorised ``xy_to_cell``: (rows, cols) int arrays for (k, 2) points."""
    pts = np.asarray(points_m, dtype=float).reshape(-1, 2)
    return (
        np.floor(pts[:, 1] / cell_m).astype(np.int64),
        np.floor(pts[:, 0] / cell_m).astype(np.int64),
    )


def cell_center_m(row: int, col: int, cell_m: float) -> np.ndarray:
    """Centre of a cell in metres, as (x, y)."""
    return np.array([(col + 0.5) * cell_m, (row + 0.5) * cell_m])


def in_grid(shape: tuple[int, ...], row: int, col: int) -> bool:
    """True when (row, col) is a cell of a grid of this shape."""
    return 0 <= row < shape[0] and 0 <= col < shape[1]


def inflate(mask: np.ndarray, radius_cells: int) -> np.ndarray:
    """Dilate a bool mask by a disk of ``radius_cells`` (0 returns a copy)."""
    mask = np.asarray(mask, dtype=bool)
    if radius_cells <= 0:
        return mask.copy()
    yy, xx = np.mgrid[-radius_cells : radius_cells + 1, -radius_cells : radius_cells + 1]
    kernel = ((xx * xx + yy * yy) <= radius_cells * radius_cells).astype(np.uint8)
    return cv2.dilate(mask.astype(np.uint8), kernel).astype(bool)


def window(mask: np.ndarray, row0: int, col0: int, rows: int, cols: int, fill: bool) -> np.ndarray:
    """The ``rows x cols`` window of ``mask`` whose first cell is [row0, col0].

    Cells of the window that fall outside ``mask`` take the value ``fill``.
    """
    out = np.full((rows, cols), fill, dtype=bool)
    r_lo, c_lo = max(row0, 0), max(col0, 0)
    r_hi, c_hi = min(row0 + rows, mask.shape[0]), min(col0 + cols, mask.shape[1])
    if r_lo < r_hi and c_lo < c_hi:
        out[r_lo - row0 : r_hi - row0, c_lo - col0 : c_hi - col0] = mask[r_lo:r_hi, c_lo:c_hi]
    return out
