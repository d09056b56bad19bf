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


def test_drives_a_zigzag_lane_end_without_standing_still(backend):
    """A lane end of the zigzag (two right angles 2 m apart) is driven on arcs: the robot moves
    at least 1.5 cm in every control step (a third of full speed) and stays within the
    lookahead of the path. The follower that turned in place beyond 0.8 rad stood for 3
    steps at each corner (measured here: 6 steps under 1.5 cm, arriving at step 157; now
    none, at step 153)."""
    reset(backend, make_world(), [(1.0, 1.0, 0.0)])
    path = np.array([[4.0, 1.0], [4.0, 3.0], [1.0, 3.0]])
    poses = follow(backend, path, 180)
    moved = np.hypot(*np.diff(poses[:, :2], axis=0).T)
    arrived = int(np.flatnonzero(np.hypot(*(poses[:, :2] - path[-1]).T) <= 0.3)[0])
    assert moved[:arrived].min() >= 0.015
    assert arrived <= 8.6 / 0.05  # 8 m of path: close to full speed all the way
    line = LineString([(1.0, 1.0), *map(tuple, path)])
    assert max(line.distance(Point(x, y)) for x, y, _ in poses) <= backend.pursuit.lookahead_m


@pytest.mark.parametrize("facing_rad", [-1.4, -0.6, 0.0])
def test_a_robot_facing_into_a_wall_turns_off_it_and_drives_on(backend, facing_rad):
    """Pressed against the south wall (as a robot ends up after cutting a corner), with a path
    that leaves the wall: it turns in place to face the path and drives on. Measured: arcs up
    to 80 degrees push it into the wall for good (a PRS robot stood so for half of tau), and so
    does turning in place only beyond 0.8 rad (the old rule, even facing along the wall) or
    0.5 rad: a wheel scrapes the wall and the arc turns the robot back."""
    reset(backend, make_world(), [(2.0, 0.16, facing_rad)])
    for _ in range(5):  # settle against the wall
        backend.command_velocities(np.array([[0.3, 0.0]]))
    path = np.array([[2.2, 0.3], [5.0, 0.3]])
    poses = follow(backend, path, 80)
    assert poses[-1, 0] >= 4.5  # 2.5 m along the wall in 8 s at 0.5 m/s
    wall = box_polygon(Box((4.0, -0.05), (8.0, 0.1), 0.0))
    assert min(wall.distance(Point(x, y)) for x, y, _ in poses) >= 0.15 - 0.01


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
