"""Exact obstacle shapes as shapely polygons (worlds/README.md).

Boxes are rotated rectangles; cylinders are discs (as 64-gons for shapely, exact where it
matters: clearances and bounds); interior walls are rectangles of the wall's thickness around
the segment ``from_m -> to_m`` with *flat* ends (the rectangle ends exactly at the end points).
"""

from __future__ import annotations

import math

import shapely
from shapely.geometry import Point, Polygon

from bullet_search.world.model import Box, Cylinder, Wall, World

CIRCLE_QUAD_SEGS = 16
"""Segments per quarter circle when a cylinder is turned into a polygon (64-gon)."""


def box_polygon(box: Box) -> Polygon:
    """The box's footprint, counter-clockwise."""
    return Polygon(box.corners_m())


def cylinder_polygon(cylinder: Cylinder) -> Polygon:
    """The cylinder's footprint as a regular 64-gon inscribed in the circle."""
    return Point(cylinder.center_m).buffer(cylinder.radius_m, quad_segs=CIRCLE_QUAD_SEGS)


def wall_corners_m(wall: Wall) -> list[tuple[float, float]]:
    """The four corners of a wall's rectangle (flat ends), counter-clockwise."""
    (x0, y0), (x1, y1) = wall.start_m, wall.end_m
    length = math.hypot(x1 - x0, y1 - y0)
    if length == 0.0:
        raise ValueError("a wall needs two distinct end points")
    half = wall.thickness_m / 2.0
    nx, ny = -(y1 - y0) / length * half, (x1 - x0) / length * half
    return [(x0 - nx, y0 - ny), (x1 - nx, y1 - ny), (x1 + nx, y1 + ny), (x0 + nx, y0 + ny)]


def wall_polygon(wall: Wall) -> Polygon:
    """The wall's footprint: a thick rectangle around its segment."""
    return Polygon(wall_corners_m(wall))


def labelled_obstacles(world: World) -> list[tuple[str, Polygon]]:
    """Every obstacle's polygon with the label a world file uses for it (``boxes[2]``)."""
    labelled: list[tuple[str, Polygon]] = []
    labelled += [(f"boxes[{i}]", box_polygon(b)) for i, b in enumerate(world.boxes)]
    labelled += [(f"cylinders[{i}]", cylinder_polygon(c)) for i, c in enumerate(world.cylinders)]
    labelled += [(f"walls[{i}]", wall_polygon(w)) for i, w in enumerate(world.walls)]
    return labelled


def obstacle_union(world: World) -> shapely.Geometry:
    """All obstacles as one geometry (empty when there are none)."""
    return shapely.union_all([p for _, p in labelled_obstacles(world)])


def obstacle_area_fraction(world: World) -> float:
    """Share of the search area covered by obstacles (overlaps counted once)."""
    return float(obstacle_union(world).area) / (world.width_m * world.height_m)
