"""Waypoint following on the physics robot: reaches goals, keeps to the path, stops at walls."""

from __future__ import annotations

import math

import numpy as np
import pytest
from shapely.geometry import LineString, Point

from bullet_search.world.geometry import box_polygon, wall_polygon
from bullet_search.world.model import Box, Wall

from .helpers import make_world, reset


def follow(backend, path: np.ndarray, steps: int) -> np.ndarray:
    """Hand the same path to the backend for ``steps`` control steps; poses after each."""
    poses = [backend.poses()[0]]
    for _ in range(steps):
        backend.drive([path])
        poses.append(backend.poses()[0])
    return np.array(poses)


def test_reaches_a_goal_three_metres_away_and_stops(backend):
    reset(backend, make_world(), [(1.0, 3.0, math.pi / 2)])  # facing away from +x
    goal = np.array([[4.0, 3.0]])
    poses = follow(backend, goal, 90)
    reached = np.flatnonzero(np.hypot(*(poses[:, :2] - goal[0]).T) <= 0.06)
    assert len(reached), "never came within 6 cm of the goal"
    assert reached[0] <= 80  # 3 m at 0.5 m/s plus a quarter turn and the approach
    assert np.hypot(*(poses[-1, :2] - goal[0])) <= 0.06
    assert np.abs(backend.velocities()[0, :2]).max() < 0.01  # stopped there
    assert backend.robot_tilt_rad() < math.radians(2.0)


def test_keeps_within_the_lookahead_of_a_polyline(backend):
    reset(backend, make_world(), [(1.0, 1.0, 0.0)])
    path = np.array([[4.0, 1.0], [4.0, 4.0], [2.0, 4.0], [2.0, 2.5]])
    poses = follow(backend, path, 220)
    line = LineString([(1.0, 1.0), *map(tuple, path)])
    worst = max(line.distance(Point(x, y)) for x, y, _ in poses)
    assert worst <= backend.pursuit.lookahead_m
    assert np.hypot(*(poses[-1, :2] - path[-1])) <= 0.06


@pytest.mark.parametrize(
    "obstacle",
    [Wall((3.0, 1.0), (3.0, 5.0), 0.2), Box((3.3, 3.0), (0.6, 1.0), 0.0)],
    ids=["wall", "box"],
)
def test_does_not_penetrate_an_obstacle_in_front(backend, obstacle):
    if isinstance(obstacle, Wall):
        world, shape = make_world(walls=(obstacle,)), wall_polygon(obstacle)
    else:
        world, shape = make_world(boxes=(obstacle,)), box_polygon(obstacle)
    reset(backend, world, [(1.0, 3.0, 0.0)])
    poses = follow(backend, np.array([[5.0, 3.0]]), 70)  # goal behind the obstacle
    clearance = min(shape.distance(Point(x, y)) for x, y, _ in poses)
    # chassis radius, less the measured 3 mm of a full-speed impact (contacts are found only
    # once bodies overlap, and at 60 Hz the robot moves 8 mm per physics step)
    assert clearance >= 0.15 - 0.005
    assert clearance < 0.16  # it did drive up to the face
    final = shape.distance(Point(*backend.poses()[0, :2]))
    assert final == pytest.approx(0.15, abs=0.002)  # pushing on, it rests on the face
    assert backend.robot_tilt_rad() < math.radians(2.0)  # and stands level again
