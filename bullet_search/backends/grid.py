"""The paper's gridworld (section IV-A): kinematic point robots and location-based disk sensing.

Robots move at most γ cells (``max_speed_mps * dt_s``) per step along their waypoints and never
enter an obstacle cell (the move stops at the last free point). Each step a robot senses the
disk of radius r cells around its cell, clipped to the world; obstacle cells inside the disk
become known as occupied, the rest as free (no occlusion: location-based sensing).
"""

from __future__ import annotations

import numpy as np

from bullet_search.backends.base import BackendCapabilities, BackendParams, Camera, Footprint
from bullet_search.world.model import World


def disk_mask(radius_cells: float) -> np.ndarray:
    """Bool (2R+1, 2R+1) of cells whose centre is within ``radius_cells`` of the centre cell."""
    rad = int(np.floor(radius_cells))
    d = np.arange(-rad, rad + 1)
    return (d[:, None] ** 2 + d[None, :] ** 2) <= radius_cells**2


class GridBackend:
    """Kinematic gridworld backend (no physics engine)."""

    name = "grid"
    has_camera = False
    sensing_slack_cells = 0.0  # the disk of radius r, exactly

    def __init__(self) -> None:
        self._poses = np.zeros((0, 3))

    @classmethod
    def capabilities(cls, params: BackendParams, cell_m: float) -> BackendCapabilities:
        """Point robots (no inflation); a waypoint is reached within half a step's move."""
        return BackendCapabilities(
            inflate_cells=0,
            waypoint_tolerance_m=0.5 * params.max_speed_mps * params.dt_s,
            camera=cls.has_camera,
        )

    def make_camera(self, size_px: tuple[int, int]) -> Camera:
        raise RuntimeError("the grid backend has no camera (capabilities().camera is False)")

    def reset(
        self, world: World, truth_occupied: np.ndarray, starts: np.ndarray, params: BackendParams
    ) -> None:
        self.world = world
        self.truth = truth_occupied
        self.params = params
        self.cell_m = world.cell_m
        self._poses = np.asarray(starts, dtype=float).copy()
        r_cells = params.sensing_range_m / world.cell_m
        self.disk = disk_mask(r_cells)
        self.radius = self.disk.shape[0] // 2
        self.step_m = params.max_speed_mps * params.dt_s

    def _free(self, xy: np.ndarray) -> bool:
        rows, cols = self.truth.shape
        col = int(np.floor(xy[0] / self.cell_m))
        row = int(np.floor(xy[1] / self.cell_m))
        if not (0 <= row < rows and 0 <= col < cols):
            return False
        return not self.truth[row, col]

    def _move(self, pose: np.ndarray, path: np.ndarray) -> None:
        budget = self.step_m
        pos = pose[:2].copy()
        sub = 0.5 * self.cell_m
        for target in path:
            if budget <= 1e-12:
                break
            delta = target - pos
            dist = float(np.hypot(*delta))
            if dist < 1e-12:
                continue
            travel = min(dist, budget)
            direction = delta / dist
            n_sub = max(1, int(np.ceil(travel / sub)))
            moved = 0.0
            for k in range(1, n_sub + 1):
                cand = pos + direction * (travel * k / n_sub)
                if not self._free(cand):
                    budget = 0.0
                    break
                moved = travel * k / n_sub
            pose[2] = float(np.arctan2(direction[1], direction[0]))
            pos = pos + direction * moved
            budget -= travel if budget > 0 else 0.0
            if moved < travel:
                break
        pose[:2] = pos

    def drive(self, paths: list[np.ndarray | None]) -> None:
        for i, path in enumerate(paths):
            if path is not None and len(path):
                self._move(self._poses[i], np.asarray(path, dtype=float))

    def poses(self) -> np.ndarray:
        return self._poses.copy()

    def sense(self) -> list[Footprint]:
        rows, cols = self.truth.shape
        rad = self.radius
        out = []
        for x, y, _ in self._poses:
            rc = int(np.floor(y / self.cell_m))
            cc = int(np.floor(x / self.cell_m))
            r0, r1 = max(rc - rad, 0), min(rc + rad + 1, rows)
            c0, c1 = max(cc - rad, 0), min(cc + rad + 1, cols)
            disk = self.disk[r0 - (rc - rad) : r1 - (rc - rad), c0 - (cc - rad) : c1 - (cc - rad)]
            occ_window = self.truth[r0:r1, c0:c1]
            out.append(Footprint(r0, c0, disk & ~occ_window, disk & occ_window))
        return out

    def close(self) -> None:
        pass
