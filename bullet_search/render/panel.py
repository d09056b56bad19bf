"""The video's map panel and info column, drawn with OpenCV (BGR uint8 images).

The map panel shows the world to scale, north up: explored cells tinted by the robot that
sensed them first, obstacles, strategy overlays (sectors, regions, margins, rendezvous points,
meetings), every robot's trajectory so far, its start and its current pose, and a scale bar.
The info column beside it holds the step, the elapsed simulated time, the team's coverage,
each robot's coverage with a bar, and the legend. Colours and labels come from
``render.style`` so frames and the run's PNG plots read alike.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import cv2
import numpy as np

from bullet_search.render import style
from bullet_search.render.overlays import Overlays, RectMark, sector_polygon_m

FONT = cv2.FONT_HERSHEY_SIMPLEX
SHIFT = 4  # fractional bits of OpenCV drawing coordinates (sub-pixel, antialiased lines)
SEPARATOR_PX = 2
MIN_PANEL_PX = 120
MAX_PANEL_PX = 2160


def _even(n: float) -> int:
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
        return _even(self.width_m * self.px_per_m)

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


def text_scale(height_px: int) -> float:
    """OpenCV font scale for a panel height (never below what stays legible)."""
    return max(0.34, 0.42 * height_px / 480.0)


def line_px(height_px: int) -> int:
    """Text line height in pixels for a panel height."""
    return max(14, int(round(17 * height_px / 480.0)))


def put_text(img: np.ndarray, text: str, org: tuple[int, int], scale: float,
             colour_rgb: tuple[int, int, int] = style.TEXT_RGB, thickness: int = 1) -> None:
    cv2.putText(img, text, org, FONT, scale, style.bgr(colour_rgb), thickness, cv2.LINE_AA)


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


def _dashed_rect(img: np.ndarray, p0: np.ndarray, p1: np.ndarray, colour: tuple[int, int, int],
                 dash_px: float) -> None:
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


def draw_star(img: np.ndarray, centre_px: tuple[float, float], size_px: int,
              colour_rgb: tuple[int, int, int]) -> None:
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


def draw_cross(img: np.ndarray, centre_px: tuple[float, float], size_px: int,
               colour_rgb: tuple[int, int, int]) -> None:
    """A thick tilted cross (rendezvous points)."""
    c = (int(round(centre_px[0])), int(round(centre_px[1])))
    cv2.drawMarker(img, c, (20, 20, 20), cv2.MARKER_TILTED_CROSS, size_px + 2, 4, cv2.LINE_AA)
    cv2.drawMarker(img, c, style.bgr(colour_rgb), cv2.MARKER_TILTED_CROSS, size_px, 2,
                   cv2.LINE_AA)


def draw_robot(img: np.ndarray, centre_px: tuple[float, float], yaw_rad: float, radius_px: float,
               robot_id: int) -> None:
    """A filled disc in the robot's colour with a dark rim and a heading tick."""
    one = 1 << SHIFT
    c = (int(centre_px[0] * one), int(centre_px[1] * one))
    r = int(radius_px * one)
    cv2.circle(img, c, r, style.bgr(style.robot_rgb(robot_id)), -1, cv2.LINE_AA, SHIFT)
    cv2.circle(img, c, r, (20, 20, 20), 1, cv2.LINE_AA, SHIFT)
    tip = (int((centre_px[0] + 1.9 * radius_px * math.cos(yaw_rad)) * one),
           int((centre_px[1] - 1.9 * radius_px * math.sin(yaw_rad)) * one))
    cv2.line(img, c, tip, (20, 20, 20), max(1, int(radius_px / 3)), cv2.LINE_AA, SHIFT)


def draw_start(img: np.ndarray, centre_px: tuple[float, float], radius_px: float,
               robot_id: int) -> None:
    """A hollow circle in the robot's trail colour."""
    one = 1 << SHIFT
    c = (int(centre_px[0] * one), int(centre_px[1] * one))
    cv2.circle(img, c, int(radius_px * one), style.bgr(style.trail_rgb(robot_id)), 2,
               cv2.LINE_AA, SHIFT)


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
    roi = img[y1 - box_h:y1, x0:x0 + box_w]
    roi[:] = (0.25 * roi + 0.75 * 255).astype(np.uint8)
    bar_y = y1 - pad - 2
    cv2.rectangle(img, (x0 + pad, bar_y - 2), (int(x0 + pad + bar_px), bar_y + 1), (0, 0, 0), -1)
    put_text(img, label, (int(x0 + pad + bar_px / 2 - tw / 2), bar_y - pad), scale)


class MapPanel:
    """Draws the map panel of one frame; holds the world's static parts."""

    def __init__(self, obstacles: np.ndarray, cell_m: float, height_px: int, n_robots: int,
                 robot_radius_m: float = 0.15) -> None:
        rows, cols = obstacles.shape
        self.obstacles = obstacles.astype(bool)
        self.geometry = MapGeometry(cols * cell_m, rows * cell_m, int(height_px))
        self.n_robots = n_robots
        if n_robots > 250:
            raise ValueError("the map panel draws at most 250 robots")
        # uint8 code per cell: 0 unexplored, 1 + robot id explored, 255 obstacle; one LUT call
        # turns codes into BGR (about 1 ms per 480 x 600 frame instead of ~10 ms of indexing).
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
            cv2.rectangle(img, tuple(np.rint(p0 * one).astype(int)),
                          tuple(np.rint(p1 * one).astype(int)),
                          style.bgr(style.robot_rgb(rect.owner)), 2, cv2.LINE_AA, SHIFT)
        for rect in overlays.margins:
            p0, p1 = self._rect_px(rect)
            _dashed_rect(img, p0, p1, style.bgr(style.robot_rgb(rect.owner)),
                         max(3.0, self.geometry.height_px / 120))

    def _trails(self, img: np.ndarray, trails_m: np.ndarray) -> None:
        if trails_m.shape[0] < 2:
            return
        fixed = self.geometry.to_fixed(trails_m)
        for i in range(trails_m.shape[1]):
            pts = fixed[:, i, :]
            keep = np.ones(len(pts), dtype=bool)
            keep[1:] = np.any(pts[1:] != pts[:-1], axis=1)  # drop repeats (standing still)
            cv2.polylines(img, [pts[keep].reshape(-1, 1, 2)], False,
                          style.bgr(style.trail_rgb(i)), self.trail_px, cv2.LINE_AA, SHIFT)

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


def _legend_symbol(img: np.ndarray, kind: str, x: int, y: int, size: int) -> None:
    """Draw the legend symbol of ``kind`` in a size x size box whose centre-left is (x, y)."""
    half = size // 2
    cx, cy = x + half, y
    if kind == "trajectory":
        cv2.line(img, (x, cy), (x + size, cy), style.bgr(style.trail_rgb(0)), 2, cv2.LINE_AA)
    elif kind == "start":
        draw_start(img, (cx, cy), half * 0.6, 0)
    elif kind == "robot":
        draw_robot(img, (cx, cy), 0.0, half * 0.55, 0)
    elif kind == "meetings":
        draw_star(img, (cx, cy), half, style.MEETING_RGB)
    elif kind == "rendezvous":
        draw_cross(img, (cx, cy), size - 2, style.RENDEZVOUS_RGB)
    elif kind == "regions":
        cv2.rectangle(img, (x + 1, cy - half + 2), (x + size - 1, cy + half - 2),
                      style.bgr(style.robot_rgb(0)), 2)
    elif kind == "margins":
        _dashed_rect(img, np.array([x + 1.0, cy - half + 2.0]),
                     np.array([x + size - 1.0, cy + half - 2.0]),
                     style.bgr(style.robot_rgb(0)), 2.5)
    elif kind == "sectors":
        pts = np.array([[x, cy + half - 1], [x + size, cy + half - 1], [x + size, cy - half + 1]])
        tint = np.array(style.FREE_RGB) * (1 - style.SECTOR_ALPHA) + np.array(
            style.robot_rgb(0)) * style.SECTOR_ALPHA
        cv2.fillPoly(img, [pts.astype(np.int32)], style.bgr(tuple(int(v) for v in tint)))
        cv2.polylines(img, [pts.astype(np.int32)], True, style.bgr(style.robot_rgb(0)), 1)
    elif kind in ("obstacle", "unknown"):
        rgb = style.OBSTACLE_RGB if kind == "obstacle" else style.UNKNOWN_RGB
        cv2.rectangle(img, (x + 1, cy - half + 1), (x + size - 1, cy + half - 1), style.bgr(rgb),
                      -1)
        cv2.rectangle(img, (x + 1, cy - half + 1), (x + size - 1, cy + half - 1), (120, 120, 120),
                      1)


LEGEND_ORDER: tuple[tuple[str, str], ...] = (
    ("robot", style.LABEL_ROBOT),
    ("start", style.LABEL_START),
    ("trajectory", style.LABEL_TRAJECTORY),
    ("meetings", style.LABEL_MEETING),
    ("rendezvous", style.LABEL_RENDEZVOUS),
    ("regions", style.LABEL_REGION),
    ("margins", style.LABEL_MARGIN),
    ("sectors", style.LABEL_SECTOR),
    ("obstacle", style.LABEL_OBSTACLE),
    ("unknown", style.LABEL_UNKNOWN),
)
ALWAYS_IN_LEGEND = frozenset({"robot", "start", "trajectory", "obstacle", "unknown"})


class InfoColumn:
    """Step, simulated time, team coverage, per-robot coverage bars and the legend."""

    def __init__(self, height_px: int, n_robots: int, width_px: int | None = None) -> None:
        self.height_px = int(height_px)
        self.n_robots = n_robots
        self.width_px = _even(width_px if width_px is not None else max(200, 0.5 * height_px))
        self.scale = text_scale(self.height_px)
        self.line = line_px(self.height_px)
        self.legend_kinds: set[str] = set(ALWAYS_IN_LEGEND)

    @property
    def size(self) -> tuple[int, int]:
        return (self.width_px, self.height_px)

    def draw(self, state: FrameState) -> np.ndarray:
        img = np.full((self.height_px, self.width_px, 3), 255, np.uint8)
        s, line, pad = self.scale, self.line, max(6, self.width_px // 30)
        y = line
        if state.title:
            for part in state.title.split("\n"):
                put_text(img, part, (pad, y), s, thickness=1)
                y += line
        elapsed, total = state.step * state.dt_s, state.steps_total * state.dt_s
        put_text(img, f"step {state.step} / {state.steps_total}", (pad, y), s * 1.1, thickness=2)
        y += line
        put_text(img, f"time {elapsed:.1f} s / {total:.1f} s (simulated)", (pad, y), s)
        y += line
        cov = np.asarray(state.coverage_pct, dtype=float)
        mean, std = (float(cov.mean()), float(cov.std())) if cov.size else (0.0, 0.0)
        put_text(img, f"team coverage {mean:.1f} +/- {std:.1f} %", (pad, y), s, thickness=2)
        y += line
        put_text(img, f"of A(tau) per robot; union {state.union_pct_of_free:.1f} % of free",
                 (pad, y), s * 0.85)
        y += int(line * 1.3)
        y = self._robot_rows(img, cov, y, pad)
        y += line // 2
        self.legend_kinds |= state.overlays.kinds()
        y = self._legend(img, y, pad)
        if state.coverage_history_pct is not None:
            self._progress(img, state, y + line // 2, pad)
        return img

    def _progress(self, img: np.ndarray, state: FrameState, y0: int, pad: int) -> None:
        """Each robot's coverage over time (as progress.png), x axis = the whole run."""
        hist = np.asarray(state.coverage_history_pct, dtype=float)
        y1 = self.height_px - self.line
        x0, x1 = pad + int(2.2 * self.line), self.width_px - pad
        if y1 - y0 < 3 * self.line or x1 - x0 < 40 or hist.size == 0:
            return
        put_text(img, "coverage over time", (pad, y0), self.scale * 0.9)
        top, bottom = y0 + self.line // 2, y1
        peak = max(10.0, math.ceil(float(hist.max()) / 10.0) * 10.0)
        cv2.rectangle(img, (x0, top), (x1, bottom), (200, 200, 200), 1)
        put_text(img, f"{peak:g}%", (pad, top + self.line // 2), self.scale * 0.75)
        put_text(img, "0", (x0 - self.line // 2 - 4, bottom), self.scale * 0.75)
        put_text(img, f"step {state.steps_total}", (x1 - int(4.5 * self.line), bottom + self.line - 4),
                 self.scale * 0.75)
        steps = np.arange(len(hist))
        xs = x0 + (x1 - x0) * steps / max(state.steps_total, 1)
        one = 1 << SHIFT
        for i in range(hist.shape[1]):
            ys = bottom - (bottom - top) * hist[:, i] / peak
            pts = np.rint(np.stack([xs, ys], axis=1) * one).astype(np.int32)
            cv2.polylines(img, [pts.reshape(-1, 1, 2)], False, style.bgr(style.robot_rgb(i)), 1,
                          cv2.LINE_AA, SHIFT)

    def _robot_rows(self, img: np.ndarray, cov: np.ndarray, y: int, pad: int) -> int:
        n = len(cov)
        cols = 1 if n <= 8 else 2
        col_w = (self.width_px - 2 * pad) // cols
        rows = math.ceil(n / cols)
        sw = max(8, self.line - 6)
        for i, pct in enumerate(cov):
            cx = pad + (i // rows) * col_w
            cy = y + (i % rows) * self.line
            cv2.rectangle(img, (cx, cy - sw), (cx + sw, cy), style.bgr(style.robot_rgb(i)), -1)
            text = f"R{i} {pct:5.1f} %"
            put_text(img, text, (cx + sw + 4, cy - 1), self.scale)
            (tw, _), _ = cv2.getTextSize(text, FONT, self.scale, 1)
            bx0 = cx + sw + 10 + tw
            bx1 = cx + col_w - 6
            if bx1 - bx0 > 10:
                frac = min(max(pct, 0.0), 100.0) / 100.0
                cv2.rectangle(img, (bx0, cy - sw + 2), (bx1, cy - 2), (225, 225, 225), -1)
                cv2.rectangle(img, (bx0, cy - sw + 2), (int(bx0 + frac * (bx1 - bx0)), cy - 2),
                              style.bgr(style.robot_rgb(i)), -1)
        return y + rows * self.line

    def _legend(self, img: np.ndarray, y: int, pad: int) -> int:
        items = [(k, label) for k, label in LEGEND_ORDER if k in self.legend_kinds]
        sym = max(10, self.line - 4)
        room = (self.height_px - y) // self.line
        cols = 1 if len(items) <= room else 2
        col_w = (self.width_px - 2 * pad) // cols
        rows = math.ceil(len(items) / cols)
        for j, (kind, label) in enumerate(items):
            cx = pad + (j // rows) * col_w
            cy = y + (j % rows) * self.line
            _legend_symbol(img, kind, cx, cy - sym // 2 + 2, sym)
            put_text(img, label, (cx + sym + 6, cy + 2), self.scale * 0.9)
        return y + rows * self.line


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
        return _even(max(220, 0.55 * self.height_px))

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) of the whole frame in pixels."""
        panels = [self.map.width_px] * (2 if self.with_camera else 1) + [self.info_width_px]
        return (sum(panels) + SEPARATOR_PX * (len(panels) - 1), self.height_px)


def annotate_camera(img_bgr: np.ndarray, poses: np.ndarray, geometry: MapGeometry,
                    radius_px: float) -> None:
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
        org = (int(px + radius_px * 2.2 + 2), int(py - radius_px * 2.2))
        cv2.putText(img_bgr, f"R{i}", org, FONT, scale, (255, 255, 255), 3, cv2.LINE_AA)
        cv2.putText(img_bgr, f"R{i}", org, FONT, scale, colour, 1, cv2.LINE_AA)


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
