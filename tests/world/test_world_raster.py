"""Rasterisation rule on shapes with known cell extent, polygons, and inflation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from shapely.geometry import Point

from bullet_search.world.model import Box, Cylinder, StartArea, Wall, World
from bullet_search.world.raster import disk_kernel, inflate, obstacle_polygons, rasterize_obstacles


def _world(**obstacles) -> World:
    """A 10 m x 8 m world with 0.05 m cells (200 cols, 160 rows)."""
    return World(
        name="t",
        width_m=10.0,
        height_m=8.0,
        cell_m=0.05,
        start_area=StartArea(center_m=(8.0, 6.0), size_m=(1.0, 1.0)),
        **obstacles,
    )


def _extent(mask: np.ndarray) -> tuple[int, int, int, int]:
    """(row_min, row_max, col_min, col_max) of the True cells."""
    rows, cols = np.nonzero(mask)
    return rows.min(), rows.max(), cols.min(), cols.max()


def test_empty_world_rasterises_to_all_free():
    raster = rasterize_obstacles(_world())
    assert raster.shape == (160, 200) and raster.dtype == bool and not raster.any()


def test_axis_aligned_box_between_cell_centres_occupies_the_cells_it_overlaps():
    # x 1.04..1.96: overlaps cells 20..39 (cell 20 is [1.00, 1.05)); y 2.02..2.98: rows 40..59
    box = Box(center_m=(1.5, 2.5), size_m=(0.92, 0.96))
    raster = rasterize_obstacles(_world(boxes=(box,)))
    assert _extent(raster) == (40, 59, 20, 39)
    assert raster.sum() == 20 * 20  # a full rectangle, no holes


def test_box_on_cell_boundaries_follows_the_floor_index_rule():
    # x 1.0..2.0 closed: floor(1.0/0.05) = 20 .. floor(2.0/0.05) = 40, same along y
    box = Box(center_m=(1.5, 3.5), size_m=(1.0, 1.0))
    raster = rasterize_obstacles(_world(boxes=(box,)))
    assert _extent(raster) == (60, 80, 20, 40)
    assert raster.sum() == 21 * 21


def test_row_index_grows_with_y():
    box = Box(center_m=(0.5, 7.5), size_m=(0.4, 0.4))  # near the top of the world
    rows, _ = np.nonzero(rasterize_obstacles(_world(boxes=(box,))))
    assert rows.min() >= 140


def test_rotated_box_covers_every_cell_whose_centre_is_inside():
    box = Box(center_m=(5.0, 4.0), size_m=(2.0, 0.6), yaw_rad=math.radians(30))
    raster = rasterize_obstacles(_world(boxes=(box,)))
    polygon = obstacle_polygons(_world(boxes=(box,)))[0]
    rows, cols = np.mgrid[0:160, 0:200]
    centres_x, centres_y = (cols + 0.5) * 0.05, (rows + 0.5) * 0.05
    # centres clearly inside (1/100 cell away from the edge) must be occupied
    inside = np.vectorize(lambda x, y: polygon.buffer(-0.0005).contains(Point(x, y)))
    sub = (slice(50, 110), slice(60, 140))
    assert raster[sub][inside(centres_x[sub], centres_y[sub])].all()
    # nothing further than one cell from the box is occupied
    far = np.vectorize(lambda x, y: polygon.distance(Point(x, y)) > 0.05 * 0.75)
    assert not raster[sub][far(centres_x[sub], centres_y[sub])].any()
    assert not raster[:50].any() and not raster[110:].any()
    assert abs(raster.sum() * 0.0025 - 1.2) < 0.25  # area about 2 x 0.6 m


def test_cylinder_disc():
    cylinder = Cylinder(center_m=(5.025, 4.025), radius_m=0.5)  # centre of cell (80, 100)
    raster = rasterize_obstacles(_world(cylinders=(cylinder,)))
    assert raster[80, 100] and raster[80, 109] and raster[89, 100]  # 0.45 m from the centre
    assert not raster[80, 112] and not raster[92, 100]  # 0.6 m away
    assert abs(raster.sum() - math.pi * 10**2) < 0.15 * math.pi * 10**2


def test_wall_is_a_thick_rectangle_with_flat_ends():
    wall = Wall(start_m=(2.0, 1.025), end_m=(4.0, 1.025), thickness_m=0.1)  # y 0.975..1.075
    raster = rasterize_obstacles(_world(walls=(wall,)))
    assert _extent(raster) == (19, 21, 40, 80)
    [polygon] = obstacle_polygons(_world(walls=(wall,)))
    assert polygon.bounds == pytest.approx((2.0, 0.975, 4.0, 1.075))
    assert polygon.area == pytest.approx(0.2)


def test_overlapping_boxes_fill_their_union():
    a = Box(center_m=(3.0, 3.0), size_m=(1.0, 1.0))
    b = Box(center_m=(3.5, 3.5), size_m=(1.0, 1.0))
    raster = rasterize_obstacles(_world(boxes=(a, b)))
    assert raster[int(3.25 / 0.05), int(3.25 / 0.05)]  # inside both: not a hole


def test_obstacle_polygons_order_and_areas():
    world = _world(
        boxes=(Box(center_m=(2, 2), size_m=(1.0, 2.0), yaw_rad=0.7),),
        cylinders=(Cylinder(center_m=(5, 5), radius_m=1.0),),
        walls=(Wall(start_m=(7, 1), end_m=(7, 4), thickness_m=0.2),),
    )
    areas = [p.area for p in obstacle_polygons(world)]
    assert areas == pytest.approx([2.0, math.pi, 0.6], rel=0.01)


def test_disk_kernel_is_the_digital_disk():
    kernel = disk_kernel(2)
    assert kernel.shape == (5, 5)
    assert kernel.sum() == 13  # i^2 + j^2 <= 4
    assert kernel[0, 2] and not kernel[0, 1]


def test_inflate_grows_a_point_into_a_disk():
    grid = np.zeros((21, 21), dtype=bool)
    grid[10, 10] = True
    grown = inflate(grid, 3)
    rows, cols = np.mgrid[0:21, 0:21]
    assert np.array_equal(grown, (rows - 10) ** 2 + (cols - 10) ** 2 <= 9)
    assert np.array_equal(inflate(grid, 0), grid)


def test_inflate_border_option():
    grid = np.zeros((10, 12), dtype=bool)
    assert not inflate(grid, 2).any()
    grown = inflate(grid, 2, border_is_obstacle=True)
    assert grown[:2].all() and grown[-2:].all() and grown[:, :2].all() and grown[:, -2:].all()
    assert not grown[2:-2, 2:-2].any()


def test_inflate_rejects_negative_radius():
    with pytest.raises(ValueError):
        inflate(np.zeros((3, 3), dtype=bool), -1)


def test_inflate_by_one_cell_grows_a_point_into_the_radius_one_disk():
    grid = np.zeros((5, 5), dtype=bool)
    grid[2, 2] = True
    grown = inflate(grid, 1)
    np.testing.assert_array_equal(grown[1:4, 1:4], disk_kernel(1).astype(bool))
    assert grown.sum() == disk_kernel(1).sum() > 1
    with pytest.raises(ValueError, match="radius_cells must be >= 0, got -1"):
        inflate(grid, -1)
