"""Region shapes: dimensions from an area and an aspect, and a robot's initial region.

Algorithm 3, line 4: the initial region has the area of eq. 7 with the whole budget and contains
the robot's start; regions' short sides are whole numbers of zigzag lanes (2r) when asked.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from bullet_search.strategies.sos.formulas import _check_positive
from bullet_search.strategies.sos.region import Region

_EPS = 1e-9


def region_dims_m(
    area_m2: float, aspect: float = 1.0, lane_spacing_m: float | None = None
) -> tuple[float, float]:
    """(long_m, short_m) of a rectangle of the given area and aspect = long / short >= 1.

    With ``lane_spacing_m`` the short side is rounded *down* to a whole number of lanes (at
    least one), so a zigzag covers it with no partial lane; the long side keeps the area.
    """
    _check_positive(area_m2=area_m2, aspect=aspect)
    if aspect < 1.0:
        raise ValueError(f"aspect must be >= 1 (long / short), got {aspect!r}")
    short = math.sqrt(area_m2 / aspect)
    if lane_spacing_m is not None:
        _check_positive(lane_spacing_m=lane_spacing_m)
        short = max(1, math.floor(short / lane_spacing_m + _EPS)) * lane_spacing_m
    long = area_m2 / short
    return (max(long, short), min(long, short))


def initial_region(
    start_xy_m: Sequence[float] | np.ndarray,
    area_m2: float,
    heading_rad: float | None = None,
    *,
    aspect: float = 1.0,
    lane_spacing_m: float | None = None,
    start_inset_m: float = 0.0,
    owner: int | None = None,
    assigned_step: int | None = 0,
) -> Region:
    """A robot's first exploration region (Algorithm 3, line 4): area A(tau - t), contains start.

    Shape: ``aspect`` = long / short (default 1, a square), the short side rounded down to a
    whole number of lanes when ``lane_spacing_m`` is given (see ``region_dims_m``). The long side
    runs along x, or along y when the heading points more along y than x.

    Where the start sits: without a heading the region is centred on the start. With a heading
    the region lies *ahead* of the robot: the start is where the ray from the centre backwards
    (-heading) leaves the rectangle, moved ``start_inset_m`` inwards -- the middle of the rear
    edge for an axis heading, the rear corner for a diagonal heading of a square. Robots that
    start close together with different headings thus get regions that fan out.
    """
    long, short = region_dims_m(area_m2, aspect, lane_spacing_m)
    sx, sy = float(start_xy_m[0]), float(start_xy_m[1])
    if heading_rad is None:
        width, height = long, short
        cx, cy = sx, sy
    else:
        ux, uy = math.cos(heading_rad), math.sin(heading_rad)
        width, height = (short, long) if abs(uy) > abs(ux) else (long, short)
        hx, hy = width / 2.0, height / 2.0
        reach = min(
            hx / abs(ux) if abs(ux) > _EPS else math.inf,
            hy / abs(uy) if abs(uy) > _EPS else math.inf,
        )
        back = reach - min(max(start_inset_m, 0.0), reach)
        cx, cy = sx + back * ux, sy + back * uy
    return Region(cx - width / 2.0, cy - height / 2.0, width, height, owner, assigned_step)
