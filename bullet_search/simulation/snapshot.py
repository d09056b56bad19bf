"""A read-only view of one run at one step, for observers (the video recorder, the conformance kit).

Observers never get the ``Simulation``: they get a ``StepSnapshot``, whose arrays are read-only
views or copies, so that nothing outside the loop can change a run (docs/design.md, "The tick").
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bullet_search.backends.base import Camera, Window
from bullet_search.config import RunConfig
from bullet_search.strategies.base import Action
from bullet_search.world.model import World


def read_only(a: np.ndarray) -> np.ndarray:
    """A view of ``a`` that cannot be written through."""
    v = a.view()
    v.flags.writeable = False
    return v


@dataclass(frozen=True)
class StepSnapshot:
    """The state after ``step`` control steps (``step`` 0: after setup and the first sensing).

    Series are the rows ``0..step`` (read-only views). ``frozen[i]``: robot i stands still in a
    meeting at the next step. ``actions``: the actions of the step just run (empty at step 0).
    ``make_camera(size_px)`` renders the backend's scene, or is None when it has no camera;
    ``make_window(robot_rgb01, explored_shape)`` gives the backend's live window (``--gui``),
    or is None when the run has none.
    """

    step: int
    steps_total: int
    tau: int
    config: RunConfig
    world: World
    truth_occupied: np.ndarray
    free_cells: int
    area_max_cells: int
    poses: np.ndarray  # (N, 3) x_m, y_m, yaw_rad
    frozen: tuple[bool, ...]
    actions: Mapping[int, Action]
    breakdown: tuple[Mapping[str, int], ...]  # per robot: interrupted steps by reason
    coverage_cells: np.ndarray  # (N,) cells first sensed by each robot
    sensed_cells: np.ndarray  # (N,)
    union_cells: int
    owner: np.ndarray  # (rows, cols): first robot to sense each cell, -1 none
    coverage_series: np.ndarray  # (step + 1, N)
    sensed_series: np.ndarray  # (step + 1, N)
    union_series: np.ndarray  # (step + 1,)
    pose_series: np.ndarray  # (step + 1, N, 3)
    interrupted_series: np.ndarray  # (step + 1, N)
    make_camera: Callable[[tuple[int, int]], Camera] | None = None
    make_window: Callable[..., Window] | None = None
    _outputs: Callable[[], dict[str, Any]] = field(default=dict, repr=False)
    _meetings: Callable[[], list[dict[str, Any]]] = field(default=list, repr=False)

    @property
    def n_robots(self) -> int:
        return int(self.poses.shape[0])

    def strategy_outputs(self) -> dict[str, Any]:
        """The strategy's result.json entries as of this step (computed on demand)."""
        return self._outputs()

    def meetings(self) -> list[dict[str, Any]]:
        """The meetings held so far, as in result.json."""
        return self._meetings()
