"""The paper's gridworld (section IV-A): kinematic point robots and location-based disk sensing.

Robots move at most γ cells (``max_speed_mps * dt_s``) per step along their waypoints and never
enter an obstacle cell (the move stops at the last free point). Each step a robot senses the
disk of radius r cells around its cell, clipped to the world; obstacle cells inside the disk
become known as occupied, the rest as free (no occlusion: location-based sensing).
"""

from __future__ import annotations

import math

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
    sensing_centre = "cell"  # the disk is centred on the robot's cell (see sense)
    has_camera = False
    config_options: tuple[str, ...] = ()  # of the backend-specific RunConfig fields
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
        self.disk.flags.writeable = False  # footprints hand out views of it
        self._rows, self._cols = truth_occupied.shape
        self._occupied = truth_occupied.astype(bool).tobytes()  # one byte per cell, row-major
        self._last: list[tuple[int, int, Footprint] | None] = [None] * len(self._poses)
        self.radius = self.disk.shape[0] // 2
        self.step_m = params.max_speed_mps * params.dt_s

    def _free(self, x: float, y: float) -> bool:
        col = math.floor(x / self.cell_m)
        row = math.floor(y / self.cell_m)
        if not (0 <= row < self._rows and 0 <= col < self._cols):
            return False
        return not self._occupied[row * self._cols + col]

    def _move(self, pose: np.ndarray, path: list[list[float]]) -> None:
        """Move along ``path`` by at most a step's budget, in half-cell sub-steps; Python
        floats with the same operations, in the same order, as the (x, y) array arithmetic
        this replaced (np.hypot/np.arctan2 kept), so every pose is bit-identical."""
        budget = self.step_m
        x, y = float(pose[0]), float(pose[1])
        sub = 0.5 * self.cell_m
        for tx, ty in path:
            if budget <= 1e-12:
                break
            dx, dy = tx - x, ty - y
            dist = float(np.hypot(dx, dy))
            if dist < 1e-12:
                continue
            travel = min(dist, budget)
            ux, uy = dx / dist, dy / dist
            n_sub = max(1, math.ceil(travel / sub))
            moved = 0.0
            for k in range(1, n_sub + 1):
                along = travel * k / n_sub
                if not self._free(x + ux * along, y + uy * along):
                    budget = 0.0
                    break
                moved = along
            pose[2] = float(np.arctan2(uy, ux))
            x, y = x + ux * moved, y + uy * moved
            budget -= travel if budget > 0 else 0.0
            if moved < travel:
                break
        pose[0], pose[1] = x, y

    def drive(self, paths: list[np.ndarray | None]) -> None:
        for i, path in enumerate(paths):
            if path is not None and len(path):
                self._move(self._poses[i], np.asarray(path, dtype=float).tolist())

    def poses(self) -> np.ndarray:
        return self._poses.copy()

    def sense(self) -> list[Footprint]:
        """Each robot's disk, clipped to the world. A robot still in the cell of its last
        footprint gets that footprint again (the world is static: the same cells; its arrays
        are read-only)."""
        rows, cols = self._rows, self._cols
        rad = self.radius
        out = []
        for i, (x, y, _) in enumerate(self._poses.tolist()):
            rc = math.floor(y / self.cell_m)
            cc = math.floor(x / self.cell_m)
            last = self._last[i] if i < len(self._last) else None
            if last is not None and last[0] == rc and last[1] == cc:
                out.append(last[2])
                continue
            r0, r1 = max(rc - rad, 0), min(rc + rad + 1, rows)
            c0, c1 = max(cc - rad, 0), min(cc + rad + 1, cols)
            disk = self.disk[r0 - (rc - rad) : r1 - (rc - rad), c0 - (cc - rad) : c1 - (cc - rad)]
            occ_window = self.truth[r0:r1, c0:c1]
            free = disk > occ_window  # disk & ~occupied
            occupied = disk & occ_window
            free.flags.writeable = False
            occupied.flags.writeable = False
            fp = Footprint(r0, c0, free, occupied, sensed_mask=disk)
            if i < len(self._last):
                self._last[i] = (rc, cc, fp)
            out.append(fp)
        return out

    def close(self) -> None:
        pass
