"""Grid helpers for the zigzag and Distance Bug modules.

A map is a uint8 array ``(rows, cols)`` with ``UNKNOWN = 0``, ``FREE = 1``, ``OCCUPIED = 2``
(``bullet_search.maps.cells``, re-exported here), indexed ``[row, col]`` with
``row = floor(y / cell_m)`` and ``col = floor(x / cell_m)``; positions are metres in the world
frame (origin lower-left). The grid is the world's extent: a cell outside it is outside the
search area.
"""

from __future__ import annotations

import functools
import math
from typing import Protocol

import cv2
import numpy as np

from bullet_search import kernels
from bullet_search.maps.cells import FREE, OCCUPIED, UNKNOWN

__all__ = [
    "FREE",
    "OCCUPIED",
    "UNKNOWN",
    "cells_blocked",
    "inflate",
    "polyline_blocked_m",
    "first_blocked_t",
    "first_blocked_t_reference",
    "segment_blocked_m",
    "segment_blocked_m_reference",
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
    """Dilate a bool mask by a disk of ``radius_cells`` (0 returns a copy).

    OpenCV works on the bool array's bytes directly (a bool is one byte, 0 or 1, and the
    dilation of 0/1 by a 0/1 kernel stays 0/1), so no full-map conversion copies are made.
    """
    mask = np.ascontiguousarray(mask, dtype=bool)
    if radius_cells <= 0:
        return mask.copy()
    return cv2.dilate(mask.view(np.uint8), _disk(int(radius_cells))).view(bool)


@functools.lru_cache(maxsize=16)
def _disk(radius_cells: int) -> np.ndarray:
    """The (2r + 1)² uint8 disk kernel (cached: the same few radii every step)."""
    yy, xx = np.mgrid[-radius_cells : radius_cells + 1, -radius_cells : radius_cells + 1]
    kernel = ((xx * xx + yy * yy) <= radius_cells * radius_cells).astype(np.uint8)
    kernel.setflags(write=False)
    return kernel


def traverse_cells(
    p: np.ndarray | tuple[float, float], q: np.ndarray | tuple[float, float]
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Every cell the segment p-q passes through, in order (coordinates in cell units).

    Points are (x, y) with x = col and y = row as reals. Returns (rows, cols, t_enter,
    length): ``t_enter[i]`` is the distance from p at which the segment enters cell i. Exact
    (crossings with the grid lines, vectorised); a segment that only touches a cell at a
    corner does not pass through it. Most calls are short, where numpy's per-call overhead
    would dominate: a segment crossing at most ``SHORT_SEGMENT_LINES`` grid lines is walked on
    Python floats, longer ones with arrays.
    """
    px, py = float(p[0]), float(p[1])
    qx, qy = float(q[0]), float(q[1])
    dx, dy = qx - px, qy - py
    length = math.hypot(dx, dy)
    if length <= 1e-12:
        return np.array([math.floor(py)]), np.array([math.floor(px)]), np.zeros(1), 0.0
    ux, uy = dx / length, dy / length
    moving_x, moving_y = abs(ux) > 1e-12, abs(uy) > 1e-12
    lines = (abs(math.floor(qx) - math.floor(px)) if moving_x else 0) + (
        abs(math.floor(qy) - math.floor(py)) if moving_y else 0
    )
    if lines <= SHORT_SEGMENT_LINES:
        return _traverse_short(px, py, ux, uy, length, moving_x, moving_y, qx, qy)
    tx = _crossings(px, qx, ux)
    ty = _crossings(py, qy, uy)
    t = np.concatenate([x for x in ((0.0,), tx, ty, (length,)) if x is not None])
    t.sort()
    np.clip(t, 0.0, length, out=t)
    t0, t1 = t[:-1], t[1:]
    keep = t1 - t0 > 1e-9  # drops repeated crossings (grid corners) and zero-length ends
    if not keep.all():
        t0, t1 = t0[keep], t1[keep]
    mid = (t0 + t1) / 2.0
    return (
        np.floor(py + mid * uy).astype(np.int64),
        np.floor(px + mid * ux).astype(np.int64),
        t0,
        length,
    )


SHORT_SEGMENT_LINES = 16
"""Up to this many grid lines crossed, the walk runs on Python floats (the same operations in
the same order, so bit-identical results); numpy's per-call overhead only pays off beyond."""


def _traverse_short(
    px: float,
    py: float,
    ux: float,
    uy: float,
    length: float,
    moving_x: bool,
    moving_y: bool,
    qx: float,
    qy: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """``traverse_cells`` for a segment crossing few grid lines, without array arithmetic."""
    t = [0.0, length]
    if moving_x:
        lo, hi = (px, qx) if px <= qx else (qx, px)
        t += [(a - px) / ux for a in range(math.floor(lo) + 1, math.ceil(hi))]
    if moving_y:
        lo, hi = (py, qy) if py <= qy else (qy, py)
        t += [(a - py) / uy for a in range(math.floor(lo) + 1, math.ceil(hi))]
    t.sort()
    rows, cols, t_enter = [], [], []
    prev = min(max(t[0], 0.0), length)
    for x in t[1:]:
        x = min(max(x, 0.0), length)
        if x - prev > 1e-9:  # drops repeated crossings (grid corners) and zero-length ends
            mid = (prev + x) / 2.0
            rows.append(math.floor(py + mid * uy))
            cols.append(math.floor(px + mid * ux))
            t_enter.append(prev)
        prev = x
    return (
        np.array(rows, dtype=np.int64),
        np.array(cols, dtype=np.int64),
        np.array(t_enter, dtype=float),
        length,
    )


def _crossings(a: float, b: float, u: float) -> np.ndarray | None:
    """Distances along the segment at which it crosses the integer lines strictly between a, b."""
    if abs(u) <= 1e-12:
        return None
    lo, hi = (a, b) if a <= b else (b, a)
    first, stop = math.floor(lo) + 1, math.ceil(hi)
    if stop <= first:
        return None
    return (np.arange(first, stop) - a) / u


def segment_blocked_m_reference(
    a_m: np.ndarray, b_m: np.ndarray, blocked: np.ndarray, cell_m: float
) -> bool:
    """True when the segment a-b (metres) passes through a blocked cell of the grid.

    First the segment's bounding box of cells (a hair wider than the segment): with no blocked
    cell in it, the segment cannot pass through one and the exact traversal is skipped. The
    traversal itself is ``first_blocked_t``: the cells of ``traverse_cells`` in order, stopping
    at the first blocked one (no arrays built; most calls are short).

    The pure-Python reference; ``segment_blocked_m`` is its C port with the compiled kernels
    (``bullet_search.kernels``), measured an order of magnitude faster (timings:
    benchmarks/results-timings.md).
    """
    ax, ay = float(a_m[0]) / cell_m, float(a_m[1]) / cell_m
    bx, by = float(b_m[0]) / cell_m, float(b_m[1]) / cell_m
    if not _box_has_blocked(blocked, min(ax, bx), max(ax, bx), min(ay, by), max(ay, by)):
        return False
    return first_blocked_t(ax, ay, bx, by, blocked, False) is not None


def first_blocked_t_reference(
    px: float,
    py: float,
    qx: float,
    qy: float,
    blocked: np.ndarray,
    outside_blocked: bool,
    stop_t: float = math.inf,
    max_pieces: int = 0,
) -> float | None:
    """Where the segment p-q (cell units) enters its first blocked cell, or None.

    With ``stop_t``: ``math.inf`` as soon as the walk has passed ``stop_t`` without a blocked
    cell (the first one, if any, is entered at ``stop_t`` or later) -- for callers that only
    need to know whether the segment is clear that far.

    The same cells, in the same order and with the same entry distances as
    ``traverse_cells(p, q)`` (the same float operations: crossings with the grid lines in
    order, clipped to [0, length], zero-length pieces dropped, each cell from its midpoint);
    cells outside the grid are ``outside_blocked``. Walked on Python floats, merging the x and
    y crossings as they come, and stopped at the first blocked cell; stretches whose cells'
    bounding box holds no blocked cell are skipped whole (``SKIP_CELLS`` long at first,
    doubling while clear), jumping the crossings to the end of the stretch: ``traverse_cells``
    plus a lookup was measured slower, mostly building arrays, and most checks here are short.

    ``max_pieces`` (0: no limit): after that many cells walked one by one without an answer,
    the rest is read from ``traverse_cells``'s arrays (the same cells and entry distances),
    measured faster on long rays such as Distance Bug's free-range rays. Then a first blocked
    cell at ``stop_t`` or later gives ``math.inf`` and none at all ``None``, both within the
    ``stop_t`` contract above.

    This is the pure-Python reference (``first_blocked_t_reference``); with the compiled
    kernels (``bullet_search.kernels``) the name is bound to its C port, positional arguments
    only: the same operations, measured an order of magnitude faster.
    Timings of this module: benchmarks/results-timings.md.
    """
    n_rows, n_cols = blocked.shape
    dx, dy = qx - px, qy - py
    length = math.hypot(dx, dy)
    if length <= 1e-12:
        row, col = math.floor(py), math.floor(px)
        inside = 0 <= row < n_rows and 0 <= col < n_cols
        hit = bool(blocked[row, col]) if inside else outside_blocked
        return 0.0 if hit else None
    ux, uy = dx / length, dy / length
    inf = math.inf
    # the next x line and y line crossed, and where (inf: none left); lines strictly between
    # floor(lo) and ceil(hi), in the direction of travel
    if abs(ux) > 1e-12:
        ax, ax_stop, sx = (
            (math.floor(px) + 1, math.ceil(qx), 1)
            if px <= qx
            else (math.ceil(px) - 1, math.floor(qx), -1)
        )
        tx = (ax - px) / ux if (ax - ax_stop) * sx < 0 else inf
    else:
        ax = ax_stop = sx = 0
        tx = inf
    if abs(uy) > 1e-12:
        ay, ay_stop, sy = (
            (math.floor(py) + 1, math.ceil(qy), 1)
            if py <= qy
            else (math.ceil(py) - 1, math.floor(qy), -1)
        )
        ty = (ay - py) / uy if (ay - ay_stop) * sy < 0 else inf
    else:
        ay = ay_stop = sy = 0
        ty = inf
    prev = 0.0
    chunk = SKIP_CELLS
    next_skip = 0.0
    pieces = 0
    while True:
        if prev >= stop_t:
            return inf
        if max_pieces:
            pieces += 1
            if pieces > max_pieces:
                return _first_blocked_by_arrays(
                    (px, py), (qx, qy), blocked, outside_blocked, stop_t
                )
        if prev >= next_skip:
            # every piece still to come with its midpoint in [prev, b] lies in this box
            # (conditional expressions in place of min/max: the same values, no calls)
            b = prev + chunk
            b = length if length < b else b
            xa, xb = px + prev * ux, px + b * ux
            ya, yb = py + prev * uy, py + b * uy
            c0, c1 = (
                (math.floor(xa) - 1, math.floor(xb) + 2)
                if not xb < xa
                else (math.floor(xb) - 1, math.floor(xa) + 2)
            )
            r0, r1 = (
                (math.floor(ya) - 1, math.floor(yb) + 2)
                if not yb < ya
                else (math.floor(yb) - 1, math.floor(ya) + 2)
            )
            inside = c0 >= 0 and r0 >= 0 and c1 <= n_cols and r1 <= n_rows
            if (inside or not outside_blocked) and not (
                blocked[(r0 if r0 > 0 else 0) : r1, (c0 if c0 > 0 else 0) : c1].any()
            ):
                if b >= length:
                    return None
                ax, last_x = _skip_lines(ax, ax_stop, sx, px, ux, b)
                ay, last_y = _skip_lines(ay, ay_stop, sy, py, uy, b)
                tx = (ax - px) / ux if (ax - ax_stop) * sx < 0 else inf
                ty = (ay - py) / uy if (ay - ay_stop) * sy < 0 else inf
                for last in (last_x, last_y):  # prev: the last crossing passed, clipped
                    last = 0.0 if last < 0.0 else last
                    last = length if length < last else last
                    prev = last if last > prev else prev
                chunk *= 2.0
                next_skip = prev
                continue
            chunk = SKIP_CELLS
            next_skip = b
        if tx <= ty:
            if tx == inf:
                x = length
            else:
                x = tx
                ax += sx
                tx = (ax - px) / ux if (ax - ax_stop) * sx < 0 else inf
        else:
            x = ty
            ay += sy
            ty = (ay - py) / uy if (ay - ay_stop) * sy < 0 else inf
        x = 0.0 if x < 0.0 else x
        x = length if length < x else x
        if x - prev > 1e-9:  # drops repeated crossings (grid corners) and zero-length ends
            mid = (prev + x) / 2.0
            row = math.floor(py + mid * uy)
            col = math.floor(px + mid * ux)
            if 0 <= row < n_rows and 0 <= col < n_cols:
                if blocked[row, col]:
                    return prev
            elif outside_blocked:
                return prev
        prev = x
        if tx == inf and ty == inf and x == length:
            return None


class _FirstBlocked(Protocol):
    def __call__(
        self,
        px: float,
        py: float,
        qx: float,
        qy: float,
        blocked: np.ndarray,
        outside_blocked: bool,
        stop_t: float = ...,
        max_pieces: int = ...,
        /,
    ) -> float | None: ...


class _SegmentBlocked(Protocol):
    def __call__(
        self, a_m: np.ndarray, b_m: np.ndarray, blocked: np.ndarray, cell_m: float, /
    ) -> bool: ...


first_blocked_t: _FirstBlocked = first_blocked_t_reference
"""``first_blocked_t_reference``, or its C port (positional arguments) with the kernels."""
segment_blocked_m: _SegmentBlocked = segment_blocked_m_reference
"""``segment_blocked_m_reference``, or its C port (positional arguments) with the kernels."""
if kernels.compiled is not None:
    kernels.compiled._set_reference("first_blocked_t", first_blocked_t_reference)
    kernels.compiled._set_reference("segment_blocked_m", segment_blocked_m_reference)
    first_blocked_t = kernels.compiled.first_blocked_t
    segment_blocked_m = kernels.compiled.segment_blocked_m


def cells_blocked(
    rows: np.ndarray, cols: np.ndarray, blocked: np.ndarray, outside: bool
) -> np.ndarray:
    """Per (row, col), the cell's ``blocked`` value; ``outside`` for a cell beyond the grid."""
    n_rows, n_cols = blocked.shape
    inside = (rows >= 0) & (rows < n_rows) & (cols >= 0) & (cols < n_cols)
    out = np.full(len(rows), outside)
    out[inside] = blocked[rows[inside], cols[inside]]
    return out


def _first_blocked_by_arrays(
    p: tuple[float, float],
    q: tuple[float, float],
    blocked: np.ndarray,
    outside: bool,
    stop_t: float,
) -> float | None:
    """``first_blocked_t``'s answer from ``traverse_cells`` (see its ``max_pieces``)."""
    rows, cols, t_enter, _ = traverse_cells(p, q)
    hit = cells_blocked(rows, cols, blocked, outside)
    if not hit.any():
        return None
    t = float(t_enter[int(hit.argmax())])
    return t if t < stop_t else math.inf


LONG_WALK_PIECES = 64
"""Cells ``first_blocked_t`` walks one by one before it reads the rest from arrays, where a
caller asks (``max_pieces``): Distance Bug's free-range rays."""

SKIP_CELLS = 8.0
"""``first_blocked_t`` first tries to skip this many cells of a segment in one box check."""


def _skip_lines(a: int, stop: int, s: int, p: float, u: float, b: float) -> tuple[int, float]:
    """Pass the grid lines a, a + s, ... (before ``stop``) crossed at t = (line - p) / u <= b:
    the first line left and the last crossing passed (-inf when none)."""
    if s == 0 or (a - stop) * s >= 0 or (a - p) / u > b:
        return a, -math.inf
    last = stop - s
    est = math.floor(p + b * u) if s > 0 else math.ceil(p + b * u)
    if (est - a) * s < 0:
        est = a
    if (est - last) * s > 0:
        est = last
    while (est - a) * s > 0 and (est - p) / u > b:
        est -= s
    while (est - last) * s < 0 and (est + s - p) / u <= b:
        est += s
    return est + s, (est - p) / u


def _box_has_blocked(blocked: np.ndarray, x0: float, x1: float, y0: float, y1: float) -> bool:
    """Any blocked cell in the cells spanned by [x0, x1] x [y0, y1] (cell units, a hair wider)."""
    n_rows, n_cols = blocked.shape
    r0 = max(0, math.floor(y0 - 1e-9))
    r1 = min(n_rows, math.floor(y1 + 1e-9) + 1)
    c0 = max(0, math.floor(x0 - 1e-9))
    c1 = min(n_cols, math.floor(x1 + 1e-9) + 1)
    return r0 < r1 and c0 < c1 and bool(blocked[r0:r1, c0:c1].any())


def polyline_blocked_m(points_m: np.ndarray, blocked: np.ndarray, cell_m: float) -> bool:
    """True when the polyline through ``points_m`` (k, 2 metres) passes a True cell of
    ``blocked`` (exact cell traversal of every leg; cells outside the grid are ignored).

    The one "does this path cross the mask" check: obstacle masks for detours and re-plans,
    soft-obstacle masks for trapped crossings. The whole polyline's bounding box first: with
    no blocked cell in it no leg is walked."""
    pts = np.asarray(points_m, dtype=float).reshape(-1, 2)
    if len(pts) < 2:
        return False
    lo, hi = pts.min(axis=0) / cell_m, pts.max(axis=0) / cell_m
    if not _box_has_blocked(blocked, float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1])):
        return False
    return any(
        segment_blocked_m(a, b, blocked, cell_m) for a, b in zip(pts[:-1], pts[1:], strict=True)
    )
