"""Draw a world to scale as a PNG (``bullet-search worlds show``), with matplotlib's Agg canvas.

The figure is built on a private ``Figure`` with ``FigureCanvasAgg`` (no pyplot, no global
backend switch), axes in metres with equal aspect, a 5 m scale bar, obstacles dark grey,
walls black, the start area hatched green with a legend, and the world's name as title.
"""

from __future__ import annotations

import io
from pathlib import Path

from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Patch, Rectangle
from matplotlib.patches import Polygon as PolygonPatch

from bullet_search.errors import InputError
from bullet_search.ownership import SIGNATURE, check_owned_file, replace_file
from bullet_search.world.geometry import wall_corners_m
from bullet_search.world.model import World

OBSTACLE_COLOUR = "#4d4d4d"
WALL_COLOUR = "black"
START_COLOUR = "#2ca02c"
SCALE_BAR_M = 5.0


def _draw_boundary(ax: Axes, world: World) -> None:
    t = world.boundary_wall_thickness_m
    w, h = world.width_m, world.height_m
    for x, y, dx, dy in (
        (-t, -t, w + 2 * t, t),
        (-t, h, w + 2 * t, t),
        (-t, 0, t, h),
        (w, 0, t, h),
    ):
        ax.add_patch(Rectangle((x, y), dx, dy, facecolor=WALL_COLOUR, edgecolor="none"))


def _draw_obstacles(ax: Axes, world: World) -> None:
    for box in world.boxes:
        ax.add_patch(PolygonPatch(box.corners_m(), closed=True, facecolor=OBSTACLE_COLOUR))
    for cylinder in world.cylinders:
        ax.add_patch(Circle(cylinder.center_m, cylinder.radius_m, facecolor=OBSTACLE_COLOUR))
    for wall in world.walls:
        ax.add_patch(PolygonPatch(wall_corners_m(wall), closed=True, facecolor=WALL_COLOUR))


def _draw_start(ax: Axes, world: World) -> None:
    xmin, ymin, xmax, ymax = world.start_area.bounds_m
    ax.add_patch(
        Rectangle(
            (xmin, ymin),
            xmax - xmin,
            ymax - ymin,
            facecolor=START_COLOUR,
            alpha=0.35,
            edgecolor=START_COLOUR,
            hatch="//",
            linewidth=1.5,
        )
    )


def _draw_scale_bar(ax: Axes, world: World) -> None:
    x0, y0 = 0.5, -world.boundary_wall_thickness_m - 1.2
    ax.plot([x0, x0 + SCALE_BAR_M], [y0, y0], color="black", linewidth=3, solid_capstyle="butt")
    ax.text(x0 + SCALE_BAR_M / 2, y0 + 0.25, f"{SCALE_BAR_M:g} m", ha="center", va="bottom")


MAX_PIXELS = 100_000_000
"""Largest world drawing (width x height in pixels), checked before matplotlib allocates it."""


def figure_size_in(world: World) -> tuple[float, float]:
    """(width, height) in inches of the to-scale drawing: 9 in high, width by aspect ratio."""
    margin = world.boundary_wall_thickness_m + 0.5
    height_in = 9.0
    width_in = height_in * (world.width_m + 2 * margin) / (world.height_m + 2 * margin + 2.0) + 1.5
    return width_in, height_in


def check_drawing_size(world: World, dpi: int) -> None:
    """InputError when the drawing at ``dpi`` would exceed MAX_PIXELS."""
    width_in, height_in = figure_size_in(world)
    pixels = width_in * dpi * height_in * dpi
    if pixels > MAX_PIXELS:
        raise InputError(
            f"--dpi {dpi}: the drawing of {world.name} would be {width_in * dpi:.0f} x "
            f"{height_in * dpi:.0f} pixels (at most {MAX_PIXELS} pixels); lower --dpi"
        )


def world_figure(world: World, dpi: int = 100) -> Figure:
    """The world drawn to scale on a new Agg figure."""
    check_drawing_size(world, dpi)
    margin = world.boundary_wall_thickness_m + 0.5
    figure = Figure(figsize=figure_size_in(world), dpi=dpi)
    FigureCanvasAgg(figure)
    ax = figure.add_subplot()
    _draw_boundary(ax, world)
    _draw_obstacles(ax, world)
    _draw_start(ax, world)
    _draw_scale_bar(ax, world)
    ax.set_xlim(-margin, world.width_m + margin)
    ax.set_ylim(-margin - 2.0, world.height_m + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    counts = ", ".join(
        f"{n} {noun if n == 1 else plural}"
        for n, noun, plural in (
            (len(world.boxes), "box", "boxes"),
            (len(world.cylinders), "cylinder", "cylinders"),
            (len(world.walls), "wall", "walls"),
        )
    )
    ax.set_title(f"{world.name}: {world.width_m:g} m x {world.height_m:g} m, {counts}", fontsize=10)
    ax.legend(
        handles=[
            Patch(facecolor=OBSTACLE_COLOUR, label="obstacle"),
            Patch(facecolor=WALL_COLOUR, label="wall"),
            Patch(facecolor=START_COLOUR, alpha=0.35, hatch="//", label="start area"),
        ],
        loc="upper center",
        bbox_to_anchor=(0.5, -0.06),
        ncol=3,
        frameon=False,
    )
    figure.tight_layout()
    return figure


def draw_world_png(world: World, path: str | Path, dpi: int = 100) -> Path:
    """Write the world's picture as a PNG (atomically; an existing file only if bullet-search
    wrote it, ``ownership.replace_file``); an unwritable path is an InputError."""
    path = check_owned_file(Path(path))  # before drawing
    figure = world_figure(world, dpi)
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi, metadata={"Software": SIGNATURE})
    return replace_file(path, buffer.getvalue())
