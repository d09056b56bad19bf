"""OpenCV drawing primitives shared by the map panel, the info column and the legend.

Coordinates with ``SHIFT`` fractional bits give sub-pixel, antialiased shapes. Colours are taken
as RGB (``render.style``) and converted to OpenCV's BGR here.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from bullet_search.render import style

FONT = cv2.FONT_HERSHEY_SIMPLEX
SHIFT = 4  # fractional bits of OpenCV drawing coordinates (sub-pixel, antialiased lines)


def text_scale(height_px: int) -> float:
    """OpenCV font scale for a panel height (never below what stays legible)."""
    return max(0.34, 0.42 * height_px / 480.0)


def line_px(height_px: int) -> int:
    """Text line height in pixels for a panel height."""
    return max(14, int(round(17 * height_px / 480.0)))


def put_text(
    img: np.ndarray,
    text: str,
    org: tuple[int, int],
    scale: float,
    colour_rgb: tuple[int, int, int] = style.TEXT_RGB,
    thickness: int = 1,
) -> None:
    if "±" not in text:  # OpenCV's Hershey fonts have no ±: drawn as + over a bar
        cv2.putText(img, text, org, FONT, scale, style.bgr(colour_rgb), thickness, cv2.LINE_AA)
        return
    x, y = org
    colour = style.bgr(colour_rgb)
    for k, part in enumerate(text.split("±")):
        if k:
            (pw, ph), _ = cv2.getTextSize("+", FONT, scale, thickness)
            cv2.putText(
                img, "+", (x, y - max(1, ph // 5)), FONT, scale, colour, thickness, cv2.LINE_AA
            )
            cv2.line(img, (x + 1, y), (x + pw - 1, y), colour, thickness, cv2.LINE_AA)
            x += pw
        if part:
            cv2.putText(img, part, (x, y), FONT, scale, colour, thickness, cv2.LINE_AA)
            x += cv2.getTextSize(part, FONT, scale, thickness)[0][0]


def label_box(img: np.ndarray, text: str, org: tuple[int, int], scale: float) -> None:
    """Text on a white, slightly transparent box (readable over any map)."""
    (tw, th), base = cv2.getTextSize(text, FONT, scale, 1)
    x, y = org
    x0, y0, x1, y1 = x - 3, y - th - 3, x + tw + 3, y + base + 1
    x0, y0 = max(x0, 0), max(y0, 0)
    roi = img[y0:y1, x0:x1]
    if roi.size:
        roi[:] = (0.25 * roi + 0.75 * 255).astype(np.uint8)
    put_text(img, text, org, scale)


def dashed_rect(
    img: np.ndarray, p0: np.ndarray, p1: np.ndarray, colour: tuple[int, int, int], dash_px: float
) -> None:
    """Dashed rectangle outline between pixel corners p0, p1 (float pixels)."""
    (x0, y0), (x1, y1) = p0, p1
    corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]
    one = 1 << SHIFT
    for (ax, ay), (bx, by) in zip(corners[:-1], corners[1:], strict=True):
        length = math.hypot(bx - ax, by - ay)
        n = max(1, int(length // (2 * dash_px)))
        for k in range(n):
            t0, t1 = (2 * k) / (2 * n), (2 * k + 1) / (2 * n)
            a = (int((ax + (bx - ax) * t0) * one), int((ay + (by - ay) * t0) * one))
            b = (int((ax + (bx - ax) * t1) * one), int((ay + (by - ay) * t1) * one))
            cv2.line(img, a, b, colour, 1, cv2.LINE_AA, SHIFT)


def draw_star(
    img: np.ndarray, centre_px: tuple[float, float], size_px: int, colour_rgb: tuple[int, int, int]
) -> None:
    """A filled five-pointed star with a dark outline (meetings)."""
    cx, cy = centre_px
    pts = []
    for k in range(10):
        r = size_px if k % 2 == 0 else size_px * 0.45
        a = -math.pi / 2 + k * math.pi / 5
        pts.append((cx + r * math.cos(a), cy + r * math.sin(a)))
    poly = np.rint(np.array(pts) * (1 << SHIFT)).astype(np.int32)
    cv2.fillPoly(img, [poly], style.bgr(colour_rgb), cv2.LINE_AA, SHIFT)
    cv2.polylines(img, [poly], True, (30, 30, 30), 1, cv2.LINE_AA, SHIFT)


def draw_cross(
    img: np.ndarray, centre_px: tuple[float, float], size_px: int, colour_rgb: tuple[int, int, int]
) -> None:
    """A thick tilted cross (rendezvous points)."""
    c = (int(round(centre_px[0])), int(round(centre_px[1])))
    cv2.drawMarker(img, c, (20, 20, 20), cv2.MARKER_TILTED_CROSS, size_px + 2, 4, cv2.LINE_AA)
    cv2.drawMarker(img, c, style.bgr(colour_rgb), cv2.MARKER_TILTED_CROSS, size_px, 2, cv2.LINE_AA)


def draw_robot(
    img: np.ndarray, centre_px: tuple[float, float], yaw_rad: float, radius_px: float, robot_id: int
) -> None:
    """A filled disc in the robot's colour with a dark rim and a heading tick."""
    one = 1 << SHIFT
    c = (int(centre_px[0] * one), int(centre_px[1] * one))
    r = int(radius_px * one)
    cv2.circle(img, c, r, style.bgr(style.robot_rgb(robot_id)), -1, cv2.LINE_AA, SHIFT)
    cv2.circle(img, c, r, (20, 20, 20), 1, cv2.LINE_AA, SHIFT)
    tip = (
        int((centre_px[0] + 1.9 * radius_px * math.cos(yaw_rad)) * one),
        int((centre_px[1] - 1.9 * radius_px * math.sin(yaw_rad)) * one),
    )
    cv2.line(img, c, tip, (20, 20, 20), max(1, int(radius_px / 3)), cv2.LINE_AA, SHIFT)


def draw_start(
    img: np.ndarray, centre_px: tuple[float, float], radius_px: float, robot_id: int
) -> None:
    """A hollow circle in the robot's trail colour."""
    one = 1 << SHIFT
    c = (int(centre_px[0] * one), int(centre_px[1] * one))
    cv2.circle(
        img, c, int(radius_px * one), style.bgr(style.trail_rgb(robot_id)), 2, cv2.LINE_AA, SHIFT
    )
