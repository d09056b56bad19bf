"""World geometry: pure, validated data (worlds/README.md).

Coordinates are metres in the world frame: x to the right along the width, y up along the
height, origin at the lower-left corner of the search area. The search area is the rectangle
[0, width_m] x [0, height_m]; boundary walls stand just outside it. Grid cells are indexed
``[row, col]`` with ``row = floor(y / cell_m)`` and ``col = floor(x / cell_m)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

Point = tuple[float, float]


@dataclass(frozen=True)
class Box:
    """A box obstacle: centre, full size along its own axes, and yaw about z."""

    center_m: Point
    size_m: Point
    yaw_rad: float = 0.0

    def corners_m(self) -> list[Point]:
        """The four corners, counter-clockwise."""
        cx, cy = self.center_m
        hx, hy = self.size_m[0] / 2.0, self.size_m[1] / 2.0
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        local = [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
        return [(cx + c * x - s * y, cy + s * x + c * y) for x, y in local]


@dataclass(frozen=True)
class Cylinder:
    """A round obstacle (a vertical cylinder)."""

    center_m: Point
    radius_m: float


@dataclass(frozen=True)
class Wall:
    """An interior wall segment of a given thickness."""

    start_m: Point
    end_m: Point
    thickness_m: float = 0.1


@dataclass(frozen=True)
class StartArea:
    """Axis-aligned rectangle where the robots start, close together."""

    center_m: Point
    size_m: Point

    @property
    def bounds_m(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax)."""
        cx, cy = self.center_m
        hx, hy = self.size_m[0] / 2.0, self.size_m[1] / 2.0
        return (cx - hx, cy - hy, cx + hx, cy + hy)


@dataclass(frozen=True)
class World:
    """A validated world. Build it with ``bullet_search.world.load_world``."""

    name: str
    width_m: float
    height_m: float
    cell_m: float
    start_area: StartArea
    boxes: tuple[Box, ...] = ()
    cylinders: tuple[Cylinder, ...] = ()
    walls: tuple[Wall, ...] = ()
    boundary_wall_thickness_m: float = 0.2
    obstacle_height_m: float = 0.5
    description: str = ""
    source: str = field(default="", compare=False)
    start_zone: StartArea | None = None  # where the start area's centre is drawn (per seed)

    @property
    def start_bounds_m(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of every place the start area can take: the start area
        itself, or with a ``start_zone`` the zone grown by half the start area's size."""
        if self.start_zone is None:
            return self.start_area.bounds_m
        x0, y0, x1, y1 = self.start_zone.bounds_m
        hx, hy = self.start_area.size_m[0] / 2.0, self.start_area.size_m[1] / 2.0
        return (x0 - hx, y0 - hy, x1 + hx, y1 + hy)

    @property
    def cols(self) -> int:
        """Grid width in cells (the paper's w)."""
        return int(round(self.width_m / self.cell_m))

    @property
    def rows(self) -> int:
        """Grid height in cells (the paper's h)."""
        return int(round(self.height_m / self.cell_m))

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, cols) of the grid."""
        return (self.rows, self.cols)
