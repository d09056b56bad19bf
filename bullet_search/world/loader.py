"""Load and validate world files (worlds/README.md).

A world file is YAML with these keys (lengths in metres, angles in degrees, origin at the
lower-left corner of the search area, x along the width, y along the height)::

    name: world2                    # optional; letters, digits, _ - . (default: the file name)
    description: free text          # optional
    size_m: [24.0, 30.0]            # required: [width, height], > 0
    cell_m: 0.05                    # required: grid cell, > 0, divides both sizes exactly
    boundary_wall: {thickness_m: 0.2}   # optional: walls just outside the area (default 0.2)
    obstacle_height_m: 0.5          # optional: height of boxes, cylinders, walls (default 0.5)
    start_area:                     # required: axis-aligned rectangle where robots begin
      center_m: [12.0, 1.6]
      size_m: [2.0, 2.0]            # each side >= 0.4 m (room for one robot)
    start_zone:                     # optional: each run draws the start area's centre in it
      center_m: [12.0, 2.5]         # (uniform, from the run's seed); absent: the start
      size_m: [4.0, 2.0]            # area stays where it is. Sides > 0.
    boxes:                          # optional list
      - {center_m: [x, y], size_m: [sx, sy], yaw_deg: 30}   # yaw_deg optional (default 0)
    cylinders:                      # optional list
      - {center_m: [x, y], radius_m: 0.6}
    walls:                          # optional list of interior wall segments (flat ends)
      - {from_m: [x, y], to_m: [x, y], thickness_m: 0.15}   # thickness_m optional (0.1)

Every field is checked: types, finite numbers, positive sizes, whole cells, every obstacle
inside the search area, the start area inside it and clear of every obstacle by the robot
radius. Unknown keys are rejected at every level with a "did you mean" hint; so are duplicate
keys. Any problem raises :class:`InputError` with one line naming the file and the field.
"""

from __future__ import annotations

import difflib
import math
import os
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from shapely.geometry import Point as ShapelyPoint
from shapely.geometry import box as shapely_box

from bullet_search.errors import InputError
from bullet_search.paths import WORLDS_DIR
from bullet_search.world.geometry import box_polygon, wall_polygon
from bullet_search.world.model import Box, Cylinder, StartArea, Wall, World
from bullet_search.world.robot import ROBOT_RADIUS_M, START_MARGIN_M
from bullet_search.world.safe_yaml import read_plain_yaml

TOP_KEYS = (
    "name",
    "description",
    "size_m",
    "cell_m",
    "boundary_wall",
    "obstacle_height_m",
    "start_area",
    "start_zone",
    "boxes",
    "cylinders",
    "walls",
)
REQUIRED_TOP_KEYS = ("size_m", "cell_m", "start_area")
MAX_CELLS = 50_000_000
"""Largest grid a world may ask for (rows x cols), so a typo in cell_m cannot exhaust memory."""
MAX_OBSTACLES = 5_000
MIN_START_SIDE_M = 2.0 * START_MARGIN_M
EDGE_TOLERANCE_M = 1e-9
NAME_PATTERN = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


class _Fields:
    """Reads typed fields from parsed YAML, raising one-line InputErrors prefixed by ``source``."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, where: str, problem: str) -> InputError:
        """An InputError naming the file, the field path and the problem."""
        prefix = f"{self.source}: {where}" if where else self.source
        return InputError(f"{prefix}: {problem}")

    def mapping(
        self, value: Any, where: str, allowed: tuple[str, ...], required: tuple[str, ...]
    ) -> Mapping[str, Any]:
        """A mapping with only ``allowed`` keys and all ``required`` keys."""
        if not isinstance(value, Mapping):
            raise self.fail(where, f"must be a mapping of keys to values, got {_kind(value)}")
        for key in value:
            if not isinstance(key, str):
                raise self.fail(where, f"key {key!r} must be a string")
            if key not in allowed:
                raise self.fail(where, f"unknown key {key!r} ({_hint(key, allowed)})")
        for key in required:
            if key not in value:
                raise self.fail(where, f"missing key {key!r}")
        return value

    def number(self, value: Any, where: str, positive: bool = False) -> float:
        """A finite real number (booleans are not numbers), optionally > 0."""
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(where, f"must be a number, got {_kind(value)}")
        try:
            number = float(value)
        except OverflowError:
            number = math.inf
        if not math.isfinite(number):
            raise self.fail(where, f"must be a finite number, got {_kind(value)}")
        if positive and number <= 0.0:
            raise self.fail(where, f"must be positive, got {_fmt(number)}")
        return number

    def pair(self, value: Any, where: str, positive: bool = False) -> tuple[float, float]:
        """A list of exactly two numbers, e.g. ``[x, y]``."""
        if not isinstance(value, list | tuple) or len(value) != 2:
            raise self.fail(where, f"must be a list of two numbers [x, y], got {_kind(value)}")
        return (
            self.number(value[0], f"{where}[0]", positive),
            self.number(value[1], f"{where}[1]", positive),
        )

    def text(self, value: Any, where: str) -> str:
        """A string."""
        if not isinstance(value, str):
            raise self.fail(where, f"must be a string, got {_kind(value)}")
        return value

    def items(self, value: Any, where: str) -> list[Any]:
        """A list (``null`` counts as empty)."""
        if value is None:
            return []
        if not isinstance(value, list):
            raise self.fail(where, f"must be a list, got {_kind(value)}")
        if len(value) > MAX_OBSTACLES:
            raise self.fail(where, f"{len(value)} items, at most {MAX_OBSTACLES}")
        return value


def _kind(value: Any) -> str:
    """A short description of a YAML value for error messages."""
    if value is None:
        return "nothing (null)"
    if isinstance(value, bool):
        return f"a boolean ({value})"
    if isinstance(value, str):
        shown = value if len(value) <= 30 else value[:27] + "..."
        return f"the string {shown!r}"
    if isinstance(value, list | tuple):
        return f"a list of {len(value)} item{'s' if len(value) != 1 else ''}"
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, int) and abs(value) > 10**15:
        return "a very large number"
    if isinstance(value, int | float):
        return f"the number {_fmt(float(value))}"
    return f"a {type(value).__name__}"


def _hint(key: str, allowed: tuple[str, ...]) -> str:
    """``did you mean 'x'?`` when a close match exists, else the list of known keys."""
    close = difflib.get_close_matches(key, allowed, n=1, cutoff=0.6)
    if close:
        return f"did you mean {close[0]!r}?"
    return "known keys: " + ", ".join(allowed)


def _fmt(value: float) -> str:
    """A number printed compactly: 24 -> '24', 0.05 -> '0.05'."""
    return f"{value:.6g}"


def _whole_cells(fields: _Fields, length_m: float, cell_m: float, where: str) -> int:
    """How many cells of ``cell_m`` make ``length_m``; it must be a whole number."""
    cells = length_m / cell_m
    if not cells <= MAX_CELLS:  # also inf (a huge size over a tiny cell): before round()
        raise fields.fail(
            where, f"{_fmt(length_m)} m is more than {MAX_CELLS} cells of {_fmt(cell_m)} m"
        )
    if abs(cells - round(cells)) > 1e-6 * max(1.0, cells) or round(cells) < 1:
        raise fields.fail(
            where, f"{_fmt(length_m)} m is not a whole number of {_fmt(cell_m)} m cells"
        )
    return int(round(cells))


def _parse_start_area(fields: _Fields, value: Any) -> StartArea:
    data = fields.mapping(value, "start_area", ("center_m", "size_m"), ("center_m", "size_m"))
    size = fields.pair(data["size_m"], "start_area.size_m", positive=True)
    if min(size) < MIN_START_SIDE_M:
        raise fields.fail(
            "start_area.size_m",
            f"each side must be at least {_fmt(MIN_START_SIDE_M)} m (room for one robot), "
            f"got [{_fmt(size[0])}, {_fmt(size[1])}]",
        )
    return StartArea(center_m=fields.pair(data["center_m"], "start_area.center_m"), size_m=size)


def _parse_start_zone(fields: _Fields, value: Any) -> StartArea | None:
    if value is None:
        return None
    data = fields.mapping(value, "start_zone", ("center_m", "size_m"), ("center_m", "size_m"))
    return StartArea(
        center_m=fields.pair(data["center_m"], "start_zone.center_m"),
        size_m=fields.pair(data["size_m"], "start_zone.size_m", positive=True),
    )


def _parse_box(fields: _Fields, value: Any, where: str) -> Box:
    data = fields.mapping(value, where, ("center_m", "size_m", "yaw_deg"), ("center_m", "size_m"))
    yaw_deg = fields.number(data.get("yaw_deg", 0.0), f"{where}.yaw_deg")
    return Box(
        center_m=fields.pair(data["center_m"], f"{where}.center_m"),
        size_m=fields.pair(data["size_m"], f"{where}.size_m", positive=True),
        yaw_rad=math.radians(yaw_deg),
    )


def _parse_cylinder(fields: _Fields, value: Any, where: str) -> Cylinder:
    keys = ("center_m", "radius_m")
    data = fields.mapping(value, where, keys, keys)
    return Cylinder(
        center_m=fields.pair(data["center_m"], f"{where}.center_m"),
        radius_m=fields.number(data["radius_m"], f"{where}.radius_m", positive=True),
    )


def _parse_wall(fields: _Fields, value: Any, where: str) -> Wall:
    data = fields.mapping(value, where, ("from_m", "to_m", "thickness_m"), ("from_m", "to_m"))
    start = fields.pair(data["from_m"], f"{where}.from_m")
    end = fields.pair(data["to_m"], f"{where}.to_m")
    if start == end:
        raise fields.fail(where, "from_m and to_m are the same point (a wall needs a length)")
    thickness = fields.number(
        data.get("thickness_m", Wall.thickness_m), f"{where}.thickness_m", positive=True
    )
    return Wall(start_m=start, end_m=end, thickness_m=thickness)


def _parse_name(fields: _Fields, value: Any, default: str) -> str:
    name = default if value is None else fields.text(value, "name")
    if not NAME_PATTERN.match(name):
        raise fields.fail(
            "name", f"{name!r}: use letters, digits, '_', '-', '.' (a letter or digit first)"
        )
    return name


def _parse_world(fields: _Fields, data: Any, default_name: str) -> World:
    top = fields.mapping(data, "", TOP_KEYS, REQUIRED_TOP_KEYS)
    width_m, height_m = fields.pair(top["size_m"], "size_m", positive=True)
    cell_m = fields.number(top["cell_m"], "cell_m", positive=True)
    cols = _whole_cells(fields, width_m, cell_m, "size_m[0]")
    rows = _whole_cells(fields, height_m, cell_m, "size_m[1]")
    if rows * cols > MAX_CELLS:
        raise fields.fail(
            "cell_m", f"{_fmt(cell_m)} m makes a {cols} x {rows} grid; at most {MAX_CELLS} cells"
        )
    boundary = fields.mapping(top.get("boundary_wall", {}), "boundary_wall", ("thickness_m",), ())
    return World(
        name=_parse_name(fields, top.get("name"), default_name),
        description=fields.text(top.get("description", ""), "description"),
        width_m=width_m,
        height_m=height_m,
        cell_m=cell_m,
        boundary_wall_thickness_m=fields.number(
            boundary.get("thickness_m", World.boundary_wall_thickness_m),
            "boundary_wall.thickness_m",
            positive=True,
        ),
        obstacle_height_m=fields.number(
            top.get("obstacle_height_m", World.obstacle_height_m),
            "obstacle_height_m",
            positive=True,
        ),
        start_area=_parse_start_area(fields, top["start_area"]),
        start_zone=_parse_start_zone(fields, top.get("start_zone")),
        boxes=tuple(
            _parse_box(fields, v, f"boxes[{i}]")
            for i, v in enumerate(fields.items(top.get("boxes"), "boxes"))
        ),
        cylinders=tuple(
            _parse_cylinder(fields, v, f"cylinders[{i}]")
            for i, v in enumerate(fields.items(top.get("cylinders"), "cylinders"))
        ),
        walls=tuple(
            _parse_wall(fields, v, f"walls[{i}]")
            for i, v in enumerate(fields.items(top.get("walls"), "walls"))
        ),
        source=fields.source,
    )


def _check_inside(
    fields: _Fields, world: World, where: str, bounds: tuple[float, float, float, float]
) -> None:
    """Fail unless ``bounds`` (xmin, ymin, xmax, ymax) lie within the search area."""
    xmin, ymin, xmax, ymax = bounds
    tol = EDGE_TOLERANCE_M
    if xmin < -tol or ymin < -tol or xmax > world.width_m + tol or ymax > world.height_m + tol:
        raise fields.fail(
            where,
            f"lies outside the {_fmt(world.width_m)} x {_fmt(world.height_m)} m world "
            f"(it spans x {xmin:.3f}..{xmax:.3f}, y {ymin:.3f}..{ymax:.3f})",
        )


def _check_geometry(fields: _Fields, world: World) -> None:
    """Everything inside the world; the start area clear of obstacles by the robot radius
    (with a start zone: the start area wherever its centre lies in the zone)."""
    start_where = "start_area" if world.start_zone is None else "start_zone"
    start = shapely_box(*world.start_bounds_m)
    _check_inside(fields, world, start_where, world.start_bounds_m)
    clearances: list[tuple[str, float]] = []
    for i, b in enumerate(world.boxes):
        polygon = box_polygon(b)
        _check_inside(fields, world, f"boxes[{i}]", polygon.bounds)
        clearances.append((f"boxes[{i}]", start.distance(polygon)))
    for i, c in enumerate(world.cylinders):
        (cx, cy), r = c.center_m, c.radius_m
        _check_inside(fields, world, f"cylinders[{i}]", (cx - r, cy - r, cx + r, cy + r))
        clearances.append((f"cylinders[{i}]", start.distance(ShapelyPoint(cx, cy)) - r))
    for i, w in enumerate(world.walls):
        polygon = wall_polygon(w)
        _check_inside(fields, world, f"walls[{i}]", polygon.bounds)
        clearances.append((f"walls[{i}]", start.distance(polygon)))
    for label, clearance in clearances:
        if clearance < ROBOT_RADIUS_M - EDGE_TOLERANCE_M:
            raise fields.fail(
                start_where,
                f"overlaps {label} inflated by the robot radius {_fmt(ROBOT_RADIUS_M)} m "
                f"(clearance {max(clearance, 0.0):.3f} m)",
            )


def world_from_dict(data: Any, name: str, *, source: str | None = None) -> World:
    """Validate parsed YAML ``data`` and build a World.

    ``name`` is used when the data has no ``name`` key; ``source`` prefixes error messages
    (default ``world NAME``).
    """
    fields = _Fields(source if source is not None else f"world {name}")
    world = _parse_world(fields, data, name)
    _check_geometry(fields, world)
    return world


def list_worlds() -> list[str]:
    """Names of the worlds shipped in ``worlds/`` (``*.yaml``), sorted."""
    if not WORLDS_DIR.is_dir():
        return []
    return sorted(p.stem for p in WORLDS_DIR.glob("*.yaml") if p.is_file())


def _is_path(name_or_path: str | Path) -> bool:
    """A Path, or a string with a directory separator or a YAML suffix, names a file."""
    if isinstance(name_or_path, Path):
        return True
    text = str(name_or_path)
    return "/" in text or os.sep in text or text.lower().endswith((".yaml", ".yml"))


def _display(path: Path) -> str:
    """The path as a user would write it: relative to the working directory when inside it."""
    try:
        return os.path.relpath(path) if path.resolve().is_relative_to(Path.cwd()) else str(path)
    except (OSError, ValueError, RuntimeError):  # RuntimeError: a symlink loop
        return str(path)


def _resolve(name_or_path: str | Path) -> Path:
    """The file behind a world name or path; unknown names fail with a hint."""
    if _is_path(name_or_path):
        return Path(name_or_path)
    name = str(name_or_path)
    known = list_worlds()
    if name not in known:
        close = difflib.get_close_matches(name, known, n=1, cutoff=0.6)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        listing = ", ".join(known) if known else "none"
        raise InputError(
            f"unknown world {name!r}{hint}; known worlds: {listing} (or give a path to a .yaml)"
        )
    return WORLDS_DIR / f"{name}.yaml"


def world_file(name_or_path: str | Path) -> Path:
    """The YAML file behind a world name (a shipped world) or a path; unknown names fail."""
    return _resolve(name_or_path)


def is_world_path(name_or_path: str | Path) -> bool:
    """True when ``name_or_path`` names a file rather than a shipped world."""
    return _is_path(name_or_path)


def load_world(name_or_path: str | Path) -> World:
    """Load a world by shipped name (``world2``) or by path to a YAML file, fully validated."""
    path = _resolve(name_or_path)
    source = f"world file {_display(path)}"
    data = read_plain_yaml(path, source)
    return world_from_dict(data, path.stem, source=source)
