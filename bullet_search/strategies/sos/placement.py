"""Placement of exploration regions: the leader's P regions at a meeting and fresh regions.

Paper section III-C/D: the leader separates the members' regions by margins of width m, away
from the group's soft obstacles; a robot whose region is done places a fresh one towards the
complement of its soft obstacles (Fig. 1's X_3). Geometry is in metres of the world frame;
soft-obstacle and obstacle masks are bool grids indexed [row, col] like the maps. A placement
that finds no room raises ``PlacementError`` (a planning outcome, not bad input).

Placement (``candidate_regions`` and ``fresh_region``) scores a candidate rectangle by an
*equivalent driving cost in metres*::

    cost = distance from the anchor to the rectangle + bad_fraction * area / lane_width

where ``bad_fraction`` is the fraction of the rectangle's cells that are soft obstacles or known
obstacles and ``lane_width = 2 r``: zigzagging over a wasted area A_w with lanes 2r apart costs
A_w / (2r) metres of driving (eq. 7), so both terms are metres a robot spends without sensing new
cells. Robots do not know the world's extent: a cell outside the grid counts as unknown (not
bad), unless a ``known_mask`` is given, in which case an outside cell counts as bad when the
grid edge cell next to it is known -- the robot has been close enough to sense the boundary wall
there ("boundaries can be detected when encountered").
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import cv2
import numpy as np

from bullet_search.coordination.assignment import min_cost_assignment
from bullet_search.strategies.sos.formulas import _check_positive
from bullet_search.strategies.sos.region import Region
from bullet_search.strategies.sos.shapes import region_dims_m

_EPS = 1e-9
FRACTION_CHUNK = 16_384  # candidate boxes scored at a time (``_BadCells.fractions``)


class PlacementError(Exception):
    """The regions asked for cannot be placed (no room with the margins): a plan, not input."""


def _extended_window(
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


class _BadCells:
    """Counts bad cells in any cell rectangle, inside or outside the grid, in O(1).

    The grid is padded with one ring of cells standing for everything beyond each edge (bad
    where ``known`` shows the edge cell known, see ``_extended_window``); a rectangle reaching
    outside counts the ring cells with the multiplicity of the rows/columns it covers there.
    """

    def __init__(self, bad: np.ndarray, known: np.ndarray | None) -> None:
        self.rows, self.cols = bad.shape
        ext = _extended_window(bad, known, -1, -1, self.rows + 2, self.cols + 2)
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


@dataclass(frozen=True)
class _Placement:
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

    def place(self, count: int, max_radius_m: float | None) -> list[Region]:
        shapes = _shapes(self.area_m2, self.aspects, self.lane_spacing_m)
        long = max(max(s) for s in shapes)
        short = min(min(s) for s in shapes)
        step = self.ring_step_m or max(short / 4.0, self.cell_m)
        radius = max_radius_m or (long + self.margin_m) * (1 + math.ceil(math.sqrt(count)))
        table = _BadCells(self.bad, self.known)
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
        table: _BadCells,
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
        order = np.argsort(cost, kind="stable")
        alive = np.ones(len(boxes), dtype=bool)
        chosen: list[Region] = []
        for idx in order:
            if not alive[idx]:
                continue
            x1, y1, x2, y2 = boxes[idx]
            region = Region(float(x1), float(y1), float(x2 - x1), float(y2 - y1))
            chosen.append(region)
            if len(chosen) == count:
                break
            alive &= _box_separation(boxes, region) >= self.margin_m - _EPS
        return chosen


def _check_margin(margin_m: float, r_m: float) -> None:
    _check_positive(r_m=r_m)
    if not (math.isfinite(margin_m) and margin_m >= 2.0 * r_m - _EPS):
        raise ValueError(f"margin m must be >= 2r = {2 * r_m:g} m, got {margin_m!r}")


def _bad_mask(soft_mask: np.ndarray, obstacle_mask: np.ndarray | None) -> np.ndarray:
    bad = np.asarray(soft_mask, dtype=bool)
    if obstacle_mask is not None:
        obstacle_mask = np.asarray(obstacle_mask, dtype=bool)
        if obstacle_mask.shape != bad.shape:
            raise ValueError(
                f"obstacle mask shape {obstacle_mask.shape} differs from soft mask {bad.shape}"
            )
        bad = bad | obstacle_mask
    return bad


def candidate_regions(
    meeting_xy_m: Sequence[float] | np.ndarray,
    count: int,
    area_m2: float,
    margin_m: float,
    r_m: float,
    soft_mask: np.ndarray,
    obstacle_mask: np.ndarray | None,
    forbidden: Sequence[Region],
    cell_m: float,
    *,
    known_mask: np.ndarray | None = None,
    aspects: Sequence[float] = (1.0, 2.0),
    lane_spacing_m: float | None = None,
    ring_step_m: float | None = None,
    n_angles: int = 16,
    bounds_m: tuple[float, float, float, float] | None = None,
    max_radius_m: float | None = None,
    max_bad_share: float = 1.0,
) -> list[Region]:
    """The leader's P fresh regions at a meeting (docs/coordination.md), unowned.

    Method: candidate rectangles of the required area, in every shape of ``aspects`` (long /
    short) and both orientations, are centred on rings of radius 0, s, 2s, ... around the
    meeting point (s = ``ring_step_m``, default a quarter of the short side; each ring has
    enough angles that centres are at most s apart). A candidate is rejected if it comes
    within the margin m of a ``forbidden`` region (the history: regions assigned to others);
    the rest are ranked by the module's driving cost (distance from the meeting point + bad
    fraction * area / 2r, see the module docstring) and picked greedily, each pick rejecting
    the candidates within m of it. The search radius starts at
    (long side + m) * (1 + ceil(sqrt(P))) and doubles (up to twice) until P regions fit;
    ``max_radius_m`` fixes it. Deterministic: ties keep the generation order.

    ``bounds_m`` (xmin, ymin, xmax, ymax) optionally confines regions to a known box; robots
    normally do not know the world's extent, so it defaults to None and regions may extend
    outside the world. Raises ValueError when m < 2r, PlacementError when the regions
    cannot be placed.
    """
    _check_margin(margin_m, r_m)
    if count < 1:
        raise ValueError(f"count must be >= 1, got {count!r}")
    placement = _Placement(
        anchor=np.asarray(meeting_xy_m, dtype=float).reshape(2),
        area_m2=float(area_m2),
        margin_m=float(margin_m),
        lane_width_m=2.0 * r_m,
        bad=_bad_mask(soft_mask, obstacle_mask),
        known=None if known_mask is None else np.asarray(known_mask, dtype=bool),
        forbidden=tuple(forbidden),
        cell_m=float(cell_m),
        aspects=tuple(aspects),
        lane_spacing_m=lane_spacing_m,
        ring_step_m=ring_step_m,
        n_angles=int(n_angles),
        bounds_m=bounds_m,
        max_bad_share=float(max_bad_share),
    )
    return placement.place(int(count), max_radius_m)


def assign_regions(
    robot_xy_m: np.ndarray | Sequence[Sequence[float]], regions: Sequence[Region]
) -> list[int]:
    """Hungarian assignment of regions to robots (``coordination/assignment.py``).

    Minimises the total straight-line distance from each robot to the *nearest corner* of its
    region -- the corner where its zigzag starts (``zigzag_lanes`` starts at the corner nearest
    the robot). Returns, per robot, the index of its region. Needs at least as many regions as
    robots; extra regions stay unassigned.
    """
    pts = np.asarray(robot_xy_m, dtype=float).reshape(-1, 2)
    if len(regions) < len(pts):
        raise ValueError(f"{len(pts)} robots but only {len(regions)} regions to assign")
    corners = np.stack([r.corners_m() for r in regions])  # (R, 4, 2)
    diff = pts[:, None, None, :] - corners[None, :, :, :]
    cost = np.linalg.norm(diff, axis=-1).min(axis=-1)  # (P, R)
    rows, cols = min_cost_assignment(cost)
    out = [-1] * len(pts)
    for i, j in zip(rows, cols, strict=True):
        out[int(i)] = int(j)
    return out


def fresh_region_direction(
    position_m: Sequence[float] | np.ndarray,
    soft_mask: np.ndarray,
    obstacle_mask: np.ndarray | None,
    cell_m: float,
    *,
    known_mask: np.ndarray | None = None,
    min_clearance_m: float = 1.0,
    max_range_m: float = 30.0,
) -> np.ndarray:
    """Unit vector towards the complement of the robot's soft obstacles (paper Fig. 1, R_3).

    Method: in a window of half-size ``max_range_m`` around the robot, 'open' cells are those
    neither soft nor known obstacle (outside the grid: open, unless ``known_mask`` shows the
    robot sensed the grid edge there). A Euclidean distance transform gives each open cell its
    clearance (distance to the nearest non-open cell); the direction points at the nearest
    cell whose clearance is at least ``min_clearance_m`` -- the nearest *large* open area, so a
    thin sliver between soft obstacles does not attract the robot.

    Fallbacks: if no cell qualifies, the cell of largest clearance; if the robot itself stands
    in a qualifying cell (no soft obstacle near), the direction away from the centroid of the
    bad cells in the window; with no bad cell at all, +x.
    """
    pos = np.asarray(position_m, dtype=float).reshape(2)
    bad = _bad_mask(soft_mask, obstacle_mask)
    half = max(1, math.ceil(max_range_m / cell_m))
    rc = (math.floor(pos[1] / cell_m), math.floor(pos[0] / cell_m))
    row0, col0 = rc[0] - half, rc[1] - half
    size = 2 * half + 1
    known = None if known_mask is None else np.asarray(known_mask, dtype=bool)
    ext_bad = _extended_window(bad, known, row0, col0, size, size)
    if not ext_bad.any():
        return np.array([1.0, 0.0])
    # exact Euclidean distance to the nearest bad cell (OpenCV's precise mask is
    # Felzenszwalb's exact transform, as scipy's distance_transform_edt, in float32)
    open_u8 = (~ext_bad).astype(np.uint8)
    clearance = cv2.distanceTransform(open_u8, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    clearance = clearance.astype(np.float64) * cell_m
    # cell centres per column and per row, broadcast (a full grid of each is 3 MiB of the
    # default window's 601 x 601 cells, the run's peak memory)
    cx = (col0 + np.arange(size) + 0.5) * cell_m
    cy = (row0 + np.arange(size) + 0.5) * cell_m
    dist = np.hypot(cx[None, :] - pos[0], cy[:, None] - pos[1])
    good = clearance >= min_clearance_m - _EPS
    if not good.any():
        good = clearance >= clearance.max() - _EPS
    dist[~good] = np.inf
    idx = np.unravel_index(int(np.argmin(dist)), dist.shape)
    vec = np.array([cx[idx[1]] - pos[0], cy[idx[0]] - pos[1]])
    if np.hypot(*vec) < cell_m:
        by, bx = np.nonzero(ext_bad)
        vec = pos - np.array([cx[bx].mean(), cy[by].mean()])
        if np.hypot(*vec) < _EPS:
            return np.array([1.0, 0.0])
    return vec / np.hypot(*vec)


def fresh_region(
    position_m: Sequence[float] | np.ndarray,
    area_m2: float,
    margin_m: float,
    r_m: float,
    soft_mask: np.ndarray,
    obstacle_mask: np.ndarray | None,
    forbidden: Sequence[Region],
    cell_m: float,
    *,
    direction: np.ndarray | None = None,
    known_mask: np.ndarray | None = None,
    cone_deg: float = 45.0,
    min_clearance_m: float | None = None,
    aspects: Sequence[float] = (1.0, 2.0),
    lane_spacing_m: float | None = None,
    ring_step_m: float | None = None,
    owner: int | None = None,
    assigned_step: int | None = None,
    max_bad_share: float = 1.0,
    own: Sequence[Region] = (),
    own_gap_m: float | None = None,
) -> Region:
    """A fresh region for a robot whose region is done (paper section III-A, Fig. 1's arrow).

    The direction is ``fresh_region_direction`` (``min_clearance_m`` defaults to m/2) unless
    given. Candidates are placed like ``candidate_regions`` but only on rays within
    ``cone_deg`` of that direction, at least the margin m away from the robot (the margin is
    the path to the new region, explored on the way) and not within m of any ``forbidden``
    region (pass the robot's own old region and every region in its history). The cheapest
    candidate by the module's driving cost wins; candidates more than ``max_bad_share`` soft or
    obstacle are not fresh (the fresh region lies in "the complement of the soft obstacles").
    The robot's ``own`` earlier regions need only ``own_gap_m`` (default m): one margin.
    Raises ValueError if m < 2r, PlacementError when nothing fits.
    """
    _check_margin(margin_m, r_m)
    pos = np.asarray(position_m, dtype=float).reshape(2)
    if direction is None:
        direction = fresh_region_direction(
            pos,
            soft_mask,
            obstacle_mask,
            cell_m,
            known_mask=known_mask,
            min_clearance_m=margin_m / 2.0 if min_clearance_m is None else min_clearance_m,
        )
    direction = np.asarray(direction, dtype=float).reshape(2)
    norm = float(np.hypot(*direction))
    if norm < _EPS:
        raise ValueError("fresh region direction must be a non-zero vector")
    placement = _Placement(
        anchor=pos,
        area_m2=float(area_m2),
        margin_m=float(margin_m),
        lane_width_m=2.0 * r_m,
        bad=_bad_mask(soft_mask, obstacle_mask),
        known=None if known_mask is None else np.asarray(known_mask, dtype=bool),
        forbidden=(*forbidden, *own),
        gaps_m=(float(margin_m),) * len(forbidden)
        + (float(margin_m if own_gap_m is None else own_gap_m),) * len(own),
        cell_m=float(cell_m),
        aspects=tuple(aspects),
        lane_spacing_m=lane_spacing_m,
        ring_step_m=ring_step_m,
        n_angles=16,
        bounds_m=None,
        direction=direction / norm,
        cone_rad=math.radians(cone_deg),
        min_distance_m=float(margin_m),
        max_bad_share=float(max_bad_share),
    )
    region = placement.place(1, None)[0]
    return replace(region, owner=owner, assigned_step=assigned_step)
