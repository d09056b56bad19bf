"""The backend interface: the only part of a run that differs between bullet and grid.

A backend owns the robots' bodies. Each control step the simulation hands it, per robot, the
remaining waypoints (metres, world frame) or ``None`` to stand still; the backend moves the
robots for one control step (``drive``), reports poses, and senses (``sense``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from bullet_search.world.model import World


@dataclass(frozen=True)
class Footprint:
    """What one robot sensed in one step, as a window of the world grid.

    ``free`` and ``occupied`` are boolean arrays of the same shape (h, w); the window's
    top-left cell is ``[row0, col0]`` of the world grid. A cell is in at most one of them.
    """

    row0: int
    col0: int
    free: np.ndarray
    occupied: np.ndarray

    @property
    def slices(self) -> tuple[slice, slice]:
        h, w = self.free.shape
        return (slice(self.row0, self.row0 + h), slice(self.col0, self.col0 + w))


@dataclass(frozen=True)
class BackendParams:
    """Everything a backend needs besides the world (all from the resolved run config)."""

    dt_s: float
    max_speed_mps: float
    max_turn_rps: float
    sensing_range_m: float
    robot_radius_m: float
    physics_substeps: int = 6
    lidar_beams: int = 180
    gui: bool = False


class Backend(Protocol):
    """What the simulation loop needs from a backend (see SPEC section 3)."""

    name: str
    sensing_centre: str
    """Where the sensing disk is centred: "cell" (the robot's cell centre) or "exact"."""

    def reset(
        self, world: World, truth_occupied: np.ndarray, starts: np.ndarray, params: BackendParams
    ) -> None:
        """Build the scene; ``starts`` is (N, 3) of x, y, yaw."""

    def drive(self, paths: list[np.ndarray | None]) -> None:
        """Advance one control step; ``paths[i]`` is (k, 2) waypoints or None (stand still)."""

    def poses(self) -> np.ndarray:
        """(N, 3) array of x_m, y_m, yaw_rad."""

    def sense(self) -> list[Footprint]:
        """One footprint per robot, sensed at the current poses."""

    def close(self) -> None:
        """Release resources (the physics client)."""
