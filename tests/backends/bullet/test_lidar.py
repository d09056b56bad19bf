"""The lidar on known geometry: hits on faces, occlusion, full-range area, ray batching."""

from __future__ import annotations

import math

import numpy as np
import pytest
from shapely.geometry import Point

from bullet_search.backends.bullet.lidar import BatchedLidar, min_beams
from bullet_search.errors import InputError
from bullet_search.world.geometry import box_polygon
from bullet_search.world.model import Box, Cylinder, Wall

from .helpers import make_world, reset

CELL = 0.05


def hit_points(backend, robot: int = 0) -> np.ndarray:
    scan = backend.lidar.scan(backend.poses())
    return scan.ends_xy_m[robot][scan.hits[robot]]


def test_box_face_is_occupied_and_occludes_what_is_behind(backend):
    box = Box((4.0, 3.0), (1.0, 2.0), 0.0)  # near face at x = 3.5, y in [2, 4]
    reset(backend, make_world(boxes=(box,)), [(2.8, 3.0, 0.0)])  # 0.7 m in front of it
    (fp,) = backend.sense()
    rows, cols = np.nonzero(fp.occupied)
    rows, cols = rows + fp.row0, cols + fp.col0
    face_col = round(3.5 / CELL)  # 70, the box's first column
    half_chord = math.sqrt(1.0 - 0.7**2)
    assert len(cols) >= 20
    assert np.all(np.abs(cols - face_col) <= 1)
    assert rows.min() >= math.floor((3.0 - half_chord) / CELL) - 1
    assert rows.max() <= math.floor((3.0 + half_chord) / CELL) + 1
    free_rows, free_cols = np.nonzero(fp.free)
    assert np.all(free_cols + fp.col0 < face_col + 1)  # nothing at or behind the face is free
    assert fp.free[round(3.0 / CELL) - fp.row0, round(3.4 / CELL) - fp.col0]  # just in front is
    assert not (fp.free & fp.occupied).any()


def test_unobstructed_footprint_is_pi_r_squared(backend):
    reset(backend, make_world(), [(4.0, 3.0, 0.3)])
    (fp,) = backend.sense()
    assert not fp.occupied.any()
    assert fp.free.sum() == pytest.approx(math.pi * (1.0 / CELL) ** 2, rel=0.03)
    assert fp.free.sum() == pytest.approx(math.pi * (1.0 / CELL) ** 2, rel=0.01)  # measured
    assert fp.free[round(3.0 / CELL) - fp.row0, round(4.0 / CELL) - fp.col0]  # under the robot


def test_hits_lie_on_a_yawed_box(backend):
    box = Box((4.0, 3.0), (0.6, 0.8), 0.5)
    reset(backend, make_world(boxes=(box,)), [(3.2, 3.1, 0.0)])
    boundary = box_polygon(box).exterior
    points = hit_points(backend)
    assert len(points) >= 20
    assert max(boundary.distance(Point(p)) for p in points) < 1e-3


def test_cylinder_is_round_not_a_hull(backend):
    reset(backend, make_world(cylinders=(Cylinder((4.0, 3.0), 0.4),)), [(3.0, 3.0, 0.0)])
    points = hit_points(backend)
    radius = np.hypot(points[:, 0] - 4.0, points[:, 1] - 3.0)
    assert len(points) >= 15  # the beams within asin(0.4 / 1.0) = 23.6 degrees of +x
    assert np.abs(radius - 0.4).max() < 1e-3


def test_boundary_and_interior_walls_stop_beams(backend):
    wall = Wall((4.0, 1.0), (4.0, 5.0), 0.2)  # faces at x = 3.9 and 4.1
    reset(backend, make_world(walls=(wall,)), [(0.5, 3.0, 0.0), (3.4, 3.0, 0.0)])
    scan = backend.lidar.scan(backend.poses())
    back = backend.lidar.beams // 2  # the beam pointing at -x
    assert scan.hits[0, back] and scan.ends_xy_m[0, back] == pytest.approx([0.0, 3.0], abs=1e-3)
    assert scan.hits[1, 0] and scan.ends_xy_m[1, 0] == pytest.approx([3.9, 3.0], abs=1e-3)


def test_robots_do_not_occlude_each_other(backend):
    reset(backend, make_world(), [(3.0, 3.0, 0.0), (3.6, 3.0, math.pi)])
    scan = backend.lidar.scan(backend.poses())
    assert not scan.hits.any()  # the lidar scans above every robot body


def test_more_rays_than_one_batch_are_split(backend):
    reset(backend, make_world(boxes=(Box((4.0, 3.0), (1.0, 2.0), 0.0),)), [(1.0, 1.0, 0.0)])
    lidar = BatchedLidar(backend.client, beams=8, range_m=1.0, start_radius_m=0.0, height_m=0.25)
    n = 20000
    starts = np.tile([2.8, 3.0, 0.25], (n, 1))
    ends = np.tile([3.8, 3.0, 0.25], (n, 1))
    starts[:, 1] += np.linspace(-0.5, 0.5, n)
    ends[:, 1] = starts[:, 1]
    fraction = lidar._cast(starts, ends)
    assert fraction.shape == (n,)
    assert fraction == pytest.approx(np.full(n, 0.7), abs=1e-4)  # the last ray too


def test_too_few_beams_is_an_input_error(backend):
    assert min_beams(1.0, CELL) == 126  # 2π r / 126 < 5 cm <= 2π r / 125
    assert 2 * math.pi / 126 < CELL <= 2 * math.pi / 125
    with pytest.raises(InputError, match="lidar_beams 120"):
        reset(backend, make_world(), [(1.0, 1.0, 0.0)], lidar_beams=120)
