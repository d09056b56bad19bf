"""Candidate exploration regions around an anchor, scored and picked greedily (placement.py).

``Placement`` (behind ``placement.candidate_regions`` and ``placement.fresh_region``) scores a
candidate rectangle by an *equivalent driving cost in metres*::

    cost = distance from the anchor to the rectangle + bad_fraction * area / lane_width

where ``bad_fraction`` is the fraction of the rectangle's cells that are soft obstacles or known
obstacles and ``lane_width = 2 r``: zigzagging over a wasted area A_w with lanes 2r apart costs
A_w / (2r) metres of driving (eq. 7), so both terms are metres a robot spends without sensing new
cells. At a meeting each pick adds a third, ``way_overlap`` x ``shared_way_m``: the metres a
candidate's straight way from the anchor would run in the swath of the pick's way (robots that
leave together must not travel in convoy). Robots do not know the world's extent: a cell
outside the grid counts as unknown (not bad), unless a ``known_mask`` is given, in which case an
outside cell counts as bad when the grid edge cell next to it is known -- the robot has been
close enough to sense the boundary wall there ("boundaries can be detected when encountered").
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np

from bullet_search.strategies.sos.region import Region
from bullet_search.strategies.sos.shapes import region_dims_m

_EPS = 1e-9
FRACTION_CHUNK = 16_384  # candidate boxes scored at a time (``BadCells.fractions``)


class PlacementError(Exception):
    """The regions asked for cannot be placed (no room with the margins): a plan, not input."""


def extended_window(
    bad: np.ndarray, known: np.ndarray | None, row0: int, col0: int, rows: int, cols: int
) -> np.ndarray:
    """The ``rows x cols`` window of ``bad`` from [row0, col0], extended beyond the grid.

    Outside the grid a cell is bad only when ``known`` is given and the nearest edge cell is
    known (the robot sensed the boundary there); otherwise outside cells are unknown, not bad.
    """
    grid_rows, grid_cols = bad.shape
    r_lo, r_hi = max(row0, 0), min(row0 + rows, grid_rows)
    c_lo, c_hi = max(col0, 0), min(col0 + cols, grid_cols)
    if r_lo < r_hi and c_lo < c_hi:
        # the window overlaps the grid: clamping indices to the grid is replicating its edge
        # rows and columns outwards (the same cells as the clipped fancy index, without one)
        pad = ((r_lo - row0, row0 + rows - r_hi), (c_lo - col0, col0 + cols - c_hi))
        inner = (
            slice(pad[0][0], pad[0][0] + r_hi - r_lo),
            slice(pad[1][0], pad[1][0] + c_hi - c_lo),
        )
        ext = np.zeros((rows, cols), dtype=bool)
        ext[inner] = bad[r_lo:r_hi, c_lo:c_hi]
        if known is not None and any(pad[0] + pad[1]):
            edge = np.pad(np.asarray(known[r_lo:r_hi, c_lo:c_hi], dtype=bool), pad, mode="edge")
            edge[inner] = False
            ext |= edge
        return ext
    rr = np.arange(row0, row0 + rows)
    cc = np.arange(col0, col0 + cols)
    rcl = np.clip(rr, 0, grid_rows - 1)
    ccl = np.clip(cc, 0, grid_cols - 1)
    inside = ((rr >= 0) & (rr < grid_rows))[:, None] & ((cc >= 0) & (cc < grid_cols))[None, :]
    ext = bad[np.ix_(rcl, ccl)] & inside
    if known is not None:
        ext |= known[np.ix_(rcl, ccl)] & ~inside
    return ext


class BadCells:
    """Counts bad cells in any cell rectangle, inside or outside the grid, in O(1).

    The grid is padded with one ring of cells standing for everything beyond each edge (bad
    where ``known`` shows the edge cell known, see ``extended_window``); a rectangle reaching
    outside counts the ring cells with the multiplicity of the rows/columns it covers there.
    """

    def __init__(self, bad: np.ndarray, known: np.ndarray | None) -> None:
        self.rows, self.cols = bad.shape
        ext = extended_window(bad, known, -1, -1, self.rows + 2, self.cols + 2)
        # the summed-area table with its leading zero row and column (exact integer counts)
        self.table = cv2.integral(ext.view(np.uint8)).astype(np.int64)

    @staticmethod
    def _segments(lo: np.ndarray, hi: np.ndarray, n: int) -> list[tuple[np.ndarray, ...]]:
        """(start, end, multiplicity) in padded indices for the parts below, in and above."""
        below = np.maximum(np.minimum(hi, 0) - lo, 0)
        in_lo, in_hi = np.clip(lo, 0, n), np.clip(hi, 0, n)
        above = np.maximum(hi - np.maximum(lo, n), 0)
        zeros = np.zeros_like(lo)
        return [
            (zeros, zeros + 1, below),
            (in_lo + 1, np.maximum(in_hi, in_lo) + 1, (in_hi > in_lo).astype(np.int64)),
            (zeros + n + 1, zeros + n + 2, above),
        ]

    def counts(self, r0: np.ndarray, r1: np.ndarray, c0: np.ndarray, c1: np.ndarray) -> np.ndarray:
        """Bad cells in rows [r0, r1) x cols [c0, c1), grid indices (may lie outside)."""
        t = self.table
        total = np.zeros(len(r0), dtype=np.int64)
        for a0, a1, ma in self._segments(r0, r1, self.rows):
            for b0, b1, mb in self._segments(c0, c1, self.cols):
                block = t[a1, b1] - t[a0, b1] - t[a1, b0] + t[a0, b0]
                total += ma * mb * block
        return total

    def fractions(self, boxes: np.ndarray, cell_m: float) -> np.ndarray:
        """Bad fraction of each (x1, y1, x2, y2) box (cells whose centres lie inside).

        In chunks of ``FRACTION_CHUNK`` boxes: each box's count is its own, and the count's
        temporaries (nine table lookups per box) for the ~390,000 candidates of a 16-robot
        meeting were 115 MiB, the run's peak memory."""
        if len(boxes) > FRACTION_CHUNK:
            return np.concatenate(
                [
                    self.fractions(boxes[i : i + FRACTION_CHUNK], cell_m)
                    for i in range(0, len(boxes), FRACTION_CHUNK)
                ]
            )
        c0 = np.ceil(boxes[:, 0] / cell_m - 0.5 - _EPS).astype(np.int64)
        c1 = np.floor(boxes[:, 2] / cell_m - 0.5 + _EPS).astype(np.int64) + 1
        r0 = np.ceil(boxes[:, 1] / cell_m - 0.5 - _EPS).astype(np.int64)
        r1 = np.floor(boxes[:, 3] / cell_m - 0.5 + _EPS).astype(np.int64) + 1
        c1, r1 = np.maximum(c1, c0), np.maximum(r1, r0)
        total = (r1 - r0) * (c1 - c0)
        count = self.counts(r0, r1, c0, c1)
        return np.where(total > 0, count / np.maximum(total, 1), 0.0)


def _shapes(
    area_m2: float, aspects: Sequence[float], lane_spacing_m: float | None
) -> list[tuple[float, float]]:
    """Distinct (width, height) pairs: every aspect in both orientations."""
    out: list[tuple[float, float]] = []
    for aspect in aspects:
        long, short = region_dims_m(area_m2, aspect, lane_spacing_m)
        for wh in ((long, short), (short, long)):
            if all(abs(wh[0] - w) > 1e-9 or abs(wh[1] - h) > 1e-9 for w, h in out):
                out.append(wh)
    return out


def _ring_centres(
    anchor: np.ndarray,
    radius_m: float,
    step_m: float,
    min_angles: int,
    direction: np.ndarray | None,
    cone_rad: float,
) -> np.ndarray:
    """Points on rings of radius 0, step, 2 step, ... <= radius_m around the anchor.

    Each ring has enough angles that neighbours are at most ``step_m`` apart along the arc;
    with a ``direction`` only angles within ``cone_rad`` of it are kept.
    """
    pts = [anchor.reshape(1, 2)] if direction is None else []
    base = 0.0 if direction is None else math.atan2(direction[1], direction[0])
    k = 1
    while k * step_m <= radius_m + _EPS:
        rho = k * step_m
        n = max(min_angles, math.ceil(2 * math.pi * rho / step_m))
        ang = base + 2 * math.pi * np.arange(n) / n
        if direction is not None:
            dev = np.angle(np.exp(1j * (ang - base)))
            ang = ang[np.abs(dev) <= cone_rad + _EPS]
        if ang.size:
            pts.append(anchor + rho * np.stack([np.cos(ang), np.sin(ang)], axis=1))
        k += 1
    return np.concatenate(pts, axis=0) if pts else np.zeros((0, 2))


def _box_separation(boxes: np.ndarray, region: Region) -> np.ndarray:
    """Vectorised ``region.separation_m`` against (k, 4) boxes."""
    sx = np.maximum(boxes[:, 0] - region.x2_m, region.x_m - boxes[:, 2])
    sy = np.maximum(boxes[:, 1] - region.y2_m, region.y_m - boxes[:, 3])
    return np.maximum(sx, sy)


def _box_distance(boxes: np.ndarray, point: np.ndarray) -> np.ndarray:
    """Distance from a point to each (x1, y1, x2, y2) box (0 inside)."""
    dx = np.maximum(np.maximum(boxes[:, 0] - point[0], 0.0), point[0] - boxes[:, 2])
    dy = np.maximum(np.maximum(boxes[:, 1] - point[1], 0.0), point[1] - boxes[:, 3])
    return np.hypot(dx, dy)


def _nearest_points(boxes: np.ndarray, point: np.ndarray) -> np.ndarray:
    """The point of each (x1, y1, x2, y2) box nearest ``point`` (itself inside)."""
    return np.stack(
        [np.clip(point[0], boxes[:, 0], boxes[:, 2]), np.clip(point[1], boxes[:, 1], boxes[:, 3])],
        axis=1,
    )


def shared_way_m(ways: np.ndarray, way: np.ndarray, lane_width_m: float) -> np.ndarray:
    """Metres of driving each of ``ways`` spends in the swath of ``way`` (same start).

    Robots leave a meeting together, each straight for its region. Two ways from the same
    point, a and b long at an angle theta, are closer than the swath width w = 2r while
    d sin(theta) < w, i.e. over L = min(a, b, w / sin(theta)) (none past a right angle); the
    overlap of the two swaths there, the integral of w - d sin(theta) over [0, L], sensed
    twice, is L - L^2 sin(theta) / (2w) metres of driving at the lane width w that sense nothing
    new -- the unit of the placement cost (module docstring). A way of length 0 (the region
    holds the start) shares nothing. This is what "robots not travelling in convoy" (issue
    #15) prices: measured on the grid at N = 8 (seeds 0-3), the cells robots re-sensed on the
    way to their regions more than 3 m out that a robot of the same meeting had sensed on its
    own way were 2.1-2.7 points of A(tau) on world2 / world3.
    """
    a = np.hypot(ways[:, 0], ways[:, 1])
    b = float(np.hypot(way[0], way[1]))
    if b <= _EPS:
        return np.zeros(len(ways))
    cos = np.clip((ways @ way) / np.maximum(a * b, _EPS), -1.0, 1.0)
    sin = np.sqrt(1.0 - cos * cos)
    reach = np.where(cos > 0.0, lane_width_m / np.maximum(sin, _EPS), 0.0)
    shared = np.minimum(np.minimum(a, b), reach)
    out = np.maximum(shared - shared * shared * sin / (2.0 * lane_width_m), 0.0)
    return np.where(a > _EPS, out, 0.0)


@dataclass(frozen=True)
class Placement:
    """Everything the greedy placement needs; shared by meetings and fresh regions."""

    anchor: np.ndarray
    area_m2: float
    margin_m: float
    lane_width_m: float
    bad: np.ndarray
    known: np.ndarray | None
    forbidden: tuple[Region, ...]
    cell_m: float
    aspects: tuple[float, ...]
    lane_spacing_m: float | None
    ring_step_m: float | None
    n_angles: int
    bounds_m: tuple[float, float, float, float] | None
    direction: np.ndarray | None = None
    cone_rad: float = math.pi
    min_distance_m: float = 0.0
    max_bad_share: float = 1.0  # candidates with more soft/obstacle cells than this are out
    gaps_m: tuple[float, ...] | None = None  # per forbidden region (default: margin_m each)
    way_overlap: float = 0.0  # weight of ``shared_way_m`` against the picks so far (0: none)

    def place(self, count: int, max_radius_m: float | None) -> list[Region]:
        shapes = _shapes(self.area_m2, self.aspects, self.lane_spacing_m)
        long = max(max(s) for s in shapes)
        short = min(min(s) for s in shapes)
        step = self.ring_step_m or max(short / 4.0, self.cell_m)
        radius = max_radius_m or (long + self.margin_m) * (1 + math.ceil(math.sqrt(count)))
        table = BadCells(self.bad, self.known)
        for _ in range(3):
            chosen = self._place_within(count, radius, step, shapes, table)
            if len(chosen) == count or max_radius_m is not None:
                break
            radius *= 2.0
        if len(chosen) < count:
            raise PlacementError(
                f"cannot place {count} regions of {self.area_m2:.1f} m^2 with margin "
                f"{self.margin_m:.2f} m (placed {len(chosen)})"
            )
        return chosen

    def _place_within(
        self,
        count: int,
        radius: float,
        step: float,
        shapes: list[tuple[float, float]],
        table: BadCells,
    ) -> list[Region]:
        centres = _ring_centres(
            self.anchor, radius, step, self.n_angles, self.direction, self.cone_rad
        )
        wh = np.array(shapes)
        cxy = np.repeat(centres, len(shapes), axis=0)
        whr = np.tile(wh, (len(centres), 1))
        boxes = np.concatenate([cxy - whr / 2.0, cxy + whr / 2.0], axis=1)
        ok = np.ones(len(boxes), dtype=bool)
        if self.bounds_m is not None:
            bx1, by1, bx2, by2 = self.bounds_m
            ok &= (boxes[:, 0] >= bx1 - _EPS) & (boxes[:, 1] >= by1 - _EPS)
            ok &= (boxes[:, 2] <= bx2 + _EPS) & (boxes[:, 3] <= by2 + _EPS)
        gaps = self.gaps_m or (self.margin_m,) * len(self.forbidden)
        for region, gap in zip(self.forbidden, gaps, strict=True):
            ok &= _box_separation(boxes, region) >= gap - _EPS
        dist = _box_distance(boxes, self.anchor)
        ok &= dist >= self.min_distance_m - _EPS
        if not ok.any():
            return []
        boxes, dist = boxes[ok], dist[ok]
        bad = table.fractions(boxes, self.cell_m)
        if self.max_bad_share < 1.0:
            keep = bad <= self.max_bad_share + _EPS
            if not keep.any():
                return []
            boxes, dist, bad = boxes[keep], dist[keep], bad[keep]
        cost = dist + bad * self.area_m2 / self.lane_width_m
        ways = _nearest_points(boxes, self.anchor) - self.anchor
        alive = np.ones(len(boxes), dtype=bool)
        chosen: list[Region] = []
        while len(chosen) < count:
            # the cheapest candidate still alive (ties: the first generated, as a stable sort)
            idx = int(np.argmin(np.where(alive, cost, np.inf)))
            if not alive[idx]:
                break
            x1, y1, x2, y2 = boxes[idx]
            region = Region(float(x1), float(y1), float(x2 - x1), float(y2 - y1))
            chosen.append(region)
            if len(chosen) == count:
                break
            alive &= _box_separation(boxes, region) >= self.margin_m - _EPS
            if self.way_overlap > 0.0:
                cost = cost + self.way_overlap * shared_way_m(ways, ways[idx], self.lane_width_m)
        return chosen


def bad_mask(soft_mask: np.ndarray, obstacle_mask: np.ndarray | None) -> np.ndarray:
    bad = np.asarray(soft_mask, dtype=bool)
    if obstacle_mask is not None:
        obstacle_mask = np.asarray(obstacle_mask, dtype=bool)
        if obstacle_mask.shape != bad.shape:
            raise ValueError(
                f"obstacle mask shape {obstacle_mask.shape} differs from soft mask {bad.shape}"
            )
        bad = bad | obstacle_mask
    return bad
