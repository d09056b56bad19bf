"""A lidar scan -> a sensed ``Footprint`` on the world grid (docs/metrics.md), no physics engine.

Rule (the metric): a cell is **free** when its centre lies inside the polygon of beam end points
(hit point, or full range when a beam hits nothing), the same centre rule as the grid backend's
disk; a cell is **occupied** when a beam's hit point lies in it, and then it is not free.

The polygon is filled with ``cv2.fillPoly`` (8 bits of sub-pixel ``shift``) at 3x the grid's
resolution and sampled at the cell centres. OpenCV also fills the pixels its edges pass through,
which at 1x adds about one cell per row (+5% for a full disk, +8% with shadows); at 3x that
excess is a third of a cell, and pulling every end point half a fine pixel (1/6 cell) towards the
sensor cancels most of the rest. Measured against the exact centre rule: a full disk within
0.7% in count (1.4% of cells differ, all on the edge), scans with shadows within about 2%
(tested).
Hit points are pushed 1 mm further along their beam before they are binned, so a hit on an
obstacle face that lies on a cell boundary lands in the obstacle's cell, not the free one.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from bullet_search.world.footprint import Footprint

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

    The window is empty (row1 == row0 or col1 == col0) when the centre is far off the grid.
    """
    rows, cols = grid_shape
    return (
        *_window(float(center_xy_m[1]), reach_m, cell_m, rows),
        *_window(float(center_xy_m[0]), reach_m, cell_m, cols),
    )


def polygon_mask(
    polygon_m: np.ndarray, cell_m: float, row0: int, col0: int, shape: tuple[int, int]
) -> np.ndarray:
    """Bool window mask of cells whose centre is inside ``polygon_m`` ((k, 2), metres).

    The bare fill at ``SUPERSAMPLE`` x resolution, sampled at the cell centres (without the
    pull-in that ``scan_footprints`` applies to cancel OpenCV's edge pixels).
    """
    s = SUPERSAMPLE
    scale = s * (1 << SHIFT_BITS) / cell_m
    points = np.asarray(polygon_m, dtype=float)
    fixed = np.empty((len(points), 2), dtype=np.int32)
    fixed[:, 0] = np.rint(points[:, 0] * scale - (s * col0 + 0.5) * (1 << SHIFT_BITS))
    fixed[:, 1] = np.rint(points[:, 1] * scale - (s * row0 + 0.5) * (1 << SHIFT_BITS))
    return _fill_window(fixed, shape)


def _fill_window(fixed: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """Fill one fixed-point polygon (k, 2) on a fine window and sample it at cell centres.

    OpenCV puts pixel j's centre at coordinate j; fine pixel j covers [j, j + 1) / s cells,
    so fine pixel s*j + s//2 is centred on cell j's centre.
    """
    h, w = shape
    if h <= 0 or w <= 0 or len(fixed) < 3:
        return np.zeros((max(h, 0), max(w, 0)), dtype=bool)
    s = SUPERSAMPLE
    fine = np.zeros((h * s, w * s), dtype=np.uint8)
    cv2.fillPoly(fine, [fixed], 1, lineType=cv2.LINE_8, shift=SHIFT_BITS)
    return fine[s // 2 :: s, s // 2 :: s].astype(bool)


def _window(center: float, reach_m: float, cell_m: float, cells: int) -> tuple[int, int]:
    """[lo, hi) cell indices within ``reach_m`` of ``center`` along one axis, clipped."""
    lo = min(max(math.floor((center - reach_m) / cell_m), 0), cells)
    hi = min(max(math.floor((center + reach_m) / cell_m) + 1, lo), cells)
    return lo, hi


def scan_footprints(
    centers_xy_m: np.ndarray,
    directions: np.ndarray,
    reach_m: np.ndarray,
    hits: np.ndarray,
    range_m: float,
    cell_m: float,
    grid_shape: tuple[int, int],
) -> list[Footprint]:
    """Footprints of N scans: beam k of robot i ends at ``center_i + reach_m[i, k] * dir``.

    ``centers_xy_m`` (N, 2) metres; ``directions`` (N, B) complex unit vectors x + iy;
    ``reach_m`` and ``hits`` (N, B): ``hits[i, k]`` tells whether the beam ended on an obstacle
    (else at full range). All the arithmetic runs on the N robots together (complex numbers
    keep numpy's inner loops B long); only the fill is per robot.
    """
    centers = np.asarray(centers_xy_m, dtype=float).reshape(-1, 2)
    rows, cols = grid_shape
    window_reach = range_m + HIT_NUDGE_M
    windows = [
        (*_window(y, window_reach, cell_m, rows), *_window(x, window_reach, cell_m, cols))
        for x, y in centers.tolist()
    ]
    s, one = SUPERSAMPLE, 1 << SHIFT_BITS
    center_z = (centers[:, 0] + 1j * centers[:, 1])[:, None]
    # polygon, pulled towards the sensor by half a fine pixel, in fine fixed-point coordinates
    offset = np.array([complex(s * w[2] + 0.5, s * w[0] + 0.5) for w in windows]) * one
    pulled = np.maximum(reach_m - _PULL_CELLS * cell_m, 0.0)
    fine = (center_z + pulled * directions) * (s * one / cell_m) - offset[:, None]
    fixed = np.rint(fine.view(np.float64)).astype(np.int32).reshape(*fine.shape, 2)
    # hit points, pushed 1 mm into the obstacle, as grid cells
    hit = np.asarray(hits, dtype=bool)
    if hit.any():
        pushed = (center_z + (reach_m + HIT_NUDGE_M) * directions) / cell_m
        hit_cols = np.floor(pushed.real).astype(np.int64)
        hit_rows = np.floor(pushed.imag).astype(np.int64)
        hit = hit & (hit_cols >= 0) & (hit_cols < cols) & (hit_rows >= 0) & (hit_rows < rows)
    footprints = []
    for i, (row0, row1, col0, col1) in enumerate(windows):
        shape = (row1 - row0, col1 - col0)
        free = _fill_window(fixed[i], shape)
        occupied = np.zeros(shape, dtype=bool)
        if hit[i].any():
            mask = hit[i]
            occupied[hit_rows[i, mask] - row0, hit_cols[i, mask] - col0] = True
            free &= ~occupied
        footprints.append(Footprint(row0, col0, free, occupied))
    return footprints


def scan_footprint(
    center_xy_m: tuple[float, float],
    ends_xy_m: np.ndarray,
    hits: np.ndarray,
    range_m: float,
    cell_m: float,
    grid_shape: tuple[int, int],
) -> Footprint:
    """The footprint of one scan given its beam end points ``ends_xy_m`` (B, 2) in metres."""
    center = np.asarray(center_xy_m, dtype=float).reshape(1, 2)
    ends = np.asarray(ends_xy_m, dtype=float).reshape(-1, 2)
    rel = (ends[:, 0] - center[0, 0]) + 1j * (ends[:, 1] - center[0, 1])
    reach = np.abs(rel)
    directions = np.where(reach > 0.0, rel / np.maximum(reach, 1e-12), 1.0)
    hit = np.asarray(hits, dtype=bool).reshape(1, -1)
    return scan_footprints(center, directions[None], reach[None], hit, range_m, cell_m, grid_shape)[
        0
    ]
