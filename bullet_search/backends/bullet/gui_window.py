"""What ``--gui`` shows in PyBullet's window while a run goes on.

- The camera is framed on the whole world from straight above (a high top-down view, north up);
  key ``t`` frames it again after the user moved it.
- Each robot's chassis takes its robot colour; its path is drawn as debug lines in that colour.
- The sensed area: the explored cells, tinted by the robot that sensed them first, are a texture
  on a thin visual-only plate over the floor (no collision shape, so the lidar never sees it),
  redrawn whenever ``update`` is given a new picture (``render.live``: every 5 steps).
- The step, simulated time and coverage are debug text above the world's north edge.

PyBullet's own camera controls stay as they are (documented in the README): ctrl/alt + left drag
rotates, ctrl/alt + middle drag pans, the wheel or ctrl/alt + right drag zooms.
"""

from __future__ import annotations

import math
import os
import tempfile
from collections.abc import Sequence

import numpy as np

from bullet_search.backends.bullet.client import PhysicsClient

MARGIN = 1.16  # the framed view shows the world plus this much around it
PLATE_Z_M = 0.01  # above the floor by more than the depth buffer resolves from up there
FLOOR_RGBA = (0.93, 0.93, 0.90, 1.0)
RESET_KEY = ord("t")


def frame_distance_m(
    width_m: float, height_m: float, aspect: float, tan_half_fov: float, margin: float = MARGIN
) -> float:
    """Camera distance at which a top-down view with vertical half-field ``atan(tan_half_fov)``
    and the window's ``aspect`` (width / height) shows the whole ``width_m`` x ``height_m``
    world (times ``margin``)."""
    return margin * max(height_m / 2.0, width_m / (2.0 * aspect)) / tan_half_fov


class LiveView:
    """Draws a run into the GUI window of ``client``; call ``update`` every step."""

    def __init__(
        self,
        client: PhysicsClient,
        width_m: float,
        height_m: float,
        robot_bodies: Sequence[int],
        robot_rgb01: Sequence[tuple[float, float, float]],
        plane_body: int | None = None,
        texture_shape: tuple[int, int] | None = None,
    ) -> None:
        self.client = client
        self.pb = client.pb
        self.width_m, self.height_m = float(width_m), float(height_m)
        self.colours = [tuple(float(c) for c in rgb) for rgb in robot_rgb01]
        self._last_xy: list[tuple[float, float] | None] = [None] * len(robot_bodies)
        self._text_id = -1
        self.texture_id: int | None = None
        self.texture_shape = texture_shape
        pb, cid = self.pb, client.id
        for flag in ("COV_ENABLE_SHADOWS", "COV_ENABLE_RGB_BUFFER_PREVIEW"):
            pb.configureDebugVisualizer(getattr(pb, flag), 0, physicsClientId=cid)
        for flag in ("COV_ENABLE_DEPTH_BUFFER_PREVIEW", "COV_ENABLE_SEGMENTATION_MARK_PREVIEW"):
            pb.configureDebugVisualizer(getattr(pb, flag), 0, physicsClientId=cid)
        if plane_body is not None:  # a plain floor: the checker pattern would hide the plate
            pb.changeVisualShape(
                plane_body, -1, textureUniqueId=-1, rgbaColor=FLOOR_RGBA, physicsClientId=cid
            )
        for body, rgb in zip(robot_bodies, self.colours, strict=True):
            pb.changeVisualShape(body, -1, rgbaColor=(*rgb, 1.0), physicsClientId=cid)
        if texture_shape is not None:
            self._make_plate(texture_shape)
        self.frame_world()

    # --- camera ---------------------------------------------------------------------------------
    def frame_world(self) -> None:
        """Top-down (pitch -89.9 deg, north up) over the world's centre, the whole world in view."""
        pb, cid = self.pb, self.client.id
        cam = pb.getDebugVisualizerCamera(physicsClientId=cid)
        aspect = cam[0] / max(cam[1], 1)
        proj = np.asarray(cam[3], float).reshape(4, 4).T
        tan_half_fov = 1.0 / proj[1, 1]  # the GUI's own projection matrix
        pb.resetDebugVisualizerCamera(
            cameraDistance=frame_distance_m(self.width_m, self.height_m, aspect, tan_half_fov),
            cameraYaw=0.0,
            cameraPitch=-89.9,
            cameraTargetPosition=(0.5 * self.width_m, 0.5 * self.height_m, 0.0),
            physicsClientId=cid,
        )

    def screen_px(self, xyz: Sequence[float]) -> tuple[float, float]:
        """Window pixel (x right, y down) of a world point, through the GUI camera's matrices."""
        cam = self.pb.getDebugVisualizerCamera(physicsClientId=self.client.id)
        w, h = cam[0], cam[1]
        view = np.asarray(cam[2], float).reshape(4, 4).T  # PyBullet gives column-major
        proj = np.asarray(cam[3], float).reshape(4, 4).T
        clip = proj @ view @ np.array([*xyz, 1.0])
        ndc = clip[:3] / clip[3]
        return (0.5 * (ndc[0] + 1.0) * w, 0.5 * (1.0 - ndc[1]) * h)

    # --- overlay --------------------------------------------------------------------------------
    def _make_plate(self, shape: tuple[int, int]) -> None:
        import cv2

        pb, cid = self.pb, self.client.id
        rows, cols = shape
        blank = np.full((rows, cols, 3), 215, np.uint8)
        fd, path = tempfile.mkstemp(prefix="bullet-search-plate-", suffix=".png")
        os.close(fd)
        try:
            cv2.imwrite(path, blank)
            with self.client.silenced():
                self.texture_id = int(pb.loadTexture(path, physicsClientId=cid))
        finally:
            os.unlink(path)
        w, h = self.width_m, self.height_m
        visual = pb.createVisualShape(  # one quad over the world, texture corners = world corners
            pb.GEOM_MESH,
            vertices=[(0.0, 0.0, 0.0), (w, 0.0, 0.0), (w, h, 0.0), (0.0, h, 0.0)],
            indices=[0, 1, 2, 0, 2, 3],
            uvs=[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)],
            normals=[(0.0, 0.0, 1.0)] * 4,
            rgbaColor=(1.0, 1.0, 1.0, 1.0),
            physicsClientId=cid,
        )
        self.plate_id = pb.createMultiBody(
            baseMass=0.0,
            baseCollisionShapeIndex=-1,
            baseVisualShapeIndex=visual,
            basePosition=(0.0, 0.0, PLATE_Z_M),
            physicsClientId=cid,
        )
        pb.changeVisualShape(
            self.plate_id, -1, textureUniqueId=self.texture_id, physicsClientId=cid
        )

    def set_explored(self, rgb: np.ndarray) -> None:
        """Show ``rgb`` (rows, cols, 3) uint8, row 0 at the world's south edge, on the plate."""
        if self.texture_id is None:
            return
        rows, cols = rgb.shape[:2]
        # texture row 0 is drawn at v = 1 (the north edge): flip so that south comes last
        pixels = np.ascontiguousarray(rgb[::-1], np.uint8)
        self.pb.changeTexture(
            self.texture_id, pixels.ravel().tolist(), cols, rows, physicsClientId=self.client.id
        )

    # --- per step -------------------------------------------------------------------------------
    def update(
        self,
        step: int,
        steps_total: int,
        poses: np.ndarray,
        text: str,
        explored_rgb: np.ndarray | None = None,
    ) -> None:
        """Extend the paths; with ``text`` (and at the end) also redraw the explored texture
        (``explored_rgb``, when given) and the text; ``t`` frames the world again."""
        pb, cid = self.pb, self.client.id
        for i, (x, y) in enumerate(np.asarray(poses)[:, :2]):
            last = self._last_xy[i]
            if last is None or math.hypot(x - last[0], y - last[1]) >= 0.05:
                if last is not None:
                    pb.addUserDebugLine(
                        (*last, 0.02),
                        (float(x), float(y), 0.02),
                        lineColorRGB=self.colours[i],
                        lineWidth=2.0,
                        physicsClientId=cid,
                    )
                self._last_xy[i] = (float(x), float(y))
        if not text and step != steps_total:
            return
        if explored_rgb is not None:
            self.set_explored(explored_rgb)
        self._text_id = pb.addUserDebugText(
            text,
            (0.0, self.height_m + 0.3, 0.05),
            textColorRGB=(0.05, 0.05, 0.05),
            textSize=1.4,
            replaceItemUniqueId=self._text_id,
            physicsClientId=cid,
        )
        keys = pb.getKeyboardEvents(physicsClientId=cid)
        if keys.get(RESET_KEY, 0) & pb.KEY_WAS_TRIGGERED:
            self.frame_world()
