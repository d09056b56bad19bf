"""Per-robot simulation state: what the simulator tracks about each robot besides its body."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bullet_search.maps.occupancy import OccupancyMap


@dataclass
class RobotState:
    """One robot: its own map, its pose, and counters kept by the simulator."""

    robot_id: int
    pose: np.ndarray
    map: OccupancyMap
    frozen_until_step: int = 0  # stands still (in a meeting) while step < this
    distance_m: float = 0.0
    interrupted_steps: int = 0
    meeting_steps: int = 0

    def frozen(self, step: int) -> bool:
        return step < self.frozen_until_step
