"""Obstacles on the grid (worlds/README.md, docs/metrics.md): polygons, rasterisation, inflation.

Rasterisation rule (OpenCV's, kept on purpose because it errs on the safe side): a cell is
occupied when its centre lies inside an obstacle **or** OpenCV's 8-connected outline of the
obstacle passes through it. Shapes are drawn with ``cv2.fillPoly`` / ``cv2.circle`` with 8 bits of
sub-pixel ``shift`` (1/256 cell). For an axis-aligned edge this is exact: the half-open cell
``[c*cell_m, (c+1)*cell_m)`` is occupied iff it contains a point of the closed obstacle (so a box
spanning x = 1.0..2.0 m with 0.05 m cells occupies columns 20..40, consistent with
``col = floor(x / cell_m)``). For slanted edges the result lies between "centre inside" and
"any overlap". The boundary walls stand outside the search area and are not in the raster.
"""

from __future__ import annotations

import cv2
import numpy as np
from shapely.geometry import Polygon

from bullet_search.world.geometry import labelled_obstacles, wall_corners_m
from bullet_search.world.model import World

SHIFT_BITS = 8
_SCALE = 1 << SHIFT_BITS


def obstacle_polygons(world: World) -> list[Polygon]:
    """Boxes, cylinders (64-gons) and interior walls (thick rectangles) as shapely polygons."""
    return [polygon for _, polygon in labelled_obstacles(world)]


def _to_fixed(points_m: np.ndarray, cell_m: float) -> np.ndarray:
    """Metres -> OpenCV fixed-point pixel coordinates (pixel (c, r) has its centre at c, r)."""
    return np.round((np.asarray(points_m, dtype=float) / cell_m - 0.5) * _SCALE).astype(np.int32)


def rasterize_obstacles(world: World) -> np.ndarray:
    """Boolean grid of shape ``world.shape``, True where an obstacle is (rule in module doc)."""
    image = np.zeros(world.shape, dtype=np.uint8)
    polygons = [np.asarray(b.corners_m()) for b in world.boxes]
    polygons += [np.asarray(wall_corners_m(w)) for w in world.walls]
    for polygon in polygons:  # one call each: fillPoly would cut overlaps out as holes
        fixed = _to_fixed(polygon, world.cell_m)
        cv2.fillPoly(image, [fixed], 1, lineType=cv2.LINE_8, shift=SHIFT_BITS)
    for c in world.cylinders:
        cx, cy = _to_fixed(np.asarray(c.center_m), world.cell_m)
        radius = int(round(c.radius_m / world.cell_m * _SCALE))
        cv2.circle(image, (int(cx), int(cy)), radius, 1, -1, cv2.LINE_8, SHIFT_BITS)
    return image.astype(bool)


def disk_kernel(radius_cells: int) -> np.ndarray:
    """A (2r+1)-square uint8 kernel, 1 where i^2 + j^2 <= r^2 (an exact digital disk)."""
    offsets = np.arange(-radius_cells, radius_cells + 1)
    return (offsets[:, None] ** 2 + offsets[None, :] ** 2 <= radius_cells**2).astype(np.uint8)


def inflate(
    occupied: np.ndarray, radius_cells: int, border_is_obstacle: bool = False
) -> np.ndarray:
    """Grow obstacles by a disk of ``radius_cells`` (configuration space for a round robot).

    With ``border_is_obstacle`` the cells outside the grid count as occupied, so the result
    also keeps ``radius_cells`` away from the world's edge (its boundary walls).
    """
    if radius_cells < 0:
        raise ValueError(f"radius_cells must be >= 0, got {radius_cells}")
    grid = np.asarray(occupied, dtype=bool)
    if radius_cells == 0:
        return grid.copy()
    border = 1 if border_is_obstacle else 0
    dilated = cv2.dilate(
        grid.astype(np.uint8),
        disk_kernel(radius_cells),
        borderType=cv2.BORDER_CONSTANT,
        borderValue=border,
    )
    return dilated.astype(bool)
