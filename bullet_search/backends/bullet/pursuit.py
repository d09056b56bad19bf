"""Waypoints -> (v, ω) for a differential-drive robot: pure pursuit, no physics engine.

The caller (navigation) removes the waypoints it counts as reached; on top of that the follower
skips the leading waypoints the robot has already passed (``passed_waypoints``), so it does not
turn back for a corner it cut, and corners are cut by at most the lookahead.
The target is the point one lookahead further along the polyline robot -> w0 -> w1 -> ...;
pure pursuit steers along the arc through it (curvature κ = 2 sin α / ℓ), at full speed
unless the turn-rate limit asks for less (v = ω_max / κ). Only a target more than
``turn_in_place_rad`` (80 degrees) off the heading is turned to in place; it slows down before
the final waypoint and stops within the goal tolerance. A body that touches an obstacle or
another robot (``touching``) turns in place until it faces the target within
``contact_turn_in_place_rad`` (0.3 rad) and slows by cos α: an arc would push it into what
it touches.

Before the final waypoint the speed is at most ``approach_gain_per_s`` times the way left: the
backend sets the gain to 1 / dt, so the robot keeps full speed until its last control step
before the goal (the wheels reach 95 % of a new rate in 0.07 s, ``docs/physics.md``). With a
gain of 2 / s it slowed over the last 0.25 m of every path: PRS's frontier explorer, which
hands out goals 0.8 m ahead, crept a third of the time (`slow` 8.4 % of A(τ); 3.8 with the
gain of 1 / dt; world1-3, N = 8, seeds 0-1, coverage 32.2 → 34.2 %). ARS's runs are the same
to the digit (it re-plans before it comes near its goals), SOS's `slow` 2.5 → 2.1.

Measured (SOS, ARS, PRS; world1-3, N = 8, seeds 0-9, bullet): the follower that turned in
place beyond 0.8 rad and slowed by cos α everywhere left the robots standing or creeping at
each lane end and path corner (SOS: `turning` 5.4 and `slow` 2.9 % of A(τ)). Arcs up to 80
degrees everywhere halved `turning` but left robots pressed against walls: a robot facing
into a wall pushed on along an arc (PRS: `idle` 0.1 → 2.2 %, one robot standing for half of
τ), hence the rule for a touching body. Its 0.3 rad: a robot pressed against a wall beside a
path that leaves the wall (``tests/backends/bullet/test_follow.py``) stays pinned there --
the wheel that sticks out of the chassis scrapes the wall -- when it turns in place only
beyond 0.8 or 0.5 rad, whichever way it faces, and drives off at 0.3. Figures:
``docs/physics.md``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PursuitParams:
    """Limits and gains of the waypoint follower (metres, seconds, radians)."""

    max_speed_mps: float
    max_turn_rps: float
    lookahead_m: float = 0.3
    goal_tolerance_m: float = 0.05
    turn_in_place_rad: float = 1.4  # 80 degrees: beyond it the pursuit arc would loop
    contact_turn_in_place_rad: float = 0.3  # touching something: face the target first
    turn_gain_per_s: float = 3.0
    approach_gain_per_s: float = 10.0  # 1 / the control step: brake in the last step only
    search_segments: int = 8


def _wrap_rad(angle: float) -> float:
    """Angle wrapped to [-π, π)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def passed_waypoints(
    pose: Sequence[float], waypoints_m: Sequence[Sequence[float]], params: PursuitParams
) -> int:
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


def lookahead_point(
    xy_m: Sequence[float], waypoints_m: Sequence[Sequence[float]], lookahead_m: float
) -> tuple[float, float]:
    """The point ``lookahead_m`` along the polyline robot -> waypoints (the last one if shorter)."""
    px, py = float(xy_m[0]), float(xy_m[1])
    left = lookahead_m
    for qx, qy in waypoints_m:
        length = math.hypot(qx - px, qy - py)
        if length >= left:
            f = left / length
            return px + f * (qx - px), py + f * (qy - py)
        left -= length
        px, py = float(qx), float(qy)
    return px, py


def _path_length_m(xy_m: Sequence[float], path_m: Sequence[Sequence[float]]) -> float:
    """Length of the polyline robot -> path."""
    total, (px, py) = 0.0, xy_m
    for qx, qy in path_m:
        total += math.hypot(qx - px, qy - py)
        px, py = qx, qy
    return total


def pursuit_command(
    pose: Sequence[float],
    waypoints_m: np.ndarray,
    params: PursuitParams,
    touching: bool = False,
) -> tuple[float, float]:
    """(v_mps, ω_rps) that take a robot at ``pose`` (x, y, yaw) along ``waypoints_m`` (k, 2).

    ``touching``: the body is in contact with an obstacle or another robot (module docstring).
    Returns (0, 0) for an empty path or once the final waypoint is within the goal tolerance.
    Always ``0 <= v <= max_speed_mps`` and ``|ω| <= max_turn_rps``.
    """
    path = np.asarray(waypoints_m, dtype=float).reshape(-1, 2).tolist()
    if not path:
        return 0.0, 0.0
    x, y, yaw = float(pose[0]), float(pose[1]), float(pose[2])
    path = path[passed_waypoints((x, y, yaw), path, params) :]
    gx, gy = path[-1]
    goal_dist_m = math.hypot(gx - x, gy - y)
    if len(path) == 1 and goal_dist_m <= params.goal_tolerance_m:
        return 0.0, 0.0
    tx, ty = lookahead_point((x, y), path, params.lookahead_m)
    dx, dy = tx - x, ty - y
    dist_m = math.hypot(dx, dy)
    if dist_m < 1e-9:
        return 0.0, 0.0
    alpha = _wrap_rad(math.atan2(dy, dx) - yaw)
    turn_max = params.max_turn_rps
    turn_in_place = params.contact_turn_in_place_rad if touching else params.turn_in_place_rad
    if abs(alpha) > turn_in_place:
        return 0.0, min(max(params.turn_gain_per_s * alpha, -turn_max), turn_max)
    v = params.max_speed_mps
    if params.approach_gain_per_s * goal_dist_m < v:  # near the goal: slow down (path >= chord)
        remaining_m = goal_dist_m if len(path) == 1 else _path_length_m((x, y), path)
        v = min(v, params.approach_gain_per_s * remaining_m)
    if touching:
        v *= math.cos(alpha)  # in contact: slow down while the heading error is still large
    curvature = 2.0 * math.sin(alpha) / dist_m
    omega = v * curvature
    if abs(omega) > turn_max:
        v = turn_max / abs(curvature)
        omega = math.copysign(turn_max, omega)
    return max(v, 0.0), omega


def wheel_rates_rps(
    v_mps: float, omega_rps: float, track_m: float, wheel_radius_m: float
) -> tuple[float, float]:
    """Differential-drive inverse kinematics: (left, right) wheel angular rates in rad/s.

    v_left = v - ω track/2, v_right = v + ω track/2 (the left wheel is on +y).
    """
    half = 0.5 * track_m * omega_rps
    return (v_mps - half) / wheel_radius_m, (v_mps + half) / wheel_radius_m
