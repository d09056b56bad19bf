"""The video's map panel and frame layout, drawn with OpenCV (BGR uint8 images).

The map panel shows the world to scale, north up: explored cells tinted by the robot that
sensed them first, obstacles, strategy overlays (sectors, regions, margins, rendezvous points,
meetings), every robot's trajectory so far, its start and its current pose, and a scale bar.
A frame is [camera |] map panel | info column (``render.info``). Colours and labels come from
``render.style`` so frames and the run's PNG plots read alike.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import cv2
import numpy as np

from bullet_search.render import style
from bullet_search.render.draw import (
    FONT,
    SHIFT,
    dashed_rect,
    draw_cross,
    draw_robot,
    draw_star,
    draw_start,
    label_box,
    line_px,
    put_text,
    text_scale,
)
from bullet_search.render.overlays import Overlays, RectMark, sector_polygon_m

SEPARATOR_PX = 2
MIN_PANEL_PX = 120
MAX_PANEL_PX = 2160


def even(n: float) -> int:
    """Nearest even pixel count >= 2 (video encoders want even frame sizes)."""
    return max(2, int(round(n / 2.0)) * 2)


@dataclass(frozen=True)
class MapGeometry:
    """World metres <-> panel pixels: the search area fills the panel, north up."""

    width_m: float
    height_m: float
    height_px: int

    @property
    def px_per_m(self) -> float:
        return self.height_px / self.height_m

    @property
    def width_px(self) -> int:
        return even(self.width_m * self.px_per_m)

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) in pixels (OpenCV order)."""
        return (self.width_px, self.height_px)

    def to_px(self, xy_m: np.ndarray) -> np.ndarray:
        """(..., 2) metres -> float pixel coordinates (x right, y down)."""
        xy = np.asarray(xy_m, dtype=np.float64)
        sx = self.width_px / self.width_m
        sy = self.height_px / self.height_m
        return np.stack([xy[..., 0] * sx, self.height_px - xy[..., 1] * sy], axis=-1)

    def to_fixed(self, xy_m: np.ndarray) -> np.ndarray:
        """(..., 2) metres -> int32 pixel coordinates with ``SHIFT`` fractional bits."""
        return np.rint(self.to_px(xy_m) * (1 << SHIFT)).astype(np.int32)


@dataclass
class FrameState:
    """Everything one frame shows, independent of where it came from (live run or replay)."""

    step: int
    steps_total: int
    dt_s: float
    owner: np.ndarray  # (rows, cols) int16, robot that sensed each cell first, -1 none
    trails_m: np.ndarray  # (k, N, 2) positions from step 0 to now
    poses: np.ndarray  # (N, 3) current x_m, y_m, yaw_rad
    coverage_pct: np.ndarray  # (N,) coverage_i in % of A(tau)
    union_pct_of_free: float
    overlays: Overlays = field(default_factory=Overlays)
    title: str = ""
    coverage_history_pct: np.ndarray | None = None  # (k, N) coverage_i from step 0 to now


def draw_scale_bar(img: np.ndarray, geometry: MapGeometry) -> None:
    """A round-length bar with its label, bottom-left, on a white box."""
    length_m = style.scale_bar_length_m(geometry.width_m)
    bar_px = length_m * geometry.px_per_m
    h = geometry.height_px
    scale = text_scale(h)
    label = style.format_length(length_m)
    (tw, th), _ = cv2.getTextSize(label, FONT, scale, 1)
    pad = max(4, h // 80)
    x0, y1 = pad, h - pad
    box_w = int(max(bar_px, tw) + 2 * pad)
    box_h = th + 3 * pad + 4
    roi = img[y1 - box_h : y1, x0 : x0 + box_w]
    roi[:] = (0.25 * roi + 0.75 * 255).astype(np.uint8)
    bar_y = y1 - pad - 2
    cv2.rectangle(img, (x0 + pad, bar_y - 2), (int(x0 + pad + bar_px), bar_y + 1), (0, 0, 0), -1)
    put_text(img, label, (int(x0 + pad + bar_px / 2 - tw / 2), bar_y - pad), scale)


class MapPanel:
    """Draws the map panel of one frame; holds the world's static parts."""

    def __init__(
        self,
        obstacles: np.ndarray,
        cell_m: float,
        height_px: int,
        n_robots: int,
        robot_radius_m: float = 0.15,
    ) -> None:
        rows, cols = obstacles.shape
        self.obstacles = obstacles.astype(bool)
        self.geometry = MapGeometry(cols * cell_m, rows * cell_m, int(height_px))
        self.n_robots = n_robots
        if n_robots > 250:
            raise ValueError("the map panel draws at most 250 robots")
        # uint8 code per cell: 0 unexplored, 1 + robot id explored, 255 obstacle; one LUT call
        # turns codes into BGR (measured faster than indexing: benchmarks/results-timings.md).
        self.obstacle_code = np.where(self.obstacles, 255, 0).astype(np.uint8)
        lut = np.zeros((256, 1, 3), np.uint8)
        lut[: n_robots + 1, 0, :] = style.owner_palette(n_robots)[:, ::-1]
        lut[255, 0, :] = style.bgr(style.OBSTACLE_RGB)
        self.lut = lut
        self.robot_px = max(3.5, robot_radius_m * self.geometry.px_per_m)
        self.trail_px = 1 if height_px < 720 else 2

    @property
    def size(self) -> tuple[int, int]:
        return self.geometry.size

    def background(self, owner: np.ndarray) -> np.ndarray:
        """Explored cells by robot, unexplored grey, obstacles dark; BGR at panel size."""
        code = cv2.max((owner + 1).astype(np.uint8), self.obstacle_code)
        code = cv2.resize(cv2.flip(code, 0), self.geometry.size, interpolation=cv2.INTER_NEAREST)
        return cv2.LUT(cv2.merge([code, code, code]), self.lut)

    def _sectors(self, img: np.ndarray, overlays: Overlays) -> None:
        if not overlays.sectors:
            return
        g = self.geometry
        radius = 2.0 * math.hypot(g.width_m, g.height_m)
        tint = img.copy()
        outlines = []
        for sec in overlays.sectors:
            poly = g.to_fixed(np.array(sector_polygon_m(sec, radius)))
            colour = style.bgr(style.robot_rgb(sec.owner))
            cv2.fillPoly(tint, [poly], colour, cv2.LINE_AA, SHIFT)
            outlines.append((poly, colour))
        cv2.addWeighted(tint, style.SECTOR_ALPHA, img, 1 - style.SECTOR_ALPHA, 0, img)
        for poly, colour in outlines:
            cv2.polylines(img, [poly], True, colour, 1, cv2.LINE_AA, SHIFT)

    def _rect_px(self, rect: RectMark) -> tuple[np.ndarray, np.ndarray]:
        p0 = self.geometry.to_px(np.array([rect.x_m, rect.y_m + rect.height_m]))
        p1 = self.geometry.to_px(np.array([rect.x_m + rect.width_m, rect.y_m]))
        return p0, p1

    def _rects(self, img: np.ndarray, overlays: Overlays) -> None:
        one = 1 << SHIFT
        for rect in overlays.regions:
            p0, p1 = self._rect_px(rect)
            cv2.rectangle(
                img,
                tuple(np.rint(p0 * one).astype(int)),
                tuple(np.rint(p1 * one).astype(int)),
                style.bgr(style.robot_rgb(rect.owner)),
                2,
                cv2.LINE_AA,
                SHIFT,
            )
        for rect in overlays.margins:
            p0, p1 = self._rect_px(rect)
            dashed_rect(
                img,
                p0,
                p1,
                style.bgr(style.robot_rgb(rect.owner)),
                max(3.0, self.geometry.height_px / 120),
            )

    def _trails(self, img: np.ndarray, trails_m: np.ndarray) -> None:
        if trails_m.shape[0] < 2:
            return
        fixed = self.geometry.to_fixed(trails_m)
        for i in range(trails_m.shape[1]):
            pts = fixed[:, i, :]
            keep = np.ones(len(pts), dtype=bool)
            keep[1:] = np.any(pts[1:] != pts[:-1], axis=1)  # drop repeats (standing still)
            cv2.polylines(
                img,
                [pts[keep].reshape(-1, 1, 2)],
                False,
                style.bgr(style.trail_rgb(i)),
                self.trail_px,
                cv2.LINE_AA,
                SHIFT,
            )

    def draw(self, state: FrameState) -> np.ndarray:
        """The map panel of one frame (BGR uint8, ``size``)."""
        img = self.background(state.owner)
        g = self.geometry
        ov = state.overlays
        self._sectors(img, ov)
        self._rects(img, ov)
        self._trails(img, state.trails_m)
        if len(state.trails_m):
            for i, start in enumerate(g.to_px(state.trails_m[0])):
                draw_start(img, tuple(start), self.robot_px * 1.3, i)
        marker = max(6, int(g.height_px / 45))
        for p in ov.rendezvous:
            draw_cross(img, tuple(g.to_px(np.array([p.x_m, p.y_m]))), marker, style.RENDEZVOUS_RGB)
        for p in ov.meetings:
            draw_star(img, tuple(g.to_px(np.array([p.x_m, p.y_m]))), marker, style.MEETING_RGB)
        for i, (x, y, yaw) in enumerate(state.poses):
            draw_robot(img, tuple(g.to_px(np.array([x, y]))), float(yaw), self.robot_px, i)
        draw_scale_bar(img, g)
        label_box(img, "map", (6, line_px(g.height_px)), text_scale(g.height_px))
        return img


@dataclass(frozen=True)
class FrameLayout:
    """Sizes of one video frame: [camera |] map | info column, all ``height_px`` tall."""

    width_m: float
    height_m: float
    height_px: int
    with_camera: bool

    @property
    def map(self) -> MapGeometry:
        return MapGeometry(self.width_m, self.height_m, self.height_px)

    @property
    def info_width_px(self) -> int:
        return even(max(220, 0.55 * self.height_px))

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) of the whole frame in pixels."""
        panels = [self.map.width_px] * (2 if self.with_camera else 1) + [self.info_width_px]
        return (sum(panels) + SEPARATOR_PX * (len(panels) - 1), self.height_px)


def annotate_camera(
    img_bgr: np.ndarray, poses: np.ndarray, geometry: MapGeometry, radius_px: float
) -> None:
    """Rings in each robot's colour and its id around the robots of a camera image.

    At video scale a robot is a few pixels wide in the camera view; the ring finds it.
    """
    one = 1 << SHIFT
    scale = text_scale(geometry.height_px) * 0.85
    for i, (x, y, _) in enumerate(poses):
        px, py = geometry.to_px(np.array([x, y]))
        colour = style.bgr(style.robot_rgb(i))
        c = (int(px * one), int(py * one))
        cv2.circle(img_bgr, c, int(radius_px * 2.2 * one), (255, 255, 255), 3, cv2.LINE_AA, SHIFT)
        cv2.circle(img_bgr, c, int(radius_px * 2.2 * one), colour, 2, cv2.LINE_AA, SHIFT)
        org = label_origin(img_bgr.shape, f"R{i}", (px, py), radius_px * 2.2, scale)
        cv2.putText(img_bgr, f"R{i}", org, FONT, scale, (255, 255, 255), 3, cv2.LINE_AA)
        cv2.putText(img_bgr, f"R{i}", org, FONT, scale, colour, 1, cv2.LINE_AA)


def label_origin(
    shape: tuple[int, ...], text: str, centre_px: tuple[float, float], ring_px: float, scale: float
) -> tuple[int, int]:
    """Where a robot's label goes: up and right of its ring, or mirrored to the left / below
    when it would leave the image there (a robot by the east or north wall)."""
    (tw, th), base = cv2.getTextSize(text, FONT, scale, 3)
    height, width = shape[:2]
    px, py = centre_px
    x = px + ring_px + 2
    if x + tw > width - 1:
        x = px - ring_px - 2 - tw
    y = py - ring_px
    if y - th < 1:
        y = py + ring_px + th
    return int(min(max(x, 1), max(width - tw - 1, 1))), int(min(max(y, th + 1), height - base - 1))


def compose(panels: list[np.ndarray]) -> np.ndarray:
    """Panels side by side (same height), separated by thin dark lines."""
    h = panels[0].shape[0]
    sep = np.full((h, SEPARATOR_PX, 3), 40, np.uint8)
    parts: list[np.ndarray] = []
    for k, p in enumerate(panels):
        if k:
            parts.append(sep)
        parts.append(p)
    return np.ascontiguousarray(np.hstack(parts))
