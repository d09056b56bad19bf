"""The info column of a video frame: step, simulated time, coverage, legend, progress chart."""

from __future__ import annotations

import math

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
    line_px,
    put_text,
    text_scale,
)
from bullet_search.render.panel import FrameState, even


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
        cv2.rectangle(
            img,
            (x + 1, cy - half + 2),
            (x + size - 1, cy + half - 2),
            style.bgr(style.robot_rgb(0)),
            2,
        )
    elif kind == "margins":
        dashed_rect(
            img,
            np.array([x + 1.0, cy - half + 2.0]),
            np.array([x + size - 1.0, cy + half - 2.0]),
            style.bgr(style.robot_rgb(0)),
            2.5,
        )
    elif kind == "sectors":
        pts = np.array([[x, cy + half - 1], [x + size, cy + half - 1], [x + size, cy - half + 1]])
        tint = (
            np.array(style.FREE_RGB) * (1 - style.SECTOR_ALPHA)
            + np.array(style.robot_rgb(0)) * style.SECTOR_ALPHA
        )
        red, green, blue = (int(v) for v in tint)
        cv2.fillPoly(img, [pts.astype(np.int32)], style.bgr((red, green, blue)))
        cv2.polylines(img, [pts.astype(np.int32)], True, style.bgr(style.robot_rgb(0)), 1)
    elif kind in ("obstacle", "unknown"):
        rgb = style.OBSTACLE_RGB if kind == "obstacle" else style.UNKNOWN_RGB
        cv2.rectangle(
            img, (x + 1, cy - half + 1), (x + size - 1, cy + half - 1), style.bgr(rgb), -1
        )
        cv2.rectangle(
            img, (x + 1, cy - half + 1), (x + size - 1, cy + half - 1), (120, 120, 120), 1
        )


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
        self.width_px = even(width_px if width_px is not None else max(200, 0.5 * height_px))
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
        put_text(img, f"team coverage {mean:.1f} ± {std:.1f} %", (pad, y), s, thickness=2)
        y += line
        put_text(
            img,
            f"of A(tau) per robot; union {state.union_pct_of_free:.1f} % of free",
            (pad, y),
            s * 0.85,
        )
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
        put_text(
            img,
            f"step {state.steps_total}",
            (x1 - int(4.5 * self.line), bottom + self.line - 4),
            self.scale * 0.75,
        )
        steps = np.arange(len(hist))
        xs = x0 + (x1 - x0) * steps / max(state.steps_total, 1)
        one = 1 << SHIFT
        for i in range(hist.shape[1]):
            ys = bottom - (bottom - top) * hist[:, i] / peak
            pts = np.rint(np.stack([xs, ys], axis=1) * one).astype(np.int32)
            cv2.polylines(
                img,
                [pts.reshape(-1, 1, 2)],
                False,
                style.bgr(style.robot_rgb(i)),
                1,
                cv2.LINE_AA,
                SHIFT,
            )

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
                cv2.rectangle(
                    img,
                    (bx0, cy - sw + 2),
                    (int(bx0 + frac * (bx1 - bx0)), cy - 2),
                    style.bgr(style.robot_rgb(i)),
                    -1,
                )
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
