"""Waypoints -> (v, ω) for a differential-drive robot: pure pursuit, no physics engine.

The caller (navigation) removes the waypoints it counts as reached; on top of that the follower
skips the leading waypoints the robot has already passed (``passed_waypoints``), so it does not
turn back for a corner it cut, and corners are cut by at most the lookahead.
The target is the point one lookahead further along the polyline robot -> w0 -> w1 -> ...;
pure pursuit steers along the arc through it (curvature κ = 2 sin α / ℓ). With a large heading
error the robot turns in place; it slows down before the final waypoint and stops within
the goal tolerance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PursuitParams:
    """Limits and gains of the waypoint follower (metres, seconds, radians)."""

    max_speed_mps: float
    max_turn_rps: float
    lookahead_m: float = 0.3
    goal_tolerance_m: float = 0.05
    turn_in_place_rad: float = 0.8
    turn_gain_per_s: float = 3.0
    approach_gain_per_s: float = 2.0
    search_segments: int = 8


def _wrap_rad(angle: float) -> float:
    """Angle wrapped to [-π, π)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def passed_waypoints(pose: np.ndarray, waypoints_m: np.ndarray, params: PursuitParams) -> int:
    """How many leading waypoints a robot at ``pose`` (x, y, yaw) has passed (never the last).

    Among the first ``params.search_segments`` segments w_j -> w_j+1, the robot is on the
    latest one that it is within the lookahead of, beyond its start (projection past w_j) and
    heading along (less than 90 degrees off); w_0..w_j are then passed. A waypoint within the
    goal tolerance is passed too. The heading test keeps a path that comes back past the robot
    (out and back along a corridor) from being short-cut.
    """
    x, y, yaw = float(pose[0]), float(pose[1]), float(pose[2])
    hx, hy = math.cos(yaw), math.sin(yaw)
    n = len(waypoints_m)
    passed = 0
    for j in range(min(n - 1, params.search_segments)):
        ax, ay = waypoints_m[j]
        bx, by = waypoints_m[j + 1]
        if math.hypot(x - ax, y - ay) <= params.goal_tolerance_m:
            passed = j + 1
            continue
        sx, sy = bx - ax, by - ay
        seg2 = sx * sx + sy * sy
        along = (x - ax) * sx + (y - ay) * sy
        if seg2 == 0.0 or along <= 0.0 or hx * sx + hy * sy <= 0.0:
            continue
        t = min(along / seg2, 1.0)
        if math.hypot(x - (ax + t * sx), y - (ay + t * sy)) <= params.lookahead_m:
            passed = j + 1
    return min(passed, n - 1)


def lookahead_point(xy_m: np.ndarray, waypoints_m: np.ndarray, lookahead_m: float) -> np.ndarray:
    """The point ``lookahead_m`` along the polyline robot -> waypoints (the last one if shorter)."""
    prev = np.asarray(xy_m, dtype=float)[:2]
    left = lookahead_m
    for point in np.asarray(waypoints_m, dtype=float):
        seg = point - prev
        length = math.hypot(seg[0], seg[1])
        if length >= left:
            return prev + seg * (left / length)
        left -= length
        prev = point
    return prev.copy()


def pursuit_command(
    pose: np.ndarray, waypoints_m: np.ndarray, params: PursuitParams
) -> tuple[float, float]:
    """(v_mps, ω_rps) that take a robot at ``pose`` (x, y, yaw) along ``waypoints_m`` (k, 2).

    Returns (0, 0) for an empty path or once the final waypoint is within the goal tolerance.
    Always ``0 <= v <= max_speed_mps`` and ``|ω| <= max_turn_rps``.
    """
    path = np.asarray(waypoints_m, dtype=float).reshape(-1, 2)
    if len(path) == 0:
        return 0.0, 0.0
    xy = np.asarray(pose[:2], dtype=float)
    path = path[passed_waypoints(pose, path, params) :]
    goal = path[-1]
    goal_dist_m = math.hypot(goal[0] - xy[0], goal[1] - xy[1])
    if len(path) == 1 and goal_dist_m <= params.goal_tolerance_m:
        return 0.0, 0.0
    target = lookahead_point(xy, path, params.lookahead_m)
    dx, dy = target[0] - xy[0], target[1] - xy[1]
    dist_m = math.hypot(dx, dy)
    if dist_m < 1e-9:
        return 0.0, 0.0
    alpha = _wrap_rad(math.atan2(dy, dx) - float(pose[2]))
    if abs(alpha) > params.turn_in_place_rad:
        omega = params.turn_gain_per_s * alpha
        return 0.0, float(np.clip(omega, -params.max_turn_rps, params.max_turn_rps))
    v = params.max_speed_mps
    if params.approach_gain_per_s * goal_dist_m < v:  # near the goal: slow down (path >= chord)
        remaining_m = goal_dist_m if len(path) == 1 else _path_length_m(xy, path)
        v = min(v, params.approach_gain_per_s * remaining_m)
    v *= math.cos(alpha)  # slow down while the heading error is still large
    curvature = 2.0 * math.sin(alpha) / dist_m
    omega = v * curvature
    if abs(omega) > params.max_turn_rps:
        v = params.max_turn_rps / abs(curvature)
        omega = math.copysign(params.max_turn_rps, omega)
    return float(max(v, 0.0)), float(omega)


def _path_length_m(xy_m: np.ndarray, path_m: np.ndarray) -> float:
    """Length of the polyline robot -> path."""
    points = np.vstack([xy_m[None, :2], path_m])
    return float(np.hypot(*np.diff(points, axis=0).T).sum())


def wheel_rates_rps(
    v_mps: float, omega_rps: float, track_m: float, wheel_radius_m: float
) -> tuple[float, float]:
    """Differential-drive inverse kinematics: (left, right) wheel angular rates in rad/s.

    v_left = v - ω track/2, v_right = v + ω track/2 (the left wheel is on +y).
    """
    half = 0.5 * track_m * omega_rps
    return (v_mps - half) / wheel_radius_m, (v_mps + half) / wheel_radius_m
