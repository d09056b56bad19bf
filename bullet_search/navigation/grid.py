"""Grid helpers for the zigzag and Distance Bug modules (SPEC section 5).

A map is a uint8 array ``(rows, cols)`` with ``UNKNOWN = 0``, ``FREE = 1``, ``OCCUPIED = 2``
(``bullet_search.maps.cells``, re-exported here), indexed ``[row, col]`` with
``row = floor(y / cell_m)`` and ``col = floor(x / cell_m)``; positions are metres in the world
frame (origin lower-left). The grid is the world's extent: a cell outside it is outside the
search area.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from bullet_search.maps.cells import FREE, OCCUPIED, UNKNOWN

__all__ = [
    "FREE",
    "OCCUPIED",
    "UNKNOWN",
    "inflate",
    "xy_to_cell",
    "xy_to_cells",
]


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


def inflate(mask: np.ndarray, radius_cells: int) -> np.ndarray:
    """Dilate a bool mask by a disk of ``radius_cells`` (0 returns a copy)."""
    mask = np.asarray(mask, dtype=bool)
    if radius_cells <= 0:
        return mask.copy()
    yy, xx = np.mgrid[-radius_cells : radius_cells + 1, -radius_cells : radius_cells + 1]
    kernel = ((xx * xx + yy * yy) <= radius_cells * radius_cells).astype(np.uint8)
    return cv2.dilate(mask.astype(np.uint8), kernel).astype(bool)
