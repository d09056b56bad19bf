"""A top-down offscreen camera over the whole search area, for the run's video (README.md).

``getCameraImage`` with ``ER_TINY_RENDERER`` (CPU, works headless; the OpenGL renderer silently
falls back to it without a plugin, docs/physics.md). The TINY renderer draws nothing with a
true orthographic projection matrix, so the camera is a perspective one far above the world
(``distance_m``, 500 m by default) whose frustum frames exactly [0, width_m] x [0, height_m],
north up: the 0.5 m tall obstacles then lean by under 2 cm at the edges, and the image lines up
with the map panel pixel for pixel. No shadows and no segmentation mask.

The TINY renderer's cost grows with the pixel count (a full frame every 10th step would alone
double a run's time: benchmarks/results-timings.md). Only the robots move, so ``frame``
renders the whole image once and afterwards only a small window around each robot's previous
and current position (an off-axis frustum covering exactly those pixels), pasted into the kept
image. Pixels outside the windows cannot have changed, and
with a plain floor a window's pixels equal a full render's exactly (a test checks it). The
ground plane's checker texture is therefore replaced by a plain colour when the camera is
attached to a backend (``plain_floor``): textures are sampled slightly differently through each
frustum, which left jagged tile edges along the robots' paths.
"""

from __future__ import annotations

import math

import numpy as np

from bullet_search.backends.bullet.client import PhysicsClient

PixelBox = tuple[int, int, int, int]  # x0, y0, x1, y1 (exclusive), image pixels, y down
FLOOR_RGBA = (0.93, 0.93, 0.90, 1.0)


class TopDownCamera:
    """Renders (height_px, width_px, 3) RGB uint8 images of one physics client's scene."""

    def __init__(
        self,
        client: PhysicsClient,
        width_m: float,
        height_m: float,
        size_px: tuple[int, int],
        distance_m: float = 500.0,
        robot_reach_m: float = 0.4,
        full_area_fraction: float = 0.35,
    ) -> None:
        if not (width_m > 0 and height_m > 0):
            raise ValueError(f"world size must be positive, got {width_m} x {height_m} m")
        self.client = client
        self.width_m, self.height_m = float(width_m), float(height_m)
        self.width_px, self.height_px = int(size_px[0]), int(size_px[1])
        if self.width_px < 2 or self.height_px < 2:
            raise ValueError(f"camera image must be at least 2 x 2 px, got {size_px}")
        self.robot_reach_m = robot_reach_m
        self.full_area_fraction = full_area_fraction
        pb, cid = client.pb, client.id
        cx, cy = 0.5 * width_m, 0.5 * height_m
        self.view = pb.computeViewMatrix(
            cameraEyePosition=(cx, cy, distance_m),
            cameraTargetPosition=(cx, cy, 0.0),
            cameraUpVector=(0.0, 1.0, 0.0),
            physicsClientId=cid,
        )
        self.near_m, self.far_m = distance_m - 10.0, distance_m + 10.0
        # The frustum at the near plane that frames the ground rectangle exactly.
        k = self.near_m / distance_m
        self._frustum = (
            -0.5 * width_m * k,
            0.5 * width_m * k,
            -0.5 * height_m * k,
            0.5 * height_m * k,
        )
        self._image: np.ndarray | None = None
        self._boxes: list[PixelBox] = []
        self.full_renders = 0
        self.window_renders = 0

    def plain_floor(self, plane_body: int, rgba: tuple[float, ...] = FLOOR_RGBA) -> None:
        """Give the ground plane one plain colour (visual only; physics is untouched)."""
        self.client.pb.changeVisualShape(
            plane_body, -1, textureUniqueId=-1, rgbaColor=rgba, physicsClientId=self.client.id
        )
        self._image = None  # the kept image shows the old floor

    # --- rendering ----------------------------------------------------------------------------
    def render_window(self, box: PixelBox) -> np.ndarray:
        """The pixels ``box`` of the full image, rendered through an off-axis frustum."""
        x0, y0, x1, y1 = box
        left, right, bottom, top = self._frustum
        sx, sy = (right - left) / self.width_px, (top - bottom) / self.height_px
        pb = self.client.pb
        projection = pb.computeProjectionMatrix(
            left + sx * x0,
            left + sx * x1,
            top - sy * y1,
            top - sy * y0,
            self.near_m,
            self.far_m,
            physicsClientId=self.client.id,
        )
        w, h, rgba, _, _ = pb.getCameraImage(
            x1 - x0,
            y1 - y0,
            viewMatrix=self.view,
            projectionMatrix=projection,
            shadow=0,
            renderer=pb.ER_TINY_RENDERER,
            flags=pb.ER_NO_SEGMENTATION_MASK,
            physicsClientId=self.client.id,
        )
        return np.asarray(rgba, dtype=np.uint8).reshape(h, w, 4)[:, :, :3]

    def render(self) -> np.ndarray:
        """A full frame of the current scene, RGB uint8, row 0 at the top (north)."""
        self.full_renders += 1
        return np.ascontiguousarray(self.render_window((0, 0, self.width_px, self.height_px)))

    def robot_box(self, xy_m: np.ndarray) -> PixelBox:
        """Pixels within ``robot_reach_m`` of a robot at ``xy_m``, clipped to the image."""
        sx, sy = self.width_px / self.width_m, self.height_px / self.height_m
        r = self.robot_reach_m
        x, y = float(xy_m[0]), float(xy_m[1])
        x0 = min(max(math.floor((x - r) * sx), 0), self.width_px)
        x1 = min(max(math.ceil((x + r) * sx), 0), self.width_px)
        y0 = min(max(math.floor((self.height_m - y - r) * sy), 0), self.height_px)
        y1 = min(max(math.ceil((self.height_m - y + r) * sy), 0), self.height_px)
        return (x0, y0, x1, y1)

    def frame(self, robots_xy_m: np.ndarray) -> np.ndarray:
        """The current scene, re-rendering only around the robots (at ``robots_xy_m``, (N, 2)).

        Returns a new array each call. The first call (and any call where the robots moved so
        far that the windows would cover ``full_area_fraction`` of the image) renders it all.
        """
        boxes = [self.robot_box(xy) for xy in np.asarray(robots_xy_m, dtype=float)]
        if self._image is None or len(boxes) != len(self._boxes):
            self._image = self.render()
        else:
            windows = [w for a, b in zip(self._boxes, boxes, strict=True) for w in _cover(a, b)]
            area = sum((x1 - x0) * (y1 - y0) for x0, y0, x1, y1 in windows)
            if area > self.full_area_fraction * self.width_px * self.height_px:
                self._image = self.render()
            else:
                for box in windows:
                    x0, y0, x1, y1 = box
                    if x1 > x0 and y1 > y0:
                        self._image[y0:y1, x0:x1] = self.render_window(box)
                        self.window_renders += 1
        self._boxes = boxes
        return self._image.copy()


def _area(box: PixelBox) -> int:
    return max(box[2] - box[0], 0) * max(box[3] - box[1], 0)


def _cover(a: PixelBox, b: PixelBox) -> list[PixelBox]:
    """Windows covering both boxes: their bounding box, or the two apart if that is smaller."""
    union = (min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3]))
    return [union] if _area(union) <= _area(a) + _area(b) else [a, b]
