"""Shared look of every picture (plots and video): one colour per robot, map shades, markers.

Plots (matplotlib, RGB 0-1) and the video's map panel (OpenCV, BGR 0-255) take every colour,
label and the scale bar length from here, so a PNG and a video frame of the same run read alike.
"""

from __future__ import annotations

import math

import numpy as np

# Colour-blind-friendly cycle (Okabe-Ito first, then tab20 extras), RGB 0-255.
ROBOT_COLOURS_RGB: tuple[tuple[int, int, int], ...] = (
    (0, 114, 178),
    (213, 94, 0),
    (0, 158, 115),
    (204, 121, 167),
    (230, 159, 0),
    (86, 180, 233),
    (240, 228, 66),
    (120, 94, 240),
    (140, 86, 75),
    (23, 190, 207),
    (188, 189, 34),
    (127, 127, 127),
    (148, 103, 189),
    (255, 152, 150),
    (44, 160, 44),
    (214, 39, 40),
)
OBSTACLE_RGB = (60, 60, 60)
FREE_RGB = (250, 250, 250)
UNKNOWN_RGB = (215, 215, 215)
MEETING_RGB = (255, 200, 0)  # gold star
RENDEZVOUS_RGB = (220, 20, 60)  # crimson cross
TEXT_RGB = (20, 20, 20)
PAPER_RGB = (115, 115, 115)  # the paper's numbers in the report's figures
BACKEND_RGB = {"grid": (0, 114, 178), "bullet": (213, 94, 0)}  # compare: grid vs continuous
EXPLORED_ALPHA = 0.45  # tint of a cell explored by a robot: this much of the robot's colour
SECTOR_ALPHA = 0.07  # tint of an ARS/PRS sector wedge
TRAIL_SHADE = 0.75  # trajectories are drawn in the robot's colour darkened to this factor

# Legend labels shared by the plots and the video (same words, same order).
LABEL_TRAJECTORY = "trajectory"
LABEL_START = "start"
LABEL_ROBOT = "robot (now / end)"
LABEL_MEETING = "meeting"
LABEL_REGION = "region"
LABEL_MARGIN = "margin"
LABEL_SECTOR = "sector"
LABEL_RENDEZVOUS = "rendezvous"
LABEL_OBSTACLE = "obstacle"
LABEL_UNKNOWN = "unexplored"


def robot_rgb(robot_id: int) -> tuple[int, int, int]:
    """RGB 0-255 of a robot."""
    return ROBOT_COLOURS_RGB[robot_id % len(ROBOT_COLOURS_RGB)]


def robot_rgb01(robot_id: int) -> tuple[float, float, float]:
    """RGB 0-1 (matplotlib) of a robot."""
    r, g, b = robot_rgb(robot_id)
    return (r / 255.0, g / 255.0, b / 255.0)


def rgb01(rgb: tuple[int, int, int]) -> tuple[float, float, float]:
    """RGB 0-255 -> 0-1 (matplotlib)."""
    return (rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0)


def bgr(rgb: tuple[int, int, int]) -> tuple[int, int, int]:
    """RGB -> BGR (OpenCV's channel order)."""
    return (int(rgb[2]), int(rgb[1]), int(rgb[0]))


def shade(rgb: tuple[int, int, int], factor: float) -> tuple[int, int, int]:
    """The colour scaled towards black by ``factor`` in [0, 1]."""
    return (int(rgb[0] * factor), int(rgb[1] * factor), int(rgb[2] * factor))


def trail_rgb(robot_id: int) -> tuple[int, int, int]:
    """Colour of a robot's trajectory: its colour, darkened so it shows over its own tint."""
    return shade(robot_rgb(robot_id), TRAIL_SHADE)


def owner_palette(n_robots: int, alpha: float = EXPLORED_ALPHA) -> np.ndarray:
    """(n_robots + 1, 3) uint8 RGB lookup table indexed by ``owner + 1``: row 0 is unexplored."""
    free = np.array(FREE_RGB, np.float64)
    rows = [np.array(UNKNOWN_RGB, np.float64)]
    rows += [
        (1 - alpha) * free + alpha * np.array(robot_rgb(i), np.float64) for i in range(n_robots)
    ]
    return np.rint(np.stack(rows)).astype(np.uint8)


def owner_image(
    owner: np.ndarray,
    obstacles: np.ndarray,
    alpha: float = EXPLORED_ALPHA,
    n_robots: int | None = None,
) -> np.ndarray:
    """RGB uint8 image (rows, cols, 3), row 0 at the bottom of the world (flip to draw).

    Cells are tinted with the colour of the robot that sensed them first; unexplored cells
    light grey; obstacles dark. One table lookup, so it is cheap enough for every video frame.
    """
    n = int(owner.max()) + 1 if n_robots is None else n_robots
    lut = owner_palette(max(n, 1), alpha)
    idx = np.clip(owner.astype(np.int32) + 1, 0, len(lut) - 1)
    img = lut[idx]
    img[obstacles] = OBSTACLE_RGB
    return img


def scale_bar_length_m(width_m: float) -> float:
    """A round length (1, 2 or 5 x 10^k metres) of at most a quarter of the world's width."""
    target = max(width_m / 4.0, 1e-6)
    exp = math.floor(math.log10(target))
    best = 10.0**exp
    for mant in (1.0, 2.0, 5.0, 10.0):
        if mant * 10.0**exp <= target * (1 + 1e-9):
            best = mant * 10.0**exp
    return best


def format_length(length_m: float) -> str:
    """'5 m', '0.5 m', '20 cm' style label of a scale bar."""
    if length_m < 1.0:
        return f"{length_m * 100:g} cm"
    return f"{length_m:g} m"
