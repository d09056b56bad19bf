"""Strategy overlays (sectors, regions, margins, rendezvous, meetings) read from plain dicts.

Strategies report them through ``Strategy.outputs`` (saved as ``result.json``'s
``strategy_outputs``) and the coordinator through ``meetings_dicts()``. The plots and the video
both draw from the dataclasses here, so they show the same things the same way. Entries
missing a field they need, or holding something other than finite numbers of a sane size
(``MAX_ABS_M``) and whole steps and owners, are skipped, as are lists that are not lists (an
overlay is decoration, never a reason to fail; a replayed result.json may hold anything).

Keys read (the contract with the strategies):

- ``sectors``: ``owner``, ``apex_m`` [x, y], ``start_rad``, ``end_rad`` (counter-clockwise,
  ``end_rad - start_rad`` is the width; ``apex``/``start_angle``/``end_angle`` also accepted);
- ``regions`` and ``margins``: ``owner``, ``lower_left_m`` [x, y] (or ``x_m``, ``y_m``),
  ``width_m``, ``height_m``;
- ``rendezvous``: ``point_m`` [x, y], ``step``;
- meetings: ``position_m`` [x, y], ``step``;
- any entry may carry ``step`` (or ``assigned_step``): when it appeared (replays use it).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class SectorMark:
    owner: int
    apex_m: tuple[float, float]
    start_rad: float
    width_rad: float
    step: int | None = None  # when it was planned (None: unknown)


@dataclass(frozen=True)
class RectMark:
    owner: int
    x_m: float
    y_m: float
    width_m: float
    height_m: float
    step: int | None = None  # when it was assigned (None: unknown)


@dataclass(frozen=True)
class PointMark:
    x_m: float
    y_m: float
    step: int | None = None


@dataclass
class Overlays:
    """Everything drawn over the map besides explored cells and trajectories."""

    sectors: list[SectorMark] = field(default_factory=list)
    regions: list[RectMark] = field(default_factory=list)
    margins: list[RectMark] = field(default_factory=list)
    rendezvous: list[PointMark] = field(default_factory=list)
    meetings: list[PointMark] = field(default_factory=list)

    def kinds(self) -> set[str]:
        """Names of the non-empty overlay kinds (for the legend)."""
        return {
            k
            for k in ("sectors", "regions", "margins", "rendezvous", "meetings")
            if getattr(self, k)
        }

    def until(self, step: int) -> Overlays:
        """Only the marks stamped at or before ``step`` (unstamped ones are kept): for replays,
        which know the run's final overlays and the step each one appeared."""

        def keep(items: list[Any]) -> list[Any]:
            return [m for m in items if m.step is None or m.step <= step]

        return Overlays(
            keep(self.sectors),
            keep(self.regions),
            keep(self.margins),
            keep(self.rendezvous),
            keep(self.meetings),
        )


MAX_ABS_M = 1e6
"""Coordinates and sizes beyond this (metres) are not drawn: no map is that large."""


def _num(value: Any) -> float | None:
    """A finite number no larger than ``MAX_ABS_M`` in size, else None (bools are not numbers)."""
    if isinstance(value, bool):
        return None
    try:
        v = float(value)
    except (TypeError, ValueError, OverflowError):
        return None
    return v if math.isfinite(v) and abs(v) <= MAX_ABS_M else None


def _xy(value: Any) -> tuple[float, float] | None:
    try:
        x, y = _num(value[0]), _num(value[1])
    except (TypeError, IndexError, KeyError):
        return None
    return None if x is None or y is None else (x, y)


def _first(entry: dict[str, Any], *keys: str) -> Any:
    for key in keys:
        if key in entry and entry[key] is not None:
            return entry[key]
    return None


def _whole(value: Any) -> int | None:
    """A whole number >= 0 (a step, a robot id), else None."""
    v = _num(value)
    return int(v) if v is not None and v >= 0 and v == int(v) else None


def _step(entry: dict[str, Any]) -> int | None:
    step = _first(entry, "step", "assigned_step")
    return None if step is None else _whole(step)


def _owner(entry: dict[str, Any]) -> int | None:
    owner = entry.get("owner")
    return None if owner is None else _whole(owner)


def parse_sector(entry: dict[str, Any]) -> SectorMark | None:
    apex = _xy(_first(entry, "apex_m", "apex"))
    start = _num(_first(entry, "start_rad", "start_angle"))
    end = _num(_first(entry, "end_rad", "end_angle"))
    owner = _owner(entry)
    if apex is None or start is None or end is None or owner is None:
        return None
    width = end - start
    if width <= 0:
        width = math.fmod(width, TWO_PI) + TWO_PI
    return SectorMark(owner, apex, start, min(width, TWO_PI), _step(entry))


def parse_rect(entry: dict[str, Any]) -> RectMark | None:
    ll = (
        _xy(entry["lower_left_m"])
        if "lower_left_m" in entry
        else _xy((entry.get("x_m"), entry.get("y_m")))
    )
    owner = _owner(entry)
    w, h = _num(entry.get("width_m")), _num(entry.get("height_m"))
    if ll is None or owner is None or w is None or h is None or not (w > 0 and h > 0):
        return None
    return RectMark(owner, ll[0], ll[1], w, h, _step(entry))


def parse_point(entry: dict[str, Any], key: str) -> PointMark | None:
    p = _xy(entry.get(key))
    if p is None:
        return None
    return PointMark(p[0], p[1], _step(entry))


def _parsed(items: Iterable[Any], parse: Any) -> list[Any]:
    out: list[Any] = []
    if not isinstance(items, (list, tuple)):
        return out
    for item in items:
        mark = parse(item) if isinstance(item, dict) else None
        if mark is not None:
            out.append(mark)
    return out


def parse_overlays(
    outputs: dict[str, Any] | None, meetings: list[dict[str, Any]] | None = None
) -> Overlays:
    """Overlays from a strategy's ``outputs`` dict and the coordinator's meeting dicts."""
    outputs = outputs if isinstance(outputs, dict) else {}
    return Overlays(
        sectors=_parsed(outputs.get("sectors", []), parse_sector),
        regions=_parsed(outputs.get("regions", []), parse_rect),
        margins=_parsed(outputs.get("margins", []), parse_rect),
        rendezvous=_parsed(outputs.get("rendezvous", []), lambda e: parse_point(e, "point_m")),
        meetings=_parsed(meetings or [], lambda e: parse_point(e, "position_m")),
    )


def sector_polygon_m(
    sector: SectorMark, radius_m: float, max_step_rad: float = 0.05
) -> list[tuple[float, float]]:
    """The wedge as a polygon (apex, then the arc at ``radius_m``), world frame, metres."""
    ax, ay = sector.apex_m
    n = max(2, int(math.ceil(sector.width_rad / max_step_rad)) + 1)
    arc = [
        (
            ax + radius_m * math.cos(sector.start_rad + sector.width_rad * k / (n - 1)),
            ay + radius_m * math.sin(sector.start_rad + sector.width_rad * k / (n - 1)),
        )
        for k in range(n)
    ]
    if sector.width_rad >= TWO_PI - 1e-9:
        return arc
    return [(ax, ay), *arc]
