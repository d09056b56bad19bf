"""``render_mode``: the video's frame as an RGB array, or a live window (PettingZoo's modes).

- ``"rgb_array"``: ``render()`` returns the frame ``bullet-search run --video`` writes for the
  current step ([PyBullet top-down camera |] map panel | info column, drawn by the same
  ``render.panel`` / ``render.info`` code as ``render.recorder.VideoRecorder.frame``), as
  (H, W, 3) RGB uint8. ``tests/env`` checks it pixel for pixel against the recorder's frame.
- ``"human"``: on bullet, PyBullet's own window (``--gui``'s live view, ``render.live``); on
  the grid, a matplotlib window showing the frame. Drawn after reset and after every step, as
  PettingZoo's convention asks; ``render()`` then returns None.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from bullet_search.backends import has_camera
from bullet_search.render.info import InfoColumn
from bullet_search.render.panel import FrameLayout, FrameState, MapPanel, compose
from bullet_search.render.recorder import camera_panel, frame_state, run_title
from bullet_search.render.video import DEFAULT_PANEL_PX
from bullet_search.simulation.loop import Simulation
from bullet_search.simulation.snapshot import StepSnapshot

RENDER_MODES = ["human", "rgb_array"]


class FrameDrawer:
    """The video's frames of one episode (``VideoRecorder.frame`` without the video file)."""

    def __init__(self, sim: Simulation, panel_px: int = DEFAULT_PANEL_PX) -> None:
        config, world = sim.config, sim.world
        self.title = run_title(
            config.strategy, world.name, config.backend, config.robots, config.seed
        )
        self.robot_radius_m = config.robot_radius_m
        self.layout = FrameLayout(
            world.width_m, world.height_m, panel_px, with_camera=has_camera(config.backend)
        )
        n = config.robots
        self.info = InfoColumn(panel_px, n, self.layout.info_width_px)
        self.map_panel = MapPanel(
            sim.truth_occupied, world.cell_m, panel_px, n, config.robot_radius_m
        )
        snap = sim.snapshot()
        self.camera: Any = None
        if self.layout.with_camera and snap.make_camera is not None:
            self.camera = snap.make_camera(self.layout.map.size)

    def state(self, snap: StepSnapshot) -> FrameState:
        return frame_state(snap, self.title)

    def frame_rgb(self, snap: StepSnapshot) -> np.ndarray:
        """(H, W, 3) RGB uint8: the composed frame of the snapshot's step."""
        state = self.state(snap)
        panels = []
        if self.camera is not None:
            panels.append(camera_panel(self.camera, self.layout, state.poses, self.robot_radius_m))
        panels.append(self.map_panel.draw(state))
        panels.append(self.info.draw(state))
        return np.ascontiguousarray(compose(panels)[..., ::-1])


class MatplotlibWindow:
    """The grid's ``human`` window: the frame in a matplotlib figure, redrawn each step."""

    def __init__(self) -> None:
        import matplotlib.pyplot as plt

        self.plt = plt
        self.fig: Any = None
        self.image: Any = None

    def show(self, frame_rgb: np.ndarray) -> None:
        plt = self.plt
        if self.fig is None or not plt.fignum_exists(self.fig.number):
            plt.ion()
            h, w = frame_rgb.shape[:2]
            self.fig = plt.figure("bullet-search", figsize=(w / 100.0, h / 100.0), dpi=100)
            ax = self.fig.add_axes((0.0, 0.0, 1.0, 1.0))
            ax.set_axis_off()
            self.image = ax.imshow(frame_rgb)
            plt.show(block=False)
        else:
            self.image.set_data(frame_rgb)
        self.fig.canvas.draw_idle()
        self.fig.canvas.flush_events()

    def close(self) -> None:
        if self.fig is not None:
            self.plt.close(self.fig)
            self.fig = None


class EpisodeRenderer:
    """What ``render_mode`` asks of one env: frames on request, or the live window."""

    def __init__(self, mode: str | None, live_window: bool = False) -> None:
        self.mode = mode
        self.live_window = live_window  # the backend was made with its own window (bullet)
        self.drawer: FrameDrawer | None = None
        self.live: Any = None  # bullet: render.live.LiveObserver of the episode
        self.window: MatplotlibWindow | None = None

    def start(self, sim: Simulation, backend: Any) -> None:
        """A new episode (after ``reset``): drop the old episode's drawers."""
        self.drawer = None
        self.live = None
        self.sim = sim
        self.backend = backend
        if self.mode == "human":
            self.draw_live()

    def frame(self) -> np.ndarray:
        """The current step's frame, RGB."""
        if self.drawer is None:
            self.drawer = FrameDrawer(self.sim)
        return self.drawer.frame_rgb(self.sim.snapshot())

    def draw_live(self) -> None:
        """``human``: PyBullet's window when the backend has one, else matplotlib's."""
        if self.live_window:
            from bullet_search.render.live import LiveObserver

            if self.live is None:
                self.live = LiveObserver(self.sim.config.robots)
            snap = dataclasses.replace(self.sim.snapshot(), make_window=self.backend.make_window)
            self.live(snap)
            return
        if self.window is None:
            self.window = MatplotlibWindow()
        self.window.show(self.frame())

    def after_step(self) -> None:
        if self.mode == "human":
            self.draw_live()

    def render(self) -> np.ndarray | None:
        if self.mode == "rgb_array":
            return self.frame()
        if self.mode == "human":
            self.draw_live()
        return None

    def close(self) -> None:
        if self.window is not None:
            self.window.close()
            self.window = None
