"""Margins (paper section III-E): the strip of width m a robot explores on its way out.

The leader leaves margins of width m >= 2r between regions; the margin M_i of a region X_i is
the ring of width m around it, so M_i U X_i is X_i grown by m on every side and has the area of
eq. 10 (for a square region), and sweeping the ring with lanes 2r apart takes tau0 of eq. 9.

When X_i turns out partly inaccessible and its robot leaves for a fresh region, "once in a
margin, the robot considers the margin as an exploration region and explores it entirely before
moving to its fresh exploration region" (section III-E): by default (``margin_sweep="ring"``)
the robot sweeps the whole ring, piece by piece (``margin_ring``, ``ring_order``: from the piece
nearest it round to the side facing the fresh region, "a path ... to its new exploration
region"), each piece a zigzag of width m; its time is tau0 of eq. 9. The variant
``margin_sweep="strip"`` takes only the side of the ring facing the direction of the fresh
region (the side of X_i whose outward normal is nearest that direction).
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


def margin_ring(region: Region, margin_m: float) -> dict[str, Region]:
    """The ring M_i of width ``margin_m`` round ``region`` as four rectangles, by side: east
    and west the full height of the grown region (corners included), north and south the
    region's width. Together they tile (X_i grown by m) minus X_i: eq. 10's M_i."""
    x, y, w, h = region.x_m, region.y_m, region.width_m, region.height_m
    m = margin_m
    pieces = {
        "east": (x + w, y - m, m, h + 2 * m),
        "north": (x, y + h, w, m),
        "west": (x - m, y - m, m, h + 2 * m),
        "south": (x, y - m, w, m),
    }
    return {k: Region(*v, region.owner, region.assigned_step) for k, v in pieces.items()}


def ring_order(pieces: dict[str, Region], xy_m: np.ndarray, last: str) -> list[str]:
    """The ring's sides in the order a robot at ``xy_m`` sweeps them, ending with ``last``
    (the side facing its fresh region): from the piece nearest the robot (other than
    ``last``) round the ring, the way that ends at ``last``; when ``last`` is opposite that
    piece, the nearer of the two others next. Only the sides in ``pieces`` are ordered."""
    ring = [s for s in SIDES if s in pieces]
    if not ring:
        return []
    if last not in ring:
        last = ring[-1]
    others = [s for s in ring if s != last]
    if not others:
        return [last]
    first = min(others, key=lambda s: (pieces[s].distance_to_m(xy_m), SIDES.index(s)))
    i, j = SIDES.index(first), SIDES.index(last)
    forward = [SIDES[(i + k) % 4] for k in range(4)]  # first, then counter-clockwise
    backward = [SIDES[(i - k) % 4] for k in range(4)]
    for way in (forward, backward):
        order = [s for s in way[: way.index(SIDES[j]) + 1] if s in pieces]
        if len(order) == len(ring):
            return order
    # ``last`` is opposite ``first``: one jump across is needed; the nearer neighbour first
    rest = sorted(
        (s for s in ring if s not in (first, last)),
        key=lambda s: (pieces[s].distance_to_m(xy_m), SIDES.index(s)),
    )
    return [first, *rest, last]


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
