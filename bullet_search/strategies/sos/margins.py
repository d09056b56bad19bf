"""Margins (paper section III-E): the strip of width m a robot explores on its way out.

The leader leaves margins of width m >= 2r between regions; the margin M_i of a region X_i is
the ring of width m around it, so M_i U X_i is X_i grown by m on every side and has the area of
eq. 10 (for a square region), and sweeping the ring with lanes 2r apart takes tau0 of eq. 9.

When X_i turns out partly inaccessible and its robot leaves for a fresh region, "a margin is a
path from the current location of the robot to its new exploration region": the robot takes
the side of the ring that faces the direction of the fresh region (the side of X_i whose outward
normal is nearest that direction), explores that strip entirely (a zigzag of width m), then
travels on. It budgets the strip's sweep time -- one side of the ring, at most tau0 -- before
sizing the fresh region, so the fresh region's area is eq. 7 evaluated after the margin.
"""

from __future__ import annotations

import math

import numpy as np

from bullet_search.strategies.sos.region import Region

SIDES = ("east", "north", "west", "south")
_NORMALS = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])


def facing_side(direction: np.ndarray) -> str:
    """The side of a rectangle whose outward normal is nearest the direction (ties: east first)."""
    d = np.asarray(direction, dtype=float).reshape(2)
    return SIDES[int(np.argmax(_NORMALS @ d))]


def margin_strip(region: Region, side: str, margin_m: float) -> Region:
    """The strip of width ``margin_m`` outside ``region`` along one side (same owner)."""
    x, y, w, h = region.x_m, region.y_m, region.width_m, region.height_m
    strips = {
        "east": (x + w, y, margin_m, h),
        "west": (x - margin_m, y, margin_m, h),
        "north": (x, y + h, w, margin_m),
        "south": (x, y - margin_m, w, margin_m),
    }
    sx, sy, sw, sh = strips[side]
    return Region(sx, sy, sw, sh, region.owner, region.assigned_step)


def strip_sweep_steps(
    strip: Region, unknown_share: float, lane_width_m: float, step_m: float
) -> float:
    """Steps to sweep the strip's unknown part with lanes ``lane_width_m`` apart (eq. 7's rate)."""
    return unknown_share * strip.area_m2 / (lane_width_m * step_m)


def rect_dict(region: Region, kind: str, step: int, **extra: object) -> dict:
    """The ``outputs`` entry of a region or margin, as ``render.overlays`` reads it."""
    out: dict[str, object] = {
        "owner": region.owner,
        "kind": kind,
        "step": int(step),
        "lower_left_m": [round(region.x_m, 6), round(region.y_m, 6)],
        "width_m": round(region.width_m, 6),
        "height_m": round(region.height_m, 6),
    }
    for key, value in extra.items():
        out[key] = round(value, 6) if isinstance(value, float) and math.isfinite(value) else value
    return out
