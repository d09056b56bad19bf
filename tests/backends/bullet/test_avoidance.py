"""The robot-robot avoidance filter (backends/bullet/avoidance.py), without a physics engine.

Robots are moved along the exact arcs of the commands the filter returns, so every distance
below is geometry, not physics.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from bullet_search.backends.bullet.avoidance import (
    KD_TREE_MIN_ROBOTS,
    AvoidanceParams,
    RobotAvoidance,
    neighbour_lists,
    unicycle_rollout,
)

DT_S = 0.1
PARAMS = AvoidanceParams(
    touch_m=0.33, keep_apart_m=0.4, max_speed_mps=0.5, max_turn_rps=2.0, dt_s=DT_S
)


def _advance(poses: np.ndarray, commands: np.ndarray) -> np.ndarray:
    """Each pose after one control step along its (v, ω) arc."""
    out = poses.copy()
    for i, (v, w) in enumerate(commands):
        out[i, :2] = unicycle_rollout(poses[i], np.array([v]), np.array([w]), np.array([DT_S]))[
            0, 0
        ]
        out[i, 2] = poses[i, 2] + w * DT_S
    return out


def _drive_towards(poses: np.ndarray, goals: np.ndarray) -> np.ndarray:
    """A plain pursuit of a fixed goal: full speed, turn proportional to the heading error."""
    commands = np.zeros((len(poses), 2))
    for i, (pose, goal) in enumerate(zip(poses, goals, strict=True)):
        if goal is None or np.hypot(*(goal - pose[:2])) < 0.05:
            continue
        err = math.atan2(goal[1] - pose[1], goal[0] - pose[0]) - pose[2]
        err = (err + math.pi) % (2 * math.pi) - math.pi
        commands[i] = (0.5 if abs(err) < 1.0 else 0.0, float(np.clip(3.0 * err, -2.0, 2.0)))
    return commands


def _min_gap(poses: np.ndarray) -> float:
    d = np.hypot(*(poses[:, None, :2] - poses[None, :, :2]).transpose(2, 0, 1))
    np.fill_diagonal(d, np.inf)
    return float(d.min())


def test_rollout_is_the_exact_arc_and_line():
    pose = np.array([1.0, 2.0, 0.0])
    got = unicycle_rollout(
        pose, np.array([1.0, 0.5]), np.array([1.0, 0.0]), np.array([math.pi / 2])
    )
    # a quarter circle of radius v/ω = 1 from heading 0 ends one radius ahead and one left
    assert got[0, 0] == pytest.approx([2.0, 3.0], abs=1e-12)
    assert got[1, 0] == pytest.approx([1.0 + 0.5 * math.pi / 2, 2.0], abs=1e-12)


def test_neighbours_from_all_pairs_and_from_the_tree_agree():
    rng = np.random.default_rng(3)
    for n in (KD_TREE_MIN_ROBOTS - 1, KD_TREE_MIN_ROBOTS + 9):
        xy = rng.uniform(0.0, 6.0, size=(n, 2))
        got = neighbour_lists(xy, 1.5)
        d = np.hypot(*(xy[:, None] - xy[None]).transpose(2, 0, 1))
        for i in range(n):
            assert sorted(got[i]) == [j for j in range(n) if j != i and d[i, j] <= 1.5]


def test_two_robots_meeting_head_on_pass_without_touching():
    poses = np.array([[0.0, 0.0, 0.0], [4.0, 0.0, math.pi]])
    goals = np.array([[4.0, 0.0], [0.0, 0.0]])
    avoid = RobotAvoidance(2, PARAMS)
    gaps = []
    for _ in range(200):
        poses = _advance(poses, avoid.filter(poses, _drive_towards(poses, goals)))
        gaps.append(_min_gap(poses))
    assert min(gaps) >= PARAMS.touch_m  # never closer than two radii and the margin
    assert np.hypot(*(poses[:, :2] - goals).T).max() < 0.1  # and both got where they drove


def test_a_robot_standing_in_the_way_is_driven_round_not_into():
    poses = np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0]])  # robot 1 stands (a meeting)
    goals = [np.array([4.0, 0.0]), None]
    avoid = RobotAvoidance(2, PARAMS)
    gaps = []
    for _ in range(200):
        commands = avoid.filter(poses, _drive_towards(poses, goals))
        assert tuple(commands[1]) == (0.0, 0.0)  # the standing robot is not commanded
        poses = _advance(poses, commands)
        gaps.append(_min_gap(poses))
    assert min(gaps) >= PARAMS.touch_m
    assert poses[1, :2] == pytest.approx([2.0, 0.0])
    assert np.hypot(*(poses[0, :2] - goals[0])) < 0.1


def test_without_a_safe_move_a_robot_turns_right_in_place_and_counts_it():
    # robot 0 faces robot 1 at 0.34 m, just outside touch_m: every forward arc closes the gap
    poses = np.array([[0.0, 0.0, 0.0], [0.34, 0.0, math.pi]])
    avoid = RobotAvoidance(2, PARAMS)
    wanted = np.array([[0.5, 0.0], [0.0, 0.0]])
    for held in (1, 2, 3):
        commands = avoid.filter(poses, wanted)
        assert tuple(commands[0]) == (0.0, -PARAMS.max_turn_rps)
        assert avoid.held_steps[0] == held
    # once it faces away, it drives on, and the count starts again
    poses[0, 2] = -math.pi / 2
    commands = avoid.filter(poses, wanted)
    assert commands[0, 0] > 0.0 and avoid.held_steps[0] == 0


def test_robots_far_apart_get_their_commands_unchanged():
    poses = np.array([[0.0, 0.0, 0.0], [10.0, 0.0, math.pi]])
    wanted = np.array([[0.5, 0.3], [0.5, -1.0]])
    assert np.array_equal(RobotAvoidance(2, PARAMS).filter(poses, wanted), wanted)


def test_a_crowd_converging_on_one_point_never_touches():
    # eight robots on a ring all drive to its centre, as PRS robots do to a rendezvous point
    angles = np.linspace(0.0, 2 * math.pi, 8, endpoint=False)
    poses = np.stack([3 * np.cos(angles), 3 * np.sin(angles), angles + math.pi], axis=1)
    goals = np.zeros((8, 2))
    avoid = RobotAvoidance(8, PARAMS)
    for _ in range(300):
        poses = _advance(poses, avoid.filter(poses, _drive_towards(poses, goals)))
        assert _min_gap(poses) >= PARAMS.touch_m - 1e-9
    assert np.hypot(*poses[:, :2].T).min() < 0.5  # someone reached the centre
