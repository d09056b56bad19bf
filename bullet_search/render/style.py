"""Shared look of every picture (plots and video): one colour per robot, obstacle shade."""

from __future__ import annotations

import numpy as np

# Colour-blind-friendly cycle (Okabe-Ito first, then tab20 extras), RGB 0-255.
ROBOT_COLOURS_RGB: tuple[tuple[int, int, int], ...] = (
    (0, 114, 178), (213, 94, 0), (0, 158, 115), (204, 121, 167), (230, 159, 0),
    (86, 180, 233), (240, 228, 66), (120, 94, 240), (140, 86, 75), (23, 190, 207),
    (188, 189, 34), (127, 127, 127), (148, 103, 189), (255, 152, 150), (44, 160, 44),
    (214, 39, 40),
)
OBSTACLE_RGB = (60, 60, 60)
FREE_RGB = (250, 250, 250)
UNKNOWN_RGB = (215, 215, 215)


def robot_rgb(robot_id: int) -> tuple[int, int, int]:
    """RGB 0-255 of a robot."""
    return ROBOT_COLOURS_RGB[robot_id % len(ROBOT_COLOURS_RGB)]


def robot_rgb01(robot_id: int) -> tuple[float, float, float]:
    """RGB 0-1 (matplotlib) of a robot."""
    r, g, b = robot_rgb(robot_id)
    return (r / 255.0, g / 255.0, b / 255.0)


def owner_image(owner: np.ndarray, obstacles: np.ndarray, alpha: float = 0.45) -> np.ndarray:
    """RGB uint8 image (rows, cols, 3), row 0 at the bottom of the world (flip to draw).

    Cells are tinted with the colour of the robot that sensed them first; obstacles dark.
    """
    img = np.empty((*owner.shape, 3), dtype=np.float32)
    img[:] = FREE_RGB
    unknown = owner < 0
    img[unknown] = UNKNOWN_RGB
    palette = np.array([robot_rgb(i) for i in range(max(int(owner.max()) + 1, 1))], np.float32)
    known = ~unknown
    if known.any():
        img[known] = (1 - alpha) * np.array(FREE_RGB, np.float32) + alpha * palette[owner[known]]
    img[obstacles] = OBSTACLE_RGB
    return img.astype(np.uint8)
