"""The lanes of a zigzag (boustrophedon) over a rectangular region (paper section III-F).

Lanes run along the region's longer side, ``lane_spacing_m`` apart (the sensor footprint's
width, 2r); the first lane is half a spacing (r) in from the edge and the last lane is clamped
to half a spacing in from the opposite edge, so ``ceil(short / spacing)`` lanes cover the short
side. Lanes stop ``end_inset_m`` short of the region's ends; the default (1 - 1/sqrt 2) r
(0.29 m for r = 1 m) keeps the swept disks covering 99.9 % of the region while keeping lane ends
off a wall that may run along the region's edge (0 reaches the corners exactly). The pattern
starts at the corner nearest the robot. How a robot walks them round obstacles:
``navigation/zigzag.py``.
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np

_EPS = 1e-9
DEFAULT_END_INSET = 1.0 - 1.0 / math.sqrt(2.0)  # times r = lane_spacing / 2


class Rect(Protocol):
    """An axis-aligned rectangle in metres (an SOS exploration region is one)."""

    @property
    def x_m(self) -> float: ...
    @property
    def y_m(self) -> float: ...
    @property
    def x2_m(self) -> float: ...
    @property
    def y2_m(self) -> float: ...
    @property
    def width_m(self) -> float: ...
    @property
    def height_m(self) -> float: ...


# --------------------------------------------------------------------- collaborators


def lane_offsets_m(short_m: float, lane_spacing_m: float) -> np.ndarray:
    """Cross-lane positions, from 0 at one long edge: r, 3r, ..., last clamped to short - r.

    ``ceil(short / spacing)`` lanes; a region narrower than one spacing gets one central lane.
    """
    if lane_spacing_m <= 0:
        raise ValueError(f"lane spacing must be positive, got {lane_spacing_m!r}")
    half = lane_spacing_m / 2.0
    if short_m <= lane_spacing_m + _EPS:
        return np.array([short_m / 2.0])
    n = math.ceil(short_m / lane_spacing_m - _EPS)
    offsets = half + lane_spacing_m * np.arange(n)
    offsets[-1] = min(offsets[-1], short_m - half)
    return offsets


def lane_segments(
    region: Rect,
    lane_spacing_m: float,
    start_xy_m: np.ndarray | None,
    end_inset_m: float | None,
) -> list[np.ndarray]:
    """Each lane as a (2, 2) array [begin, end] in travel order, from the nearest corner."""
    if end_inset_m is None:
        end_inset_m = DEFAULT_END_INSET * lane_spacing_m / 2.0
    along_x = region.width_m >= region.height_m
    if along_x:
        lo, hi, cross0, short = region.x_m, region.x2_m, region.y_m, region.height_m
    else:
        lo, hi, cross0, short = region.y_m, region.y2_m, region.x_m, region.width_m
    inset = min(max(end_inset_m, 0.0), (hi - lo) / 2.0)
    a, b = lo + inset, hi - inset
    cross = cross0 + lane_offsets_m(short, lane_spacing_m)
    best: list[np.ndarray] | None = None
    best_d = math.inf
    for lanes_reversed in (False, True):
        cs = cross[::-1] if lanes_reversed else cross
        for first_forward in (True, False):
            lanes = []
            for k, c in enumerate(cs):
                forward = first_forward == (k % 2 == 0)
                s, e = (a, b) if forward else (b, a)
                seg = np.array([[s, c], [e, c]]) if along_x else np.array([[c, s], [c, e]])
                lanes.append(seg)
            d = 0.0 if start_xy_m is None else float(np.hypot(*(lanes[0][0] - start_xy_m)))
            if d < best_d - _EPS:
                best, best_d = lanes, d
    assert best is not None
    return best


def zigzag_lanes(
    region: Rect,
    lane_spacing_m: float,
    start_xy_m: np.ndarray | tuple[float, float] | None = None,
    *,
    end_inset_m: float | None = None,
) -> np.ndarray:
    """(2k, 2) waypoints of the boustrophedon over ``region``: begin and end of each lane.

    Starts at the corner nearest ``start_xy_m`` (lower-left when None); see the module
    docstring for lane placement.
    """
    start = None if start_xy_m is None else np.asarray(start_xy_m, dtype=float).reshape(2)
    return np.concatenate(lane_segments(region, lane_spacing_m, start, end_inset_m), axis=0)


def sample_lane(seg: np.ndarray, step_m: float) -> np.ndarray:
    """Points from seg[0] to seg[1] inclusive, at most ``step_m`` apart."""
    length = float(np.hypot(*(seg[1] - seg[0])))
    n = max(1, math.ceil(length / step_m - _EPS))
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    return seg[0] + t * (seg[1] - seg[0])
