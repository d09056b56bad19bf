"""A lidar scan -> a sensed ``Footprint`` on the world grid (SPEC section 5), no physics engine.

Rule (the metric): a cell is **free** when its centre lies inside the polygon of beam end points
(hit point, or full range when a beam hits nothing), the same centre rule as the grid backend's
disk; a cell is **occupied** when a beam's hit point lies in it, and then it is not free.

The polygon is filled with ``cv2.fillPoly`` (8 bits of sub-pixel ``shift``) at 3x the grid's
resolution and sampled at the cell centres. OpenCV also fills the pixels its edges pass through,
which at 1x adds about one cell per row (+5% for a full disk); at 3x that excess is a third of
a cell, and pulling every end point half a fine pixel (1/6 cell) towards the sensor cancels most
of the rest: the count matches the exact centre rule within about 1% (tested).
Hit points are pushed 1 mm further along their beam before they are binned, so a hit on an
obstacle face that lies on a cell boundary lands in the obstacle's cell, not the free one.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from bullet_search.backends.base import Footprint

SUPERSAMPLE = 3
"""Fine pixels per cell side (odd, so one fine pixel is centred on each cell's centre)."""
SHIFT_BITS = 8
HIT_NUDGE_M = 1e-3
"""How far a hit point is pushed into the obstacle along its beam before it is binned."""
_PULL_CELLS = 0.5 / SUPERSAMPLE


def footprint_window(
    center_xy_m: tuple[float, float], reach_m: float, cell_m: float, grid_shape: tuple[int, int]
) -> tuple[int, int, int, int]:
    """(row0, row1, col0, col1): the cells within ``reach_m`` of the centre, clipped to the grid.

    The window may be empty (row1 <= row0 or col1 <= col0) when the centre is off the grid.
    """
    rows, cols = grid_shape
    cx, cy = center_xy_m
    row0 = max(0, math.floor((cy - reach_m) / cell_m))
    row1 = min(rows, math.floor((cy + reach_m) / cell_m) + 1)
    col0 = max(0, math.floor((cx - reach_m) / cell_m))
    col1 = min(cols, math.floor((cx + reach_m) / cell_m) + 1)
    return row0, max(row0, row1), col0, max(col0, col1)


def polygon_mask(
    polygon_m: np.ndarray, cell_m: float, row0: int, col0: int, shape: tuple[int, int]
) -> np.ndarray:
    """Bool window mask of cells whose centre is inside ``polygon_m`` ((k, 2), metres).

    Fills at ``SUPERSAMPLE`` x resolution and keeps the fine pixel at each cell's centre.
    """
    h, w = shape
    if h == 0 or w == 0 or len(polygon_m) < 3:
        return np.zeros((h, w), dtype=bool)
    s = SUPERSAMPLE
    fine = np.zeros((h * s, w * s), dtype=np.uint8)
    # OpenCV puts pixel j's centre at coordinate j; fine pixel j covers [j, j + 1) / s cells.
    uv = (np.asarray(polygon_m, dtype=float) / cell_m - (col0, row0)) * s - 0.5
    fixed = np.round(uv * (1 << SHIFT_BITS)).astype(np.int32)
    cv2.fillPoly(fine, [fixed], 1, lineType=cv2.LINE_8, shift=SHIFT_BITS)
    return fine[s // 2 :: s, s // 2 :: s].astype(bool)


def scan_footprint(
    center_xy_m: tuple[float, float],
    ends_xy_m: np.ndarray,
    hits: np.ndarray,
    range_m: float,
    cell_m: float,
    grid_shape: tuple[int, int],
) -> Footprint:
    """The footprint of one scan: beam end points ``ends_xy_m`` (B, 2) seen from the centre.

    ``hits[k]`` tells whether beam k ended on an obstacle (else it ended at full range).
    """
    cx, cy = float(center_xy_m[0]), float(center_xy_m[1])
    row0, row1, col0, col1 = footprint_window((cx, cy), range_m + HIT_NUDGE_M, cell_m, grid_shape)
    shape = (row1 - row0, col1 - col0)
    ends = np.asarray(ends_xy_m, dtype=float)
    rel = ends - (cx, cy)
    dist = np.hypot(rel[:, 0], rel[:, 1])
    safe = np.maximum(dist, 1e-12)
    pull = np.maximum(dist - _PULL_CELLS * cell_m, 0.0) / safe
    free = polygon_mask((cx, cy) + rel * pull[:, None], cell_m, row0, col0, shape)
    occupied = np.zeros(shape, dtype=bool)
    hit = np.asarray(hits, dtype=bool)
    if hit.any() and shape[0] and shape[1]:
        nudged = ends[hit] + rel[hit] * (HIT_NUDGE_M / safe[hit])[:, None]
        rr = np.floor(nudged[:, 1] / cell_m).astype(np.int64) - row0
        cc = np.floor(nudged[:, 0] / cell_m).astype(np.int64) - col0
        inside = (rr >= 0) & (rr < shape[0]) & (cc >= 0) & (cc < shape[1])
        occupied[rr[inside], cc[inside]] = True
        free &= ~occupied
    return Footprint(row0=row0, col0=col0, free=free, occupied=occupied)
