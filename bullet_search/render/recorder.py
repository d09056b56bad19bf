"""The live video of a run: an ``observer`` for ``simulation.run.run`` that writes frames.

Frame = [PyBullet top-down camera |] map panel | info column (``render.panel``,
``render.info``). The grid backend has no camera, so its frames are the map panel and the info
column alone. Everything that can fail for lack of an encoder is checked in the constructor,
i.e. before simulating: the extension, the output folder, a probe encode in a temporary folder,
and the real writer's ``isOpened()``. From Python::

    recorder = VideoRecorder(Path("run.mp4"), VideoOptions(), world, config.backend, config.robots)
    try:
        result = run(config, world=world, observer=recorder)
    except BaseException:
        recorder.abort()  # removes the partial file
        raise
    recorder.finish()  # renames the finished video to run.mp4
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

import cv2
import numpy as np

from bullet_search.backends import has_camera
from bullet_search.config import default_of
from bullet_search.render.draw import label_box, line_px, text_scale
from bullet_search.render.info import InfoColumn
from bullet_search.render.overlays import parse_overlays
from bullet_search.render.panel import (
    FrameLayout,
    FrameState,
    MapPanel,
    annotate_camera,
    compose,
)
from bullet_search.render.video import (
    VideoFile,
    VideoOptions,
    check_encoder,
    check_video_path,
    frame_steps,
)
from bullet_search.world.model import World

if TYPE_CHECKING:
    from bullet_search.simulation.snapshot import StepSnapshot


def run_title(strategy: str, world: str, backend: str, n_robots: int, seed: Any) -> str:
    """Two short lines naming the run (the info column is narrow)."""
    return f"{strategy} on {world}\n{backend}, N = {n_robots}, seed {seed}"


def frame_state(snap: StepSnapshot, title: str) -> FrameState:
    """What one frame shows of the snapshot's step (the video's and the env's frames)."""
    t = snap.step
    return FrameState(
        step=t,
        steps_total=snap.steps_total,
        dt_s=snap.config.dt_s,
        owner=snap.owner,
        trails_m=snap.pose_series[: t + 1, :, :2],
        poses=snap.pose_series[t],
        coverage_pct=100.0 * snap.coverage_series[t] / snap.area_max_cells,
        union_pct_of_free=100.0 * float(snap.union_series[t]) / max(snap.free_cells, 1),
        overlays=parse_overlays(snap.strategy_outputs(), snap.meetings()),
        title=title,
        coverage_history_pct=100.0 * snap.coverage_series[: t + 1] / snap.area_max_cells,
    )


def camera_panel(
    camera: Any, layout: FrameLayout, poses: np.ndarray, robot_radius_m: float
) -> np.ndarray:
    """The PyBullet top-down camera's panel (BGR), robots annotated and labelled."""
    g = layout.map
    img = cv2.cvtColor(camera.frame(poses[:, :2]), cv2.COLOR_RGB2BGR)
    annotate_camera(img, poses, g, max(3.5, robot_radius_m * g.px_per_m))
    label_box(img, "PyBullet camera", (6, line_px(g.height_px)), text_scale(g.height_px))
    return img


class VideoRecorder:
    """Writes one frame every ``stride`` steps (and at the last step) of a run to ``path``."""

    def __init__(
        self,
        path: Path,
        options: VideoOptions,
        world: World,
        backend: str,
        n_robots: int,
        robot_radius_m: float = default_of("robot_radius_m"),
        title: str = "",
    ) -> None:
        options.validate()
        self.path = check_video_path(Path(path))
        options = options.for_path(self.path)
        check_encoder(self.path.suffix.lower(), options.fps)
        self.options = options
        self.world = world
        self.n_robots = n_robots
        self.robot_radius_m = robot_radius_m
        self.title = title
        self.layout = FrameLayout(
            world.width_m, world.height_m, options.panel_px, with_camera=has_camera(backend)
        )
        self.info = InfoColumn(options.panel_px, n_robots, self.layout.info_width_px)
        self.video = VideoFile(self.path, options.fps, self.layout.size)
        self.map_panel: MapPanel | None = None
        self.camera: Any = None
        self._frame_set: set[int] = set()
        self.stride: int | None = None
        self.frame_s = 0.0  # wall time spent rendering frames (camera + panel + encoding)

    # --- observer -------------------------------------------------------------------------------
    def _start(self, snap: StepSnapshot) -> None:
        self.stride = self.options.stride_for(snap.steps_total)
        self._frame_set = set(frame_steps(snap.steps_total, self.stride))
        self.map_panel = MapPanel(
            snap.truth_occupied,
            self.world.cell_m,
            self.options.panel_px,
            self.n_robots,
            self.robot_radius_m,
        )
        if self.layout.with_camera and snap.make_camera is not None:
            self.camera = snap.make_camera(self.layout.map.size)

    def __call__(self, snap: StepSnapshot) -> None:
        if self.map_panel is None:
            self._start(snap)
        if snap.step not in self._frame_set:
            return
        t0 = time.perf_counter()
        self.video.write(self.frame(snap))
        self.frame_s += time.perf_counter() - t0

    def state(self, snap: StepSnapshot) -> FrameState:
        return frame_state(snap, self.title)

    def frame(self, snap: StepSnapshot) -> np.ndarray:
        """The composed BGR frame of the run's current step."""
        assert self.map_panel is not None
        state = self.state(snap)
        panels = []
        if self.camera is not None:
            panels.append(self.camera_panel(state))
        panels.append(self.map_panel.draw(state))
        panels.append(self.info.draw(state))
        return compose(panels)

    def camera_panel(self, state: FrameState) -> np.ndarray:
        return camera_panel(self.camera, self.layout, state.poses, self.robot_radius_m)

    # --- end ------------------------------------------------------------------------------------
    def summary(self) -> str:
        """One line for the terminal: where the video is and how long it plays."""
        frames, fps = self.video.frames, self.options.fps
        return (
            f"video: {self.path} ({frames} frames, one every {self.stride} steps, "
            f"{frames / fps:.1f} s at {fps:g} fps; rendering took {self.frame_s:.1f} s)"
        )

    def finish(self) -> Path:
        """Rename the finished video to its real name."""
        return self.video.finish()

    def abort(self) -> None:
        """Delete the partial video (the run failed or was interrupted)."""
        self.video.abort()
