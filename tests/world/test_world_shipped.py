"""The shipped worlds have the character worlds/README.md describes."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest
from shapely.geometry import Point
from shapely.geometry import box as shapely_box

from bullet_search.world import list_worlds, load_world, rasterize_obstacles, start_poses
from bullet_search.world.geometry import labelled_obstacles, obstacle_area_fraction
from bullet_search.world.raster import inflate
from bullet_search.world.robot import ROBOT_RADIUS_M

NAMES = list_worlds()
PAPER = [n for n in NAMES if n != "open"]  # the paper's worlds; open is the calibration world


def _distance_to_boundary_m(world) -> float:
    xmin, ymin, xmax, ymax = world.start_area.bounds_m
    return min(xmin, ymin, world.width_m - xmax, world.height_m - ymax)


@pytest.mark.parametrize("name", PAPER)
def test_world_has_the_papers_character(name):
    world = load_world(name)
    assert (world.width_m, world.height_m, world.cell_m, world.shape) == (24, 30, 0.05, (600, 480))
    assert 12 <= len(world.boxes) <= 25
    assert len(world.cylinders) >= 1
    assert len(world.walls) >= 1
    assert all(0.5 <= side <= 3.0 for b in world.boxes for side in b.size_m)
    assert len({round(math.degrees(b.yaw_rad)) % 90 for b in world.boxes}) > 5  # varied yaw
    assert 0.08 <= obstacle_area_fraction(world) <= 0.15
    assert world.start_area.size_m == (2.0, 2.0)


@pytest.mark.parametrize("name", PAPER)
def test_start_area_is_clear_of_obstacles_by_half_a_metre(name):
    world = load_world(name)
    start = shapely_box(*world.start_area.bounds_m)
    for label, polygon in labelled_obstacles(world):
        assert start.distance(polygon) >= 0.5, label
    for c in world.cylinders:
        assert start.distance(Point(c.center_m)) - c.radius_m >= 0.5
    raster = rasterize_obstacles(world)
    xmin, ymin, xmax, ymax = (round(v / world.cell_m) for v in world.start_area.bounds_m)
    assert not raster[max(ymin - 10, 0) : ymax + 10, max(xmin - 10, 0) : xmax + 10].any()


@pytest.mark.parametrize("name", NAMES)
def test_free_space_is_connected(name):
    world = load_world(name)
    free = (~rasterize_obstacles(world)).astype(np.uint8)
    count, labels = cv2.connectedComponents(free, connectivity=4)
    sizes = np.bincount(labels.ravel())[1:]
    assert sizes.sum() - sizes.max() <= 4, f"{count - 1} free components"


@pytest.mark.parametrize("name", NAMES)
def test_robots_can_reach_all_free_space_from_the_start(name):
    """In configuration space (obstacles and walls grown by the robot radius) one piece holds
    the start area and practically all reachable cells."""
    world = load_world(name)
    radius_cells = math.ceil(ROBOT_RADIUS_M / world.cell_m)
    c_free = (~inflate(rasterize_obstacles(world), radius_cells, True)).astype(np.uint8)
    _, labels = cv2.connectedComponents(c_free, connectivity=4)
    cx, cy = world.start_area.center_m
    start_label = labels[int(cy / world.cell_m), int(cx / world.cell_m)]
    assert start_label != 0
    assert (labels == start_label).sum() >= 0.999 * c_free.sum()


@pytest.mark.parametrize("name", NAMES)
def test_ten_robots_fit_in_every_start_area(name):
    assert start_poses(load_world(name), 10).shape == (10, 3)


def test_world2_starts_near_a_wall_and_the_others_do_not():
    distances = {name: _distance_to_boundary_m(load_world(name)) for name in PAPER}
    assert distances["world2"] <= 1.5
    assert distances["world1"] > 1.5
    assert distances["world3"] > 1.5
    assert load_world("world1").start_area.center_m == (12.0, 15.0)  # central: even assignment


def test_worlds_differ():
    layouts = {load_world(name).boxes for name in PAPER}
    assert len(layouts) == len(PAPER)


def test_open_is_the_papers_size_with_walls_only_and_a_central_start():
    world = load_world("open")
    assert "open" in NAMES and len(PAPER) == 3
    assert (world.width_m, world.height_m, world.cell_m, world.shape) == (24, 30, 0.05, (600, 480))
    assert (world.boxes, world.cylinders, world.walls) == ((), (), ())
    assert not rasterize_obstacles(world).any()  # the boundary walls stand outside the area
    assert world.start_area.center_m == (12.0, 15.0)
    assert world.start_area.size_m == (2.0, 2.0)
