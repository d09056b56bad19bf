"""Pure pursuit and differential-drive kinematics (no physics engine)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from bullet_search.backends.bullet.pursuit import (
    PursuitParams,
    lookahead_point,
    passed_waypoints,
    pursuit_command,
    wheel_rates_rps,
)

PARAMS = PursuitParams(max_speed_mps=0.5, max_turn_rps=2.0)


def test_wheel_rates_follow_the_kinematics():
    assert wheel_rates_rps(0.5, 0.0, 0.32, 0.04) == pytest.approx((12.5, 12.5))
    left, right = wheel_rates_rps(0.0, 1.0, 0.32, 0.04)
    assert (left, right) == pytest.approx((-4.0, 4.0))  # left wheel on +y runs backwards
    left, right = wheel_rates_rps(0.3, 0.5, 0.32, 0.04)
    assert 0.04 * (left + right) / 2 == pytest.approx(0.3)
    assert 0.04 * (right - left) / 0.32 == pytest.approx(0.5)


def test_straight_ahead_is_full_speed_without_turning():
    v, omega = pursuit_command(np.array([0.0, 0.0, 0.0]), np.array([[3.0, 0.0]]), PARAMS)
    assert v == pytest.approx(0.5)
    assert omega == pytest.approx(0.0)


def test_target_to_the_left_turns_left_on_the_pure_pursuit_arc():
    pose = np.array([0.0, 0.0, 0.0])
    v, omega = pursuit_command(pose, np.array([[3.0, 0.2]]), PARAMS)
    target = lookahead_point(pose[:2], np.array([[3.0, 0.2]]), PARAMS.lookahead_m)
    alpha = math.atan2(target[1], target[0])
    assert omega > 0.0
    assert omega / v == pytest.approx(2.0 * math.sin(alpha) / PARAMS.lookahead_m)


def test_large_heading_error_turns_in_place_towards_the_goal():
    v, omega = pursuit_command(np.array([0.0, 0.0, 0.0]), np.array([[0.0, -3.0]]), PARAMS)
    assert v == 0.0
    assert omega == pytest.approx(-2.0)  # saturated, turning right (clockwise)
    v, omega = pursuit_command(np.array([0.0, 0.0, 0.0]), np.array([[-3.0, 0.01]]), PARAMS)
    assert v == 0.0 and omega == pytest.approx(2.0)


def test_an_arc_within_the_turn_rate_is_driven_at_full_speed():
    # target 0.2 m off a 3 m line: kappa * v_max is far below 2 rad/s, so no slowing down
    v, omega = pursuit_command(np.array([0.0, 0.0, 0.0]), np.array([[3.0, 0.2]]), PARAMS)
    assert v == pytest.approx(PARAMS.max_speed_mps)
    assert 0.0 < omega < PARAMS.max_turn_rps


@pytest.mark.parametrize("alpha", [0.5, 1.0, 1.3])
def test_a_sharp_target_is_driven_to_on_the_tightest_arc_not_in_place(alpha):
    """Up to 80 degrees off the heading the robot keeps moving on the pure-pursuit arc (kappa =
    2 sin a / l): at full speed, or at v = omega_max / kappa where the turn rate limits it."""
    far = 3.0 * np.array([[math.cos(alpha), math.sin(alpha)]])
    v, omega = pursuit_command(np.array([0.0, 0.0, 0.0]), far, PARAMS)
    kappa = 2.0 * math.sin(alpha) / PARAMS.lookahead_m
    assert v == pytest.approx(min(PARAMS.max_speed_mps, PARAMS.max_turn_rps / kappa))
    assert omega == pytest.approx(min(PARAMS.max_speed_mps * kappa, PARAMS.max_turn_rps))
    assert v > 0.2


def test_beyond_eighty_degrees_the_robot_turns_in_place():
    alpha = PARAMS.turn_in_place_rad + 0.02
    v, omega = pursuit_command(
        np.array([0.0, 0.0, 0.0]), np.array([[3 * math.cos(alpha), -3 * math.sin(alpha)]]), PARAMS
    )
    assert v == 0.0 and omega == pytest.approx(-PARAMS.max_turn_rps)
    assert PARAMS.turn_in_place_rad == pytest.approx(math.radians(80.0), abs=0.01)


def test_a_touching_body_turns_in_place_beyond_0_3_rad_and_slows_by_cos_alpha():
    far = np.array([[3 * math.cos(0.5), 3 * math.sin(0.5)]])  # 0.5 rad off: an arc when free
    assert pursuit_command(np.array([0.0, 0.0, 0.0]), far, PARAMS)[0] > 0.2
    v, omega = pursuit_command(np.array([0.0, 0.0, 0.0]), far, PARAMS, touching=True)
    assert v == 0.0 and omega == pytest.approx(PARAMS.turn_gain_per_s * 0.5)
    near = np.array([[3 * math.cos(0.25), 3 * math.sin(0.25)]])
    v_free, _ = pursuit_command(np.array([0.0, 0.0, 0.0]), near, PARAMS)
    v_touch, _ = pursuit_command(np.array([0.0, 0.0, 0.0]), near, PARAMS, touching=True)
    assert v_touch == pytest.approx(v_free * math.cos(0.25))


def test_stops_within_tolerance_and_slows_before_the_goal():
    goal = np.array([[1.0, 0.0]])
    assert pursuit_command(np.array([0.97, 0.0, 0.0]), goal, PARAMS) == (0.0, 0.0)
    v_near, _ = pursuit_command(
        np.array([0.97, 0.0, 0.0]), goal, replace(PARAMS, goal_tolerance_m=0.02)
    )
    assert v_near == pytest.approx(PARAMS.approach_gain_per_s * 0.03)  # 0.3 m/s: there in 0.1 s
    v_step, _ = pursuit_command(np.array([0.95, 0.0, 0.0]), goal, PARAMS)
    assert v_step == pytest.approx(PARAMS.max_speed_mps)  # one full step away: no slowing yet
    assert pursuit_command(np.array([0.0, 0.0, 0.0]), np.zeros((0, 2)), PARAMS) == (0.0, 0.0)


def test_limits_hold_for_any_pose_and_path():
    rng = np.random.default_rng(5)
    for _ in range(300):
        pose = np.array([*rng.uniform(-3, 3, 2), rng.uniform(-4, 4)])
        path = rng.uniform(-3, 3, (int(rng.integers(1, 5)), 2))
        v, omega = pursuit_command(pose, path, PARAMS)
        assert 0.0 <= v <= PARAMS.max_speed_mps + 1e-12
        assert abs(omega) <= PARAMS.max_turn_rps + 1e-12


def test_passed_waypoints_skips_only_corners_behind_the_robot():
    path = np.array([[1.0, 0.0], [1.0, 2.0], [3.0, 2.0]])
    east, north = 0.0, math.pi / 2
    # approaching the corner: nothing passed yet
    assert passed_waypoints(np.array([0.5, 0.0, east]), path, PARAMS) == 0
    # beyond the corner, close to the next segment and heading along it: passed
    assert passed_waypoints(np.array([1.05, 0.2, north]), path, PARAMS) == 1
    # the same place facing back the way it came: not passed
    assert passed_waypoints(np.array([1.05, 0.2, -north]), path, PARAMS) == 0
    # far from the next segment although "beyond" the perpendicular: not passed
    assert passed_waypoints(np.array([-1.0, 1.0, north]), path, PARAMS) == 0
    # well along the second leg (the first leg far behind): both corners passed, not the goal
    assert passed_waypoints(np.array([2.0, 2.1, east]), path, PARAMS) == 2
    assert passed_waypoints(np.array([3.0, 2.0, east]), path, PARAMS) == 2
    # at the goal but far from the first leg and facing back along the last: start over
    assert passed_waypoints(np.array([3.0, 2.0, math.pi]), path, PARAMS) == 0


def test_out_and_back_path_is_not_short_cut():
    path = np.array([[3.0, 0.0], [3.0, 0.1], [0.0, 0.1]])  # out along y = 0, back along y = 0.1
    assert passed_waypoints(np.array([1.0, 0.0, 0.0]), path, PARAMS) == 0
    v, omega = pursuit_command(np.array([1.0, 0.0, 0.0]), path, PARAMS)
    assert v == pytest.approx(0.5) and abs(omega) < 0.1  # keeps going out


def test_lookahead_point_walks_along_the_polyline():
    path = np.array([[0.1, 0.0], [0.1, 1.0]])
    point = lookahead_point(np.array([0.0, 0.0]), path, 0.3)
    assert point == pytest.approx([0.1, 0.2])
    assert lookahead_point(np.array([0.0, 0.0]), np.array([[0.1, 0.0]]), 0.3) == pytest.approx(
        [0.1, 0.0]
    )
