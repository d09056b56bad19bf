"""A top-down offscreen camera over the whole search area, for the run's video (SPEC section 7).

``getCameraImage`` with ``ER_TINY_RENDERER`` (CPU, works headless; the OpenGL renderer silently
falls back to it without a plugin, PYBULLET-NOTES.md). The TINY renderer draws nothing with a
true orthographic projection matrix, so the camera is a perspective one far above the world
(``distance_m``, 500 m by default) with the narrow field of view that frames exactly
[0, width_m] x [0, height_m], north up: the 0.5 m tall obstacles then lean by under 2 cm at
the edges, so the image lines up with the map panel pixel for pixel. No shadows and no
segmentation mask (each would cost about as much again).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from bullet_search.backends.bullet.client import PhysicsClient


class TopDownCamera:
    """Renders (height_px, width_px, 3) RGB uint8 images of one physics client's scene."""

    def __init__(
        self,
        client: PhysicsClient,
        width_m: float,
        height_m: float,
        size_px: tuple[int, int],
        distance_m: float = 500.0,
    ) -> None:
        if not (width_m > 0 and height_m > 0):
            raise ValueError(f"world size must be positive, got {width_m} x {height_m} m")
        self.client = client
        self.width_px, self.height_px = int(size_px[0]), int(size_px[1])
        if self.width_px < 2 or self.height_px < 2:
            raise ValueError(f"camera image must be at least 2 x 2 px, got {size_px}")
        pb, cid = client.pb, client.id
        cx, cy = 0.5 * width_m, 0.5 * height_m
        self.view = pb.computeViewMatrix(
            cameraEyePosition=(cx, cy, distance_m),
            cameraTargetPosition=(cx, cy, 0.0),
            cameraUpVector=(0.0, 1.0, 0.0),
            physicsClientId=cid,
        )
        fov_deg = math.degrees(2.0 * math.atan(0.5 * height_m / distance_m))
        self.projection = pb.computeProjectionMatrixFOV(
            fov=fov_deg,
            aspect=width_m / height_m,  # frames exactly the world's width, whatever the pixels
            nearVal=distance_m - 10.0,
            farVal=distance_m + 10.0,
            physicsClientId=cid,
        )

    @classmethod
    def for_backend(cls, backend: Any, size_px: tuple[int, int]) -> TopDownCamera:
        """A camera on a reset ``BulletBackend`` (uses its ``client`` and ``world``)."""
        client = getattr(backend, "client", None)
        if client is None:
            raise RuntimeError("the bullet backend has no physics client (reset() not called)")
        world = backend.world
        return cls(client, world.width_m, world.height_m, size_px)

    def render(self) -> np.ndarray:
        """One frame of the current scene, RGB uint8, row 0 at the top (north)."""
        pb = self.client.pb
        w, h, rgba, _, _ = pb.getCameraImage(
            self.width_px,
            self.height_px,
            viewMatrix=self.view,
            projectionMatrix=self.projection,
            shadow=0,
            renderer=pb.ER_TINY_RENDERER,
            flags=pb.ER_NO_SEGMENTATION_MASK,
            physicsClientId=self.client.id,
        )
        img = np.asarray(rgba, dtype=np.uint8).reshape(h, w, 4)
        return np.ascontiguousarray(img[:, :, :3])
