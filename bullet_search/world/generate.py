"""Random worlds with the character of the paper's "unstructured worlds".

A generated world is 24 m x 30 m with 0.05 m cells: a 2 m x 2 m start area, 2-4 interior
walls (some running in from a boundary wall), 1-3 cylinders and 12-25 boxes of 0.5-3 m at
random yaw, until obstacles cover a drawn target of 9-13% of the area (accepted between 8%
and 15%). ``size_m`` makes a larger (or smaller) world: the counts of walls, cylinders and
boxes scale with its area relative to 24 m x 30 m, the start area's side with the square root
of it (2 m at the default size, 8 m at 96 m x 120 m); ``density`` fixes the cover target (the
accepted band is then ``density`` ± 0.02, and the box counts scale with ``density / 0.11``).
Obstacles keep ``GAP_M`` from each other and from the boundary (walls anchored on
the boundary excepted), so every gap is wide enough for a robot and the free space is
connected; they keep ``START_CLEARANCE_M`` from the start area. Every world is re-validated by
the loader and its free space checked with ``cv2.connectedComponents``. All randomness comes
from ``np.random.default_rng(seed)``: the same seed gives the same world. ``start`` (a
``start_place.StartPlace``: centre, wall, corner or X,Y) puts the start area there with a
``start_zone`` around it, and obstacles keep clear of the whole zone; ``density = 0`` is a
world of boundary walls only (like worlds/open.yaml).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TypeVar

import cv2
import numpy as np
import yaml
from shapely.geometry import Polygon
from shapely.geometry import box as shapely_box
from shapely.ops import unary_union

from bullet_search.errors import InputError
from bullet_search.ownership import YAML_STAMP, replace_file
from bullet_search.world.geometry import (
    box_polygon,
    cylinder_polygon,
    obstacle_area_fraction,
    wall_polygon,
)
from bullet_search.world.loader import world_from_dict
from bullet_search.world.model import Box, Cylinder, StartArea, Wall, World
from bullet_search.world.raster import obstacle_polygons, rasterize_obstacles
from bullet_search.world.robot import ROBOT_RADIUS_M
from bullet_search.world.start_place import EDGE_MARGIN_M, StartPlace, start_zone_for
from bullet_search.world.writer import world_to_dict

WIDTH_M, HEIGHT_M, CELL_M = 24.0, 30.0, 0.05
START_SIZE_M = (2.0, 2.0)
START_CLEARANCE_M = 0.5
GAP_M = 0.8
SNAP_M = 0.05
WALL_THICKNESS_M = 0.15
BOX_COUNT = (12, 25)
BOX_SIDE_M = (0.5, 3.0)
COVER_TARGET = (0.09, 0.13)
COVER_ACCEPTED = (0.08, 0.15)
DENSITY_RANGE = (0.01, 0.18)
"""Obstacle cover fractions ``--density`` accepts besides 0 (denser packings rarely keep every
GAP_M; below 1 % the box counts round to none)."""
MAX_POCKET_CELLS = 4
"""Free cells allowed outside the main free component (cv2 slivers at touching corners)."""
PLACEMENT_TRIES = 300
T = TypeVar("T")
WORLD_TRIES = 50


@dataclass(frozen=True)
class _Spec:
    """What one generated world must look like: extent, obstacle counts, cover band."""

    width_m: float = WIDTH_M
    height_m: float = HEIGHT_M
    walls: tuple[int, int] = (2, 5)  # integers(lo, hi): hi exclusive
    cylinders: tuple[int, int] = (1, 4)
    boxes: tuple[int, int] = BOX_COUNT
    cover_target: tuple[float, float] = COVER_TARGET
    cover_accepted: tuple[float, float] = COVER_ACCEPTED
    start_size_m: tuple[float, float] = START_SIZE_M


def _spec(size_m: tuple[float, float] | None, density: float | None) -> _Spec:
    """The default spec, scaled to ``size_m`` (area ratio) and to ``density`` (cover target)."""
    if size_m is None and density is None:
        return _Spec()
    width_m, height_m = (WIDTH_M, HEIGHT_M) if size_m is None else map(float, size_m)
    if not (math.isfinite(width_m) and math.isfinite(height_m)) or min(width_m, height_m) < 8.0:
        raise InputError(f"--size {width_m:g}x{height_m:g}: both sides must be at least 8 m")
    if width_m * height_m > 200.0 * 200.0:
        raise InputError(f"--size {width_m:g}x{height_m:g}: at most 40000 m² of world")
    area = width_m * height_m / (WIDTH_M * HEIGHT_M)
    cover = (COVER_TARGET, COVER_ACCEPTED)
    boxes = float(area)
    if density is not None:
        if not (density == 0.0 or DENSITY_RANGE[0] <= density <= DENSITY_RANGE[1]):
            raise InputError(
                f"--density {density:g}: must be 0 (no obstacles) or between "
                f"{DENSITY_RANGE[0]} and {DENSITY_RANGE[1]}"
            )
        cover = ((density, density), (max(0.0, density - 0.02), density + 0.02))
        boxes *= density / 0.11

    # the start area grows with the world's side (so a larger world holds a larger team), up
    # to half the shorter side (an 8 m x 5000 m world drew a 15 m start area and crashed)
    start_side_m = _snap(max(START_SIZE_M[0], START_SIZE_M[0] * math.sqrt(area)), 0.5)
    start_side_m = min(start_side_m, max(START_SIZE_M[0], _snap(min(width_m, height_m) / 2, 0.5)))

    def scaled(lo: int, hi: int, factor: float) -> tuple[int, int]:
        return max(1, round(lo * factor)), max(2, round(hi * factor))

    return _Spec(
        width_m=width_m,
        height_m=height_m,
        walls=scaled(2, 5, area),
        cylinders=scaled(1, 4, area),
        boxes=(max(1, round(BOX_COUNT[0] * boxes)), max(2, round(BOX_COUNT[1] * boxes * 1.5))),
        cover_target=cover[0],
        cover_accepted=cover[1],
        start_size_m=(start_side_m, start_side_m),
    )


def _snap(value: float, step: float = SNAP_M) -> float:
    """Round to the grid of ``step`` and to 3 decimals, so the YAML reads cleanly."""
    return round(round(value / step) * step, 3)


def sealed_free_cells(world: World) -> int:
    """Free cells that are not in the largest 4-connected free component (0 = all connected)."""
    free = (~rasterize_obstacles(world)).astype(np.uint8)
    count, labels = cv2.connectedComponents(free, connectivity=4)
    if count <= 2:
        return 0
    sizes = np.bincount(labels.ravel())[1:]
    return int(sizes.sum() - sizes.max())


@dataclass
class _Layout:
    """Polygons of the obstacles placed so far, and the start area's keep-out zone."""

    keep_out: Polygon
    placed: list[Polygon]
    width_m: float = WIDTH_M
    height_m: float = HEIGHT_M
    bounds: list[tuple[float, float, float, float]] = field(default_factory=list)  # of placed
    area_m2: float = 0.0  # their areas summed (they are disjoint: GAP_M apart)

    def add(self, polygon: Polygon) -> None:
        self.placed.append(polygon)
        self.bounds.append(polygon.bounds)
        self.area_m2 += float(polygon.area)

    def cover_at_least(self, world: World, target: float) -> bool:
        """``obstacle_area_fraction(world) >= target`` for the world of the placed obstacles.

        From the running sum of their areas: they are pairwise GAP_M apart, so their union's
        area is that sum up to rounding; the union itself (whose cost grows with every
        obstacle: 7 of the 12 s of a 70 m x 70 m world at density 0.18) is computed only when
        the sum lies within 1e-9 of the target, so every decision is the union's."""
        approx = self.area_m2 / (self.width_m * self.height_m)
        if abs(approx - target) > 1e-9:
            return approx >= target
        return obstacle_area_fraction(world) >= target

    def fits(self, polygon: Polygon, anchored: bool = False) -> bool:
        """Inside the world (GAP_M from its edges unless anchored), clear of start and others."""
        xmin, ymin, xmax, ymax = polygon.bounds
        margin = 0.0 if anchored else GAP_M
        inside = (
            xmin >= margin
            and ymin >= margin
            and xmax <= self.width_m - margin
            and ymax <= self.height_m - margin
        )
        if not inside or polygon.intersects(self.keep_out):
            return False
        x0, y0, x1, y1 = polygon.bounds  # only obstacles whose boxes come within GAP_M can be
        near = (x0 - GAP_M, y0 - GAP_M, x1 + GAP_M, y1 + GAP_M)  # closer than GAP_M
        return all(
            polygon.distance(other) >= GAP_M
            for other, box in zip(self.placed, self.bounds, strict=True)
            if _boxes_overlap(near, box)
        )


def _boxes_overlap(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    return a[0] <= b[2] and b[0] <= a[2] and a[1] <= b[3] and b[1] <= a[3]


def _random_start(rng: np.random.Generator, spec: _Spec) -> tuple[float, float]:
    sx, sy = spec.start_size_m
    x = rng.uniform(sx / 2 + 0.5, spec.width_m - sx / 2 - 0.5)
    y = rng.uniform(sy / 2 + 0.5, spec.height_m - sy / 2 - 0.5)
    return (_snap(x), _snap(y))


def _random_wall(rng: np.random.Generator, spec: _Spec) -> tuple[Wall, Polygon, bool]:
    """An axis-aligned wall 3-8 m long; half of them run in from a boundary wall."""
    length = _snap(rng.uniform(3.0, 8.0))
    horizontal = bool(rng.integers(2))  # runs along x
    anchored = bool(rng.integers(2))
    along_max, across_max = (
        (spec.width_m, spec.height_m) if horizontal else (spec.height_m, spec.width_m)
    )
    if anchored:  # starts on a boundary wall and runs inwards, perpendicular to it
        a0, a1 = (0.0, length) if rng.integers(2) else (along_max, along_max - length)
    else:  # free-standing: GAP_M clear of both boundary walls (a side of 8-9.6 m is shorter
        # than the longest wall and both gaps: that wall is shortened to fit)
        length = min(length, _snap(along_max - 2 * GAP_M))
        a0 = _snap(rng.uniform(GAP_M, max(GAP_M, along_max - GAP_M - length)))
        a1 = round(a0 + length, 3)
    across = _snap(rng.uniform(GAP_M + 0.5, across_max - GAP_M - 0.5))
    if horizontal:
        start, end = (a0, across), (a1, across)
    else:
        start, end = (across, a0), (across, a1)
    wall = Wall(start_m=start, end_m=end, thickness_m=WALL_THICKNESS_M)
    return wall, wall_polygon(wall), anchored


def _random_cylinder(rng: np.random.Generator, spec: _Spec) -> tuple[Cylinder, Polygon, bool]:
    radius = _snap(rng.uniform(0.3, 0.8))
    x, y = rng.uniform(0.0, spec.width_m), rng.uniform(0.0, spec.height_m)
    cylinder = Cylinder(center_m=(_snap(x), _snap(y)), radius_m=radius)
    return cylinder, cylinder_polygon(cylinder), False


def _random_box(rng: np.random.Generator, spec: _Spec) -> tuple[Box, Polygon, bool]:
    sx, sy = (_snap(rng.uniform(*BOX_SIDE_M)) for _ in range(2))
    x, y = rng.uniform(0.0, spec.width_m), rng.uniform(0.0, spec.height_m)
    yaw_deg = int(rng.integers(0, 180))
    box = Box(center_m=(_snap(x), _snap(y)), size_m=(sx, sy), yaw_rad=math.radians(yaw_deg))
    return box, box_polygon(box), False


def _place(layout: _Layout, make: Callable[[], tuple[T, Polygon, bool]]) -> T | None:
    """Draw ``make()`` until its polygon fits; record and return it, or None after many tries."""
    for _ in range(PLACEMENT_TRIES):
        item, polygon, anchored = make()
        if layout.fits(polygon, anchored):
            layout.add(polygon)
            return item
    return None


def _attempt(rng: np.random.Generator, base: World, spec: _Spec) -> tuple[World | None, float]:
    """One try at a world around ``base``'s start area, and the obstacle cover it reached
    (nan before any box); the world is None when it misses the targets."""
    keep_out = shapely_box(*base.start_bounds_m).buffer(START_CLEARANCE_M)  # the whole zone
    layout = _Layout(keep_out=keep_out, placed=[], width_m=spec.width_m, height_m=spec.height_m)
    walls = [
        _place(layout, lambda: _random_wall(rng, spec)) for _ in range(rng.integers(*spec.walls))
    ]
    cylinders = [
        _place(layout, lambda: _random_cylinder(rng, spec))
        for _ in range(rng.integers(*spec.cylinders))
    ]
    world = replace(
        base,
        walls=tuple(w for w in walls if w is not None),
        cylinders=tuple(c for c in cylinders if c is not None),
    )
    if not world.cylinders:
        return None, math.nan
    target = rng.uniform(*spec.cover_target)
    boxes: list[Box] = []
    while len(boxes) < spec.boxes[1]:
        if len(boxes) >= spec.boxes[0] and layout.cover_at_least(world, target):
            break
        box = _place(layout, lambda: _random_box(rng, spec))
        if box is None:
            break
        boxes.append(box)
        world = replace(world, boxes=tuple(boxes))
    cover = obstacle_area_fraction(world)
    low, high = spec.cover_accepted
    if len(boxes) < spec.boxes[0] or not low <= cover <= high:
        return None, cover
    if sealed_free_cells(world) > MAX_POCKET_CELLS:
        return None, cover
    return world, cover


ZONE_STEP_M = 0.05
"""The grid of the drawn start's zone: half-sides grown in steps of one cell."""


def _finished(world: World, name: str, drawn_start: bool) -> World:
    """The checked world; a drawn start gets a ``start_zone`` as the shipped worlds have one:
    the largest square around it (half-side at most half the start area's side) in which the
    start area stays a robot radius clear of every obstacle (as the world loader asks) and
    0.5 m inside the boundary (the obstacles are
    the ones drawn: the zone is found afterwards, so a seed keeps its world)."""
    if drawn_start:
        world = replace(world, start_zone=_clear_zone(world))
    return world_from_dict(world_to_dict(world), name, source=f"generated world {name}")


def _clear_zone(world: World) -> StartArea | None:
    (cx, cy), (sx, sy) = world.start_area.center_m, world.start_area.size_m
    blocked = unary_union(obstacle_polygons(world)).buffer(ROBOT_RADIUS_M + ZONE_STEP_M / 5.0)
    edge = EDGE_MARGIN_M
    steps = int(round(min(sx, sy) / 2.0 / ZONE_STEP_M))
    for k in range(steps, 0, -1):
        h = k * ZONE_STEP_M
        x0, y0 = cx - h - sx / 2.0, cy - h - sy / 2.0
        x1, y1 = cx + h + sx / 2.0, cy + h + sy / 2.0
        inside = x0 >= edge and y0 >= edge and x1 <= world.width_m - edge
        if (
            inside
            and y1 <= world.height_m - edge
            and not blocked.intersects(shapely_box(x0, y0, x1, y1))
        ):
            side = round(2.0 * h, 3)
            return StartArea(center_m=(round(cx, 3), round(cy, 3)), size_m=(side, side))
    return None


def generate_world(
    seed: int,
    name: str | None = None,
    *,
    start_center_m: tuple[float, float] | None = None,
    description: str | None = None,
    size_m: tuple[float, float] | None = None,
    density: float | None = None,
    start: StartPlace | None = None,
) -> World:
    """A random valid world drawn from ``np.random.default_rng(seed)`` (see module doc).

    ``name`` defaults to ``random-SEED``; ``start_center_m`` fixes the start area's centre
    (otherwise it is drawn too); ``start`` instead puts it at a place with a start zone
    around it (``start_place``); ``size_m`` = (width, height) in metres (default 24 x 30);
    ``density`` = the obstacle cover fraction to aim for (default: drawn from 9-13 %; 0: none).
    """
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise InputError(f"--seed {seed}: must be a whole number >= 0")
    if start is not None and start_center_m is not None:
        raise InputError("generate: give a start place or a start centre, not both")
    spec = _spec(size_m, density)
    name = f"random-{seed}" if name is None else name
    rng = np.random.default_rng(seed)
    zone: StartArea | None = None
    if start is not None:
        center, zone = start_zone_for(start, spec.width_m, spec.height_m, spec.start_size_m[0])
    else:
        center = start_center_m if start_center_m is not None else _random_start(rng, spec)
    where = "" if start is None else f", start={start.label}"
    base = World(
        name=name,
        description=description
        if description is not None
        else f"random unstructured world, generate_world(seed={seed}{where})",
        width_m=spec.width_m,
        height_m=spec.height_m,
        cell_m=CELL_M,
        start_area=StartArea(
            center_m=(float(center[0]), float(center[1])), size_m=spec.start_size_m
        ),
        start_zone=zone,
    )
    world_from_dict(world_to_dict(base), name)  # a bad name or start area fails here, clearly
    if density == 0.0:  # boundary walls only
        return _finished(base, name, start is None and start_center_m is None)
    reached = 0.0  # the most obstacle cover any try fitted
    for _ in range(WORLD_TRIES):
        world, cover = _attempt(rng, base, spec)
        if world is not None:
            return _finished(world, name, start is None and start_center_m is None)
        reached = max(reached, cover) if math.isfinite(cover) else reached
    low, high = spec.cover_accepted
    if reached < low:  # the obstacles, kept apart and off the start area, do not fit
        raise InputError(
            f"generate: no valid world found for seed {seed} in {WORLD_TRIES} tries: at most "
            f"{reached:.1%} obstacle cover fits in {spec.width_m:g} x {spec.height_m:g} m with "
            f"the start area kept clear, {low:.0%}-{high:.0%} asked; use a lower --density or "
            "a larger --size"
        )
    raise InputError(
        f"generate: no valid world found for seed {seed} in {WORLD_TRIES} tries (each missed "
        "the cover asked or sealed off free space; try another --seed)"
    )


def _flow(item: dict | list) -> str:
    """One list item as a single flow-style YAML line."""
    return yaml.safe_dump(item, default_flow_style=True, width=10_000, sort_keys=False).strip()


def world_yaml_text(world: World, header: str = "") -> str:
    """The world file's text: the schema's keys in order, one obstacle per line."""
    data = world_to_dict(world)
    lines = [f"# {line}".rstrip() for line in header.splitlines()] if header else []
    for key, value in data.items():
        if key in ("boxes", "cylinders", "walls"):
            if not value:
                lines.append(f"{key}: []")
                continue
            lines.append(f"{key}:")
            lines += [f"  - {_flow(item)}" for item in value]
        elif isinstance(value, dict | list):
            lines.append(f"{key}: {_flow(value)}")
        else:
            lines.append(yaml.safe_dump({key: value}, width=10_000, sort_keys=False).strip())
    return "\n".join(lines) + "\n"


def write_world_yaml(world: World, path: str | Path, header: str = "") -> Path:
    """Write the world as a YAML file (atomically; an existing file only if bullet-search
    wrote it: its leading comments end with ``ownership.YAML_STAMP``)."""
    text = world_yaml_text(world, f"{header}\n{YAML_STAMP[2:]}" if header else YAML_STAMP[2:])
    return replace_file(Path(path), text.encode("utf-8"))
