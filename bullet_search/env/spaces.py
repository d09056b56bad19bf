"""Observation and action spaces of the env, and the conversions to and from the simulation.

Observation of robot i (a ``gymnasium.spaces.Dict``; docs/env.md has the table):

- ``pose`` float32 (3,): x_m, y_m in the world rectangle, yaw_rad in [-π, π].
- ``steps_left`` int64 (1,): control steps until this episode ends (τ, or the ``steps`` cap).
- ``time_left`` float32 (1,): (τ - t) / τ, the fraction of the paper's budget τ left.
- ``map`` uint8 (C, S, S): a crop of robot i's own occupancy map, S = ``crop_cells`` pixels of
  ``crop_scale`` x ``crop_scale`` cells (a fixed pixel grid from the world's origin), centred
  on the pixel holding the robot, rows along +y like the map. Channel 0: 0 unknown, 1 free,
  2 occupied (a pixel is the "worst" of its cells: occupied > unknown > free; outside the
  world is occupied; ``bullet_search.env.crops``). Channel 1 with ``covered_channel``: 1
  where a cell of the pixel is credited to robot i (its coverage, the reward's cells).
- ``meeting`` int8 (N,): 1 for the other members of the meeting robot i stands in now.
- ``meeting_steps_left`` int64 (1,): steps until robot i is free again (0 when not meeting).
- ``neighbours`` int8 (N,): 1 for the other robots within communication range now.
- ``action_mask`` int8 (n_headings + 1,) (heading mode, ``action_mask=True``): 1 for the
  actions the simulator will carry out: all of them, or only "stay" (the last) while the
  robot stands in a meeting (PettingZoo's convention; also in the infos).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium import spaces

from bullet_search.maps.cells import OCCUPIED
from bullet_search.strategies.base import Action, FollowPath, Idle

# XOR 1 maps the cell states to their "badness" order and back (an involution):
# free 1 -> 0 < unknown 0 -> 1 < occupied 2 -> 3


def observation_space(
    width_m: float,
    height_m: float,
    n_robots: int,
    steps_total: int,
    meeting_steps: int,
    crop_cells: int,
    covered_channel: bool,
    n_actions: int | None = None,
) -> spaces.Dict:
    """The Dict space of one robot's observation (``n_actions``: with an action mask)."""
    channels = 2 if covered_channel else 1
    high_map = np.full((channels, crop_cells, crop_cells), OCCUPIED, dtype=np.uint8)
    if covered_channel:
        high_map[1] = 1
    pi = np.float32(math.pi)
    mask = {} if n_actions is None else {"action_mask": spaces.MultiBinary(n_actions)}
    return spaces.Dict(
        {
            "pose": spaces.Box(
                low=np.array([0.0, 0.0, -pi], dtype=np.float32),
                high=np.array([width_m, height_m, pi], dtype=np.float32),
                dtype=np.float32,
            ),
            "steps_left": spaces.Box(0, steps_total, shape=(1,), dtype=np.int64),
            "time_left": spaces.Box(0.0, 1.0, shape=(1,), dtype=np.float32),
            "map": spaces.Box(np.zeros_like(high_map), high_map, dtype=np.uint8),
            "meeting": spaces.MultiBinary(n_robots),
            "meeting_steps_left": spaces.Box(0, meeting_steps, shape=(1,), dtype=np.int64),
            "neighbours": spaces.MultiBinary(n_robots),
            **mask,
        }
    )


def pose_values(pose: np.ndarray, width_m: float, height_m: float) -> tuple[float, float, float]:
    """x, y clipped to the world, yaw wrapped to [-π, π] (the ``pose`` observation's values).

    Rounding to float32 is monotonic, so values within these float64 bounds stay within the
    float32 bounds of the space.
    """
    x, y, yaw = pose.tolist()
    if not (0.0 <= x <= width_m and 0.0 <= y <= height_m and -math.pi <= yaw <= math.pi):
        x, y = min(max(x, 0.0), width_m), min(max(y, 0.0), height_m)
        yaw = math.remainder(yaw, 2.0 * math.pi)
    return x, y, yaw


def pose_observation(pose: np.ndarray, width_m: float, height_m: float) -> np.ndarray:
    """The ``pose`` observation: ``pose_values`` as float32."""
    return np.array(pose_values(pose, width_m, height_m), dtype=np.float32)


def action_space(mode: str, n_headings: int, max_speed_mps: float, max_turn_rps: float) -> Any:
    """Heading mode: Discrete(n_headings + 1), the last action stays. Velocity: Box (v, ω)."""
    if mode == "heading":
        return spaces.Discrete(n_headings + 1)
    return spaces.Box(
        low=np.array([0.0, -max_turn_rps], dtype=np.float32),
        high=np.array([max_speed_mps, max_turn_rps], dtype=np.float32),
        dtype=np.float32,
    )


class ActionConverter:
    """Turns an action of the space into the ``FollowPath``/``Idle`` a strategy would emit."""

    def __init__(
        self,
        mode: str,
        n_headings: int,
        waypoint_m: float,
        horizon_s: float,
        width_m: float,
        height_m: float,
        margin_m: float,
    ) -> None:
        self.mode = mode
        self.n_headings = n_headings
        self.waypoint_m = waypoint_m
        self.horizon_s = horizon_s
        self.low = np.array([margin_m, margin_m])
        self.high = np.array([width_m - margin_m, height_m - margin_m])
        self._box = (margin_m, width_m - margin_m, margin_m, height_m - margin_m)
        angles = 2.0 * np.pi * np.arange(n_headings) / n_headings
        self.unit = np.stack([np.cos(angles), np.sin(angles)], axis=1)
        self._step = [(waypoint_m * c, waypoint_m * s) for c, s in self.unit.tolist()]

    def _path(self, target: np.ndarray) -> FollowPath:
        return FollowPath(np.clip(target, self.low, self.high).reshape(1, 2))

    def _heading_path(self, pose: np.ndarray, a: int) -> FollowPath:
        """``_path(pose[:2] + waypoint_m · unit[a])`` in Python floats (the same values)."""
        x0, x1, y0, y1 = self._box
        dx, dy = self._step[a]
        x = float(pose[0]) + dx
        y = float(pose[1]) + dy
        return FollowPath(np.array([[min(max(x, x0), x1), min(max(y, y0), y1)]]))

    def convert(self, action: Any, pose: np.ndarray) -> Action:
        """A native Idle/FollowPath passes through; a space element becomes a waypoint."""
        if isinstance(action, Idle | FollowPath):
            return action
        if self.mode == "heading":
            a = discrete_action(action)
            if not 0 <= a <= self.n_headings:
                raise ValueError(f"heading action must be in 0..{self.n_headings}, got {a}")
            if a == self.n_headings:
                return Idle()
            return self._heading_path(pose, a)
        v, omega = (float(x) for x in np.asarray(action, dtype=float).reshape(2))
        if not (math.isfinite(v) and math.isfinite(omega)):
            raise ValueError(f"velocity action must be finite, got {(v, omega)}")
        v = max(v, 0.0)
        if v * self.horizon_s < 1e-9:
            return Idle()
        return self._path(pose[:2] + arc_displacement(float(pose[2]), v, omega, self.horizon_s))


def discrete_action(action: Any) -> int:
    """A Discrete action as an int: an integer, or a whole number (1.5, "1", True refused)."""
    if type(action) is int or isinstance(action, np.integer):
        return int(action)
    value = np.asarray(action)
    if value.size != 1 or value.dtype.kind not in "iuf":
        raise ValueError(f"heading action must be an integer, got {action!r}")
    x = value.reshape(()).item()
    if value.dtype.kind == "f" and not (math.isfinite(x) and float(x).is_integer()):
        raise ValueError(f"heading action must be an integer, got {action!r}")
    return int(x)


def arc_displacement(yaw: float, v: float, omega: float, t_s: float) -> np.ndarray:
    """Where a unicycle at the origin heading ``yaw`` is after driving (v, ω) for ``t_s``."""
    if abs(omega) < 1e-9:
        return np.array([v * t_s * math.cos(yaw), v * t_s * math.sin(yaw)])
    r = v / omega
    return np.array(
        [
            r * (math.sin(yaw + omega * t_s) - math.sin(yaw)),
            -r * (math.cos(yaw + omega * t_s) - math.cos(yaw)),
        ]
    )
