"""The ``--gui`` observer: feeds a run's state to the backend's live window.

Called like the video recorder, with a read-only ``StepSnapshot`` after setup and after every
step. The window itself (PyBullet's GUI: ``backends.bullet.gui_window``) comes from the snapshot's
``make_window``; this observer turns the state into what it draws: the explored cells tinted
per robot (``render.style``, the video's colours; one pixel per 2 x 2 cells, every
``every_steps`` steps), the paths, and a line with the step, simulated time and coverage.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from bullet_search.render import style

if TYPE_CHECKING:
    from bullet_search.simulation.snapshot import StepSnapshot

TEXTURE_STEP_CELLS = 2  # the explored texture has one pixel per 2 x 2 cells


class LiveObserver:
    """Draws a run into its backend's window (a run started with ``gui=True``).

    ``every_steps``: how often the explored texture and the text are redrawn (paths grow every
    step); ``overlay=False`` leaves out the explored texture.
    """

    def __init__(self, n_robots: int, every_steps: int = 5, overlay: bool = True) -> None:
        self.n_robots = n_robots
        self.every_steps = every_steps
        self.overlay = overlay
        self.window: Any = None

    def _start(self, snap: StepSnapshot) -> None:
        if snap.make_window is None:
            raise RuntimeError("LiveObserver needs a run with a window (run(..., gui=True))")
        shape = self.explored_rgb(snap).shape[:2] if self.overlay else None
        colours = [style.robot_rgb01(i) for i in range(self.n_robots)]
        self.window = snap.make_window(colours, shape)

    def explored_rgb(self, snap: StepSnapshot) -> np.ndarray:
        k = TEXTURE_STEP_CELLS
        owner = np.asarray(snap.owner)[::k, ::k]
        obstacles = np.asarray(snap.truth_occupied, bool)[::k, ::k]
        return style.owner_image(owner, obstacles, n_robots=max(self.n_robots, 1))

    def text(self, snap: StepSnapshot) -> str:
        t = snap.step
        cov = 100.0 * float(np.mean(snap.coverage_cells)) / max(snap.area_max_cells, 1)
        return f"step {t}/{snap.steps_total}  {t * snap.config.dt_s:.1f} s  coverage {cov:.1f} %"

    def __call__(self, snap: StepSnapshot) -> None:
        if self.window is None:
            self._start(snap)
        t = snap.step
        redraw = t % self.every_steps == 0 or t == snap.steps_total
        self.window.update(
            t,
            snap.steps_total,
            snap.poses,
            self.text(snap) if redraw else "",
            self.explored_rgb(snap) if (redraw and self.overlay) else None,
        )


def chain(*observers: Any) -> Any:
    """One observer calling each given one (None entries dropped); None if none is left."""
    present = [o for o in observers if o is not None]
    if not present:
        return None
    if len(present) == 1:
        return present[0]

    def call(snap: Any) -> None:
        for observer in present:
            observer(snap)

    return call
