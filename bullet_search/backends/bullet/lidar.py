"""Planar lidars of every robot, cast in one ``rayTestBatch`` call per control step (SPEC §5).

Beam k of a robot with yaw ψ points at ψ + 2πk/B. Rays run horizontally at the lidar height
(0.25 m, above every robot body, below the 0.5 m obstacles) from ``start_radius_m`` to the range
r from the robot's centre. At that height a ray is never inside a robot's bounding box (rays that
start inside one cost 3-4x more) and never hits a robot, so robots do not occlude each other, as
in the grid backend; starting them inside the chassis radius (half of it by default) means a ray
never starts inside an obstacle the robot touches either, so obstacles always occlude.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bullet_search.backends.bullet.client import PhysicsClient
from bullet_search.errors import InputError

MAX_RAYS_PER_CALL = 16383
"""rayTestBatch takes at most 16384 rays and then returns one short (PYBULLET-NOTES.md)."""


def min_beams(range_m: float, cell_m: float) -> int:
    """Fewest beams whose end points at full range are less than one cell apart (2πr / B < cell)."""
    return math.floor(2.0 * math.pi * range_m / cell_m) + 1


@dataclass(frozen=True)
class LidarScan:
    """Every robot's beams in polar form, each (N, B): beam k of robot i ends at
    ``center_i + reach_m[i, k] * (cos_dir[i, k], sin_dir[i, k])``; ``hits`` where it hit."""

    centers_xy_m: np.ndarray
    cos_dir: np.ndarray
    sin_dir: np.ndarray
    reach_m: np.ndarray
    hits: np.ndarray

    @property
    def ends_xy_m(self) -> np.ndarray:
        """(N, B, 2) beam end points (hit point, or full range), metres."""
        x = self.centers_xy_m[:, 0:1] + self.reach_m * self.cos_dir
        y = self.centers_xy_m[:, 1:2] + self.reach_m * self.sin_dir
        return np.stack([x, y], axis=-1)


class BatchedLidar:
    """Casts B beams per robot for N robots in ``ceil(N B / 16383)`` rayTestBatch calls."""

    def __init__(
        self,
        client: PhysicsClient,
        beams: int,
        range_m: float,
        start_radius_m: float,
        height_m: float,
    ) -> None:
        if not 0.0 <= start_radius_m < range_m:
            raise InputError(
                f"lidar start radius {start_radius_m} m must be in [0, range {range_m} m)"
            )
        self.client = client
        self.beams = int(beams)
        self.range_m = float(range_m)
        self.start_radius_m = float(start_radius_m)
        self.height_m = float(height_m)
        angles = 2.0 * np.pi * np.arange(self.beams) / self.beams
        self._cos = np.cos(angles)
        self._sin = np.sin(angles)

    def directions(self, yaw_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(cos, sin) of every beam's world direction, each (N, B)."""
        c = np.cos(yaw_rad)[:, None]
        s = np.sin(yaw_rad)[:, None]
        return c * self._cos - s * self._sin, s * self._cos + c * self._sin

    def scan(self, poses: np.ndarray) -> LidarScan:
        """Cast every robot's beams at ``poses`` (N, 3) and return their end points."""
        poses = np.asarray(poses, dtype=float).reshape(-1, 3)
        n, b = len(poses), self.beams
        dx, dy = self.directions(poses[:, 2])
        x = poses[:, 0:1]
        y = poses[:, 1:2]
        starts = np.empty((n * b, 3))
        ends = np.empty((n * b, 3))
        starts[:, 0] = (x + self.start_radius_m * dx).ravel()
        starts[:, 1] = (y + self.start_radius_m * dy).ravel()
        ends[:, 0] = (x + self.range_m * dx).ravel()
        ends[:, 1] = (y + self.range_m * dy).ravel()
        starts[:, 2] = self.height_m
        ends[:, 2] = self.height_m
        fraction = self._cast(starts, ends).reshape(n, b)
        reach = self.start_radius_m + fraction * (self.range_m - self.start_radius_m)
        return LidarScan(poses[:, :2].copy(), dx, dy, reach, fraction < 1.0)

    def _cast(self, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """Hit fraction of every ray (1.0 where it hits nothing), in batches of <= 16383."""
        pb = self.client.pb
        out = np.empty(len(starts))
        for lo in range(0, len(starts), MAX_RAYS_PER_CALL):
            hi = min(lo + MAX_RAYS_PER_CALL, len(starts))
            results = pb.rayTestBatch(
                starts[lo:hi], ends[lo:hi], numThreads=1, physicsClientId=self.client.id
            )
            out[lo:hi] = [r[2] for r in results]
        return out
