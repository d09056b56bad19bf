"""The backend interface: the only part of a run that differs between bullet and grid.

A backend owns the robots' bodies. Each control step the simulation hands it, per robot, the
remaining waypoints (metres, world frame) or ``None`` to stand still; the backend moves the
robots for one control step (``drive``), reports poses, and senses (``sense``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from bullet_search.config import RunConfig
from bullet_search.world.footprint import Footprint
from bullet_search.world.model import World


@dataclass(frozen=True)
class BackendParams:
    """Everything a backend needs besides the world (all from the resolved run config)."""

    dt_s: float
    max_speed_mps: float
    max_turn_rps: float
    sensing_range_m: float
    robot_radius_m: float
    physics_substeps: int = RunConfig.physics_substeps  # one source: the run config's defaults
    lidar_beams: int = RunConfig.lidar_beams
    gui: bool = False


@dataclass(frozen=True)
class BackendCapabilities:
    """What a backend declares about itself, so that nothing outside ``backends/`` asks its name.

    ``inflate_cells``: planners keep this many cells off known obstacles (the body's size);
    ``waypoint_tolerance_m``: a waypoint counts as reached within this distance; ``camera``:
    whether ``make_camera`` renders the scene (a video's camera panel); ``robots_yield``:
    whether the backend may hold a robot back for another robot, and so implements
    ``YieldingBackend.yielded`` (the loss accounting's ``yielding``, docs/metrics.md).
    """

    inflate_cells: int
    waypoint_tolerance_m: float
    camera: bool
    robots_yield: bool = False


def body_inflation_cells(robot_radius_m: float, cell_m: float) -> int:
    """Cells a planner keeps between a body of radius ``robot_radius_m`` and an obstacle."""
    return int(math.ceil(robot_radius_m / cell_m)) + 1


class Camera(Protocol):
    """Renders the scene seen from above: (height_px, width_px, 3) RGB uint8 images."""

    def frame(self, robots_xy_m: np.ndarray) -> np.ndarray:
        """The image with the robots at ``robots_xy_m`` ((N, 2) metres)."""
        ...


class Window(Protocol):
    """A backend's own live window (PyBullet's GUI): draws a run as it goes."""

    def update(
        self,
        step: int,
        steps_total: int,
        poses: np.ndarray,
        text: str,
        explored_rgb: np.ndarray | None = None,
    ) -> None:
        """Show the state after ``step`` steps (``explored_rgb``: the explored cells' colours)."""
        ...


@runtime_checkable
class WindowBackend(Protocol):
    """A backend that can show a run in its own window (declared by having ``make_window``)."""

    def make_window(
        self,
        robot_rgb01: Sequence[tuple[float, float, float]],
        explored_shape: tuple[int, int] | None,
    ) -> Window:
        """The live window of the reset scene; ``explored_shape``: the overlay's pixels."""
        ...


class YieldingBackend(Protocol):
    """A backend that declares ``robots_yield``: it can say whom its last drive held back."""

    def yielded(self) -> np.ndarray:
        """(N,) bool: the robots the last ``drive`` slowed, turned or stopped for another."""
        ...


BACKEND_OPTIONS = ("physics_substeps", "lidar_beams")
"""RunConfig fields only some backends read; each backend declares which (``config_options``)."""


class Backend(Protocol):
    """What the simulation loop needs from a backend (docs/design.md, "Backends")."""

    name: str
    sensing_centre: str
    """Where the sensing disk is centred: "cell" (the robot's cell centre) or "exact"."""
    has_camera: bool
    sensing_slack_cells: float
    config_options: tuple[str, ...]
    """Which of ``BACKEND_OPTIONS`` this backend reads (the others it ignores)."""

    def capabilities(self, params: BackendParams, cell_m: float) -> BackendCapabilities:
        """What this backend declares for a run with ``params`` on a grid of ``cell_m``."""
        ...

    def make_camera(self, size_px: tuple[int, int]) -> Camera:
        """A camera over the reset scene (only when ``capabilities(...).camera``)."""
        ...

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
