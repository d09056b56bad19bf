"""Planar lidars of every robot, one ``rayTestBatch`` call per control step (docs/metrics.md).

Beam k of a robot with yaw ψ points at ψ + 2πk/B. Rays run horizontally at the lidar height
(0.25 m, above every robot body, below the 0.5 m obstacles) from ``start_radius_m`` to the range
r from the robot's centre. At that height a ray is never inside a robot's bounding box (rays that
start inside one cost several times more) and never hits a robot, so robots do not occlude each
other, as in the grid backend; starting them inside the chassis radius (half of it by default)
means a ray never starts inside an obstacle the robot touches either, so obstacles always
occlude.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from operator import itemgetter

import numpy as np

from bullet_search.backends.bullet.client import PhysicsClient
from bullet_search.errors import InputError

MAX_RAYS_PER_CALL = 16383
"""rayTestBatch takes at most 16384 rays and then returns one short (docs/physics.md)."""
_FRACTION = itemgetter(2)
"""Hit fraction in a rayTestBatch result (id, link, fraction, position, normal)."""


def min_beams(range_m: float, cell_m: float) -> int:
    """Fewest beams whose end points at full range are less than one cell apart (2πr / B < cell)."""
    return math.floor(2.0 * math.pi * range_m / cell_m) + 1


@dataclass(frozen=True)
class LidarScan:
    """Every robot's beams: beam k of robot i ends at
    ``centers_xy_m[i] + reach_m[i, k] * directions[i, k]``; ``hits[i, k]`` where it hit.

    Shapes: centers (N, 2) metres; directions (N, B) complex unit vectors x + iy; reach_m and
    hits (N, B).
    """

    centers_xy_m: np.ndarray
    directions: np.ndarray
    reach_m: np.ndarray
    hits: np.ndarray

    @property
    def ends_xy_m(self) -> np.ndarray:
        """(N, B, 2) beam end points (hit point, or full range), metres."""
        c = self.centers_xy_m
        ends = (c[:, 0] + 1j * c[:, 1])[:, None] + self.reach_m * self.directions
        return np.stack([ends.real, ends.imag], axis=-1)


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
        self._beam_unit = np.exp(2j * np.pi * np.arange(self.beams) / self.beams)
        self._rays = np.zeros((2, 0, 3))  # from/to buffer, rebuilt when N changes

    def directions(self, yaw_rad: np.ndarray) -> np.ndarray:
        """(N, B) complex unit vector of every beam in the world frame (beam k: yaw + 2πk/B)."""
        return np.exp(1j * np.asarray(yaw_rad, dtype=float))[:, None] * self._beam_unit

    def scan(self, poses: np.ndarray) -> LidarScan:
        """Cast every robot's beams at ``poses`` (N, 3) and return where they ended."""
        poses = np.asarray(poses, dtype=float).reshape(-1, 3)
        n, b = len(poses), self.beams
        if self._rays.shape[1] != n * b:
            self._rays = np.empty((2, n * b, 3))
            self._rays[:, :, 2] = self.height_m
        centers = (poses[:, 0] + 1j * poses[:, 1])[:, None]
        dirs = self.directions(poses[:, 2])
        self._rays[0, :, :2] = (
            (centers + self.start_radius_m * dirs).view(np.float64).reshape(-1, 2)
        )
        self._rays[1, :, :2] = (centers + self.range_m * dirs).view(np.float64).reshape(-1, 2)
        fraction = self._cast(self._rays[0], self._rays[1]).reshape(n, b)
        reach = self.start_radius_m + fraction * (self.range_m - self.start_radius_m)
        return LidarScan(poses[:, :2].copy(), dirs, reach, fraction < 1.0)

    def _cast(self, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """Hit fraction of every ray (1.0 where it hits nothing), in batches of <= 16383."""
        pb = self.client.pb
        out = np.empty(len(starts))
        for lo in range(0, len(starts), MAX_RAYS_PER_CALL):
            hi = min(lo + MAX_RAYS_PER_CALL, len(starts))
            results = pb.rayTestBatch(
                starts[lo:hi], ends[lo:hi], numThreads=1, physicsClientId=self.client.id
            )
            out[lo:hi] = np.fromiter(map(_FRACTION, results), dtype=float, count=hi - lo)
        return out
