"""Where a generated world's robots start: ``centre``, ``wall``, ``corner`` or ``X,Y`` metres.

A place becomes a ``start_zone`` like the shipped worlds' (worlds/README.md): each run draws
the start area's centre uniformly in the zone from its seed (``world.start``). The zone is a
square of the start area's side (2 m in a 24 m x 30 m world) centred on the place, cut to the
centres that keep the whole start area ``EDGE_MARGIN_M`` inside the search area; the fixed
``start_area`` is centred on the place itself.

- ``centre``: the world's middle (world1's start);
- ``wall``: midway along the south wall, the start area 0.5-2.5 m from it (world2's start);
- ``corner``: the south-west corner, the start area 0.5-2.5 m from both walls;
- ``X,Y``: the place in metres; it must leave the start area inside the world.

The named places are ``X,Y`` shorthands: ``wall`` is ``(W/2, m + s)`` and ``corner`` is
``(m + s, m + s)`` with m = ``EDGE_MARGIN_M`` and s the start area's side.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from bullet_search.config import did_you_mean
from bullet_search.errors import InputError
from bullet_search.world.model import StartArea

PLACES = ("centre", "wall", "corner")
EDGE_MARGIN_M = 0.5
"""The start area's least distance from the boundary walls (world2 starts 0.5 m from one)."""


@dataclass(frozen=True)
class StartPlace:
    """A parsed ``--start``: a named place, or ``point_m`` = (X, Y) in metres."""

    name: str  # "centre", "wall", "corner" or "X,Y" as given
    point_m: tuple[float, float] | None = None

    @property
    def label(self) -> str:
        """What the world file's header and description say (``wall``, ``3.5,20``)."""
        if self.point_m is None:
            return self.name
        return f"{self.point_m[0]:g},{self.point_m[1]:g}"


def parse_start_place(text: str) -> StartPlace:
    """``centre``, ``wall``, ``corner`` or ``X,Y``; anything else is a one-line InputError."""
    text = str(text).strip()
    if text in PLACES:
        return StartPlace(text)
    if "," in text:
        parts = text.split(",")
        try:
            x, y = (float(p) for p in parts)
        except ValueError:
            raise InputError(f"--start {text!r}: X,Y must be two numbers in metres") from None
        if not (math.isfinite(x) and math.isfinite(y)):
            raise InputError(f"--start {text!r}: X,Y must be finite numbers in metres")
        return StartPlace(text, (x, y))
    raise InputError(
        f"--start {text!r}: unknown place{did_you_mean(text, PLACES)}; choose from "
        f"{', '.join(PLACES)} or give X,Y in metres"
    )


def place_point_m(
    place: StartPlace, width_m: float, height_m: float, side_m: float
) -> tuple[float, float]:
    """The place in metres, checked: the start area (``side_m`` square) centred there must lie
    ``EDGE_MARGIN_M`` inside the ``width_m`` x ``height_m`` search area."""
    reach = EDGE_MARGIN_M + side_m / 2.0  # least distance of the centre from a wall
    if place.point_m is None:
        near = EDGE_MARGIN_M + side_m  # the zone's side is side_m: its near edge at `reach`
        return {
            "centre": (width_m / 2.0, height_m / 2.0),
            "wall": (width_m / 2.0, near),
            "corner": (near, near),
        }[place.name]
    x, y = place.point_m
    if not (0.0 <= x <= width_m and 0.0 <= y <= height_m):
        raise InputError(
            f"--start {place.label}: outside the {width_m:g} x {height_m:g} m world "
            f"(x 0..{width_m:g}, y 0..{height_m:g})"
        )
    if not (reach <= x <= width_m - reach and reach <= y <= height_m - reach):
        raise InputError(
            f"--start {place.label}: the {side_m:g} m start area there would reach into the "
            f"boundary wall; keep X in {reach:g}..{width_m - reach:g} and Y in "
            f"{reach:g}..{height_m - reach:g}"
        )
    return (x, y)


def start_zone_for(
    place: StartPlace, width_m: float, height_m: float, side_m: float
) -> tuple[tuple[float, float], StartArea]:
    """(start area centre, start zone) for ``place``: the zone is the ``side_m`` square around
    the place cut to the centres that keep the start area ``EDGE_MARGIN_M`` inside the world."""
    x, y = place_point_m(place, width_m, height_m, side_m)
    reach = EDGE_MARGIN_M + side_m / 2.0
    x0, x1 = max(x - side_m / 2.0, reach), min(x + side_m / 2.0, width_m - reach)
    y0, y1 = max(y - side_m / 2.0, reach), min(y + side_m / 2.0, height_m - reach)
    zone = StartArea(
        center_m=(round((x0 + x1) / 2.0, 3), round((y0 + y1) / 2.0, 3)),
        size_m=(round(x1 - x0, 3), round(y1 - y0, 3)),
    )
    return (round(x, 3), round(y, 3)), zone
