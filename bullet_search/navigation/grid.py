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
    "polyline_blocked_m",
    "segment_blocked_m",
    "traverse_cells",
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


def traverse_cells(
    p: np.ndarray, q: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Every cell the segment p-q passes through, in order (coordinates in cell units).

    Points are (x, y) with x = col and y = row as reals. Returns (rows, cols, t_enter,
    length): ``t_enter[i]`` is the distance from p at which the segment enters cell i. Exact
    (crossings with the grid lines, vectorised); a segment that only touches a cell at a
    corner does not pass through it.
    """
    p = np.asarray(p, dtype=float)
    q = np.asarray(q, dtype=float)
    d = q - p
    length = float(math.hypot(d[0], d[1]))
    if length <= 1e-12:
        row, col = math.floor(p[1]), math.floor(p[0])
        return np.array([row]), np.array([col]), np.zeros(1), 0.0
    u = d / length
    ts = [np.array([0.0, length])]
    for axis in (0, 1):
        if abs(u[axis]) > 1e-12:
            lo, hi = sorted((p[axis], q[axis]))
            lines = np.arange(math.floor(lo) + 1, math.ceil(hi))
            ts.append((lines - p[axis]) / u[axis])
    t = np.sort(np.clip(np.concatenate(ts), 0.0, length))
    t0, t1 = t[:-1], t[1:]
    keep = t1 - t0 > 1e-9  # drops repeated crossings (grid corners) and zero-length ends
    t0, t1 = t0[keep], t1[keep]
    mid = p + ((t0 + t1) / 2.0)[:, None] * u
    return (
        np.floor(mid[:, 1]).astype(np.int64),
        np.floor(mid[:, 0]).astype(np.int64),
        t0,
        length,
    )


def segment_blocked_m(a_m: np.ndarray, b_m: np.ndarray, blocked: np.ndarray, cell_m: float) -> bool:
    """True when the segment a-b (metres) passes through a blocked cell of the grid."""
    rows, cols, _, _ = traverse_cells(np.asarray(a_m) / cell_m, np.asarray(b_m) / cell_m)
    inside = (rows >= 0) & (rows < blocked.shape[0]) & (cols >= 0) & (cols < blocked.shape[1])
    return bool(blocked[rows[inside], cols[inside]].any())


def polyline_blocked_m(points_m: np.ndarray, blocked: np.ndarray, cell_m: float) -> bool:
    """True when the polyline through ``points_m`` (k, 2 metres) passes a True cell of
    ``blocked`` (exact cell traversal of every leg; cells outside the grid are ignored).

    The one "does this path cross the mask" check: obstacle masks for detours and re-plans,
    soft-obstacle masks for trapped crossings."""
    pts = np.asarray(points_m, dtype=float).reshape(-1, 2)
    return any(
        segment_blocked_m(a, b, blocked, cell_m) for a, b in zip(pts[:-1], pts[1:], strict=True)
    )
