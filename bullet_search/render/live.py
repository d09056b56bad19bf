"""The ``--gui`` observer: feeds a run's state to PyBullet's window (``backends.bullet.live``).

Called like the video recorder, after setup and after every step. It turns the simulation's
state into what the window draws: the explored cells tinted per robot (``render.style``, the
video's colours; half resolution, every ``every_steps`` steps), the paths, and a line with the
step, simulated time and coverage.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from bullet_search.render import style

if TYPE_CHECKING:
    from bullet_search.simulation.loop import Simulation

TEXTURE_STEP_CELLS = 2  # the explored texture has one pixel per 2 x 2 cells


class LiveObserver:
    """Draws into the GUI window of a bullet run started with ``gui=True``; ``every_steps``
    sets how often the explored texture and the text are redrawn (paths grow every step)."""

    def __init__(self, world: Any, n_robots: int, every_steps: int = 5, overlay: bool = True):
        self.world = world
        self.n_robots = n_robots
        self.every_steps = every_steps
        self.overlay = overlay
        self.view: Any = None

    def _start(self, sim: Simulation) -> None:
        from bullet_search.backends.bullet.live import LiveView

        backend = sim.backend
        client = backend.client
        shape = None
        if self.overlay:
            k = TEXTURE_STEP_CELLS
            rows, cols = np.asarray(sim.truth_occupied)[::k, ::k].shape
            shape = (rows, cols)
        self.view = LiveView(
            client,
            self.world.width_m,
            self.world.height_m,
            [r.body_id for r in backend.robots],
            [style.robot_rgb01(i) for i in range(self.n_robots)],
            plane_body=backend.scene_bodies.plane,
            texture_shape=shape,
            every_steps=self.every_steps,
        )

    def explored_rgb(self, sim: Simulation) -> np.ndarray:
        k = TEXTURE_STEP_CELLS
        owner = np.asarray(sim.tracker.first_by)[::k, ::k]
        obstacles = np.asarray(sim.truth_occupied, bool)[::k, ::k]
        return style.owner_image(owner, obstacles, n_robots=max(self.n_robots, 1))

    def text(self, sim: Simulation) -> str:
        t = sim.step_index
        cov = 100.0 * float(np.mean(sim.coverage_series[t])) / max(sim.area_max, 1)
        return f"step {t}/{sim.steps_total}  {t * sim.config.dt_s:.1f} s  coverage {cov:.1f} %"

    def __call__(self, sim: Simulation) -> None:
        if self.view is None:
            self._start(sim)
        t = sim.step_index
        redraw = t % self.every_steps == 0 or t == sim.steps_total
        self.view.update(
            t,
            sim.steps_total,
            sim.pose_series[t],
            self.text(sim) if redraw else "",
            self.explored_rgb(sim) if (redraw and self.overlay) else None,
        )


def chain(*observers: Any) -> Any:
    """One observer calling each given one (None entries dropped); None if none is left."""
    present = [o for o in observers if o is not None]
    if not present:
        return None
    if len(present) == 1:
        return present[0]

    def call(sim: Any) -> None:
        for observer in present:
            observer(sim)

    return call
