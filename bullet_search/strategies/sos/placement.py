"""Placement of exploration regions: the leader's P regions at a meeting and fresh regions.

Paper section III-C/D: the leader separates the members' regions by margins of width m, away
from the group's soft obstacles; a robot whose region is done places a fresh one towards the
complement of its soft obstacles (Fig. 1's X_3). Geometry is in metres of the world frame;
soft-obstacle and obstacle masks are bool grids indexed [row, col] like the maps. A placement
that finds no room raises ``PlacementError`` (a planning outcome, not bad input). What both
placements are asked is one ``PlacementRequest``. The candidates, their driving-cost score and
the greedy pick: ``candidates.py``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import cv2
import numpy as np

from bullet_search.coordination.assignment import min_cost_assignment
from bullet_search.strategies.sos.candidates import Placement, bad_mask, extended_window
from bullet_search.strategies.sos.formulas import _check_positive
from bullet_search.strategies.sos.region import Region

_EPS = 1e-9


def _check_margin(margin_m: float, r_m: float) -> None:
    _check_positive(r_m=r_m)
    if not (math.isfinite(margin_m) and margin_m >= 2.0 * r_m - _EPS):
        raise ValueError(f"margin m must be >= 2r = {2 * r_m:g} m, got {margin_m!r}")


@dataclass(frozen=True)
class PlacementRequest:
    """What both placements are asked (``candidate_regions``, ``fresh_region``): regions of
    ``area_m2`` near ``anchor_m`` (the meeting point, or the robot), ``margin_m`` from every
    ``forbidden`` region, for lanes 2 ``r_m`` apart, on the ``soft_mask`` and ``obstacle_mask``
    cells (bool, [row, col]) of a grid of ``cell_m``. Raises ValueError when m < 2r."""

    anchor_m: Sequence[float] | np.ndarray
    area_m2: float
    margin_m: float
    r_m: float
    soft_mask: np.ndarray
    obstacle_mask: np.ndarray | None
    forbidden: Sequence[Region]
    cell_m: float

    def __post_init__(self) -> None:
        _check_margin(self.margin_m, self.r_m)

    def placement(
        self, known_mask: np.ndarray | None, forbidden: tuple[Region, ...], **options: Any
    ) -> Placement:
        """The ``Placement`` of this request, ``forbidden`` and the other ``options`` given."""
        return Placement(
            anchor=np.asarray(self.anchor_m, dtype=float).reshape(2),
            area_m2=float(self.area_m2),
            margin_m=float(self.margin_m),
            lane_width_m=2.0 * self.r_m,
            bad=bad_mask(self.soft_mask, self.obstacle_mask),
            known=None if known_mask is None else np.asarray(known_mask, dtype=bool),
            forbidden=forbidden,
            cell_m=float(self.cell_m),
            **options,
        )


def candidate_regions(
    request: PlacementRequest,
    count: int,
    *,
    known_mask: np.ndarray | None = None,
    aspects: Sequence[float] = (1.0, 2.0),
    lane_spacing_m: float | None = None,
    ring_step_m: float | None = None,
    n_angles: int = 16,
    bounds_m: tuple[float, float, float, float] | None = None,
    max_radius_m: float | None = None,
    max_bad_share: float = 1.0,
    way_overlap: float = 0.0,
) -> list[Region]:
    """The leader's P fresh regions at a meeting (docs/coordination.md), unowned.

    Method: candidate rectangles of the required area, in every shape of ``aspects`` (long /
    short) and both orientations, are centred on rings of radius 0, s, 2s, ... around the
    meeting point (s = ``ring_step_m``, default a quarter of the short side; each ring has
    enough angles that centres are at most s apart). A candidate is rejected if it comes
    within the margin m of a ``forbidden`` region (the history: regions assigned to others);
    the rest are ranked by the module's driving cost (distance from the meeting point + bad
    fraction * area / 2r, see the module docstring) and picked greedily, each pick rejecting
    the candidates within m of it and, with ``way_overlap`` w > 0, adding to every candidate's
    cost w x the metres its straight way from the meeting point runs in the swath of the
    pick's way (``candidates.shared_way_m``: robots leaving together in convoy). The search
    radius starts at (long side + m) * (1 + ceil(sqrt(P))) and doubles (up to twice) until P
    regions fit; ``max_radius_m`` fixes it. Deterministic: ties keep the generation order.

    ``bounds_m`` (xmin, ymin, xmax, ymax) optionally confines regions to a known box; robots
    normally do not know the world's extent, so it defaults to None and regions may extend
    outside the world. Raises ValueError when count < 1, PlacementError when the regions
    cannot be placed.
    """
    if count < 1:
        raise ValueError(f"count must be >= 1, got {count!r}")
    placement = request.placement(
        known_mask,
        tuple(request.forbidden),
        aspects=tuple(aspects),
        lane_spacing_m=lane_spacing_m,
        ring_step_m=ring_step_m,
        n_angles=int(n_angles),
        bounds_m=bounds_m,
        max_bad_share=float(max_bad_share),
        way_overlap=float(way_overlap),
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
    bad = bad_mask(soft_mask, obstacle_mask)
    half = max(1, math.ceil(max_range_m / cell_m))
    rc = (math.floor(pos[1] / cell_m), math.floor(pos[0] / cell_m))
    row0, col0 = rc[0] - half, rc[1] - half
    size = 2 * half + 1
    known = None if known_mask is None else np.asarray(known_mask, dtype=bool)
    ext_bad = extended_window(bad, known, row0, col0, size, size)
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
    request: PlacementRequest,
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
    Raises ValueError for a zero ``direction``, PlacementError when nothing fits.
    """
    margin_m = request.margin_m
    if direction is None:
        direction = fresh_region_direction(
            request.anchor_m,
            request.soft_mask,
            request.obstacle_mask,
            request.cell_m,
            known_mask=known_mask,
            min_clearance_m=margin_m / 2.0 if min_clearance_m is None else min_clearance_m,
        )
    direction = np.asarray(direction, dtype=float).reshape(2)
    norm = float(np.hypot(*direction))
    if norm < _EPS:
        raise ValueError("fresh region direction must be a non-zero vector")
    placement = request.placement(
        known_mask,
        (*request.forbidden, *own),
        gaps_m=(float(margin_m),) * len(request.forbidden)
        + (float(margin_m if own_gap_m is None else own_gap_m),) * len(own),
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
