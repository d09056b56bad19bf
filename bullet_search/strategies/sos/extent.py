"""The world's boundary as far as an SOS robot knows it, and how much of a region is left.

Robots do not know the world's extent (paper section III-A: a region may lie partly outside the
environment, which the robot is not aware of at the start); the environment is bounded by
straight walls and "boundaries can be detected when encountered", so a robot that has sensed a
piece of one side of the grid knows that side (``known_sides``): the default,
``world_extent="sensed"``. With the variant ``world_extent="map"`` a robot plans with all four
sides known from the start (its map is the search area's grid).
"""

from __future__ import annotations

import numpy as np

from bullet_search.maps.cells import UNKNOWN
from bullet_search.strategies.sos.region import Region


def known_sides(known: np.ndarray) -> tuple[bool, bool, bool, bool]:
    """(south, north, west, east): whether any cell of that edge of the grid is known.

    The paper's environment is bounded ("boundaries can be detected when encountered") by
    straight walls; a robot that has sensed a piece of one knows the line it lies on, so from
    then on everything beyond that line is outside the world. Sides never sensed stay unknown.
    """
    return (
        bool(known[0, :].any()),
        bool(known[-1, :].any()),
        bool(known[:, 0].any()),
        bool(known[:, -1].any()),
    )


def sides_of(cells: np.ndarray) -> tuple[bool, bool, bool, bool]:
    """``known_sides`` of a map (uint8 cells), reading only its four edges.

    A uint8 edge is read as bytes: some cell is known when not every byte is ``UNKNOWN``
    (``bytes.count``; measured faster than four ``(edge != UNKNOWN).any()``,
    benchmarks/results-timings.md).
    """
    if cells.dtype == np.uint8:
        n_rows, n_cols = cells.shape
        return (
            cells[0, :].tobytes().count(UNKNOWN) < n_cols,
            cells[-1, :].tobytes().count(UNKNOWN) < n_cols,
            cells[:, 0].tobytes().count(UNKNOWN) < n_rows,
            cells[:, -1].tobytes().count(UNKNOWN) < n_rows,
        )
    return (
        bool((cells[0, :] != UNKNOWN).any()),
        bool((cells[-1, :] != UNKNOWN).any()),
        bool((cells[:, 0] != UNKNOWN).any()),
        bool((cells[:, -1] != UNKNOWN).any()),
    )


def side_known_mask(known: np.ndarray, extent_known: bool = False) -> np.ndarray:
    """``known`` with every edge cell of a known side set (for ``regions``' outside rule).

    ``extent_known``: all four sides count as sensed (robots told the world's rectangle).
    """
    south, north, west, east = (True,) * 4 if extent_known else known_sides(known)
    if not (south or north or west or east):
        return known
    out = known.copy()
    if south:
        out[0, :] = True
    if north:
        out[-1, :] = True
    if west:
        out[:, 0] = True
    if east:
        out[:, -1] = True
    return out


def open_share(
    region: Region, cells: np.ndarray, cell_m: float, sides: tuple[bool, bool, bool, bool]
) -> float:
    """Share of the region's area still worth covering: unknown cells in the grid, plus the
    parts outside the grid beyond sides the robot has not sensed (it cannot know they are
    outside). Known cells, and whatever lies beyond a known side, are not."""
    south, north, west, east = sides
    width_m, height_m = cells.shape[1] * cell_m, cells.shape[0] * cell_m
    xs = [
        (region.x_m, min(region.x2_m, 0.0), west),
        (max(region.x_m, 0.0), min(region.x2_m, width_m), None),
        (max(region.x_m, width_m), region.x2_m, east),
    ]
    ys = [
        (region.y_m, min(region.y2_m, 0.0), south),
        (max(region.y_m, 0.0), min(region.y2_m, height_m), None),
        (max(region.y_m, height_m), region.y2_m, north),
    ]
    open_m2 = 0.0
    for x0, x1, xside in xs:
        for y0, y1, yside in ys:
            if x1 <= x0 or y1 <= y0 or (xside is None and yside is None):
                continue
            if not xside and not yside:  # beyond unknown sides only (None counts as inside)
                open_m2 += (x1 - x0) * (y1 - y0)
    inside = Region(
        max(region.x_m, 0.0),
        max(region.y_m, 0.0),
        max(min(region.x2_m, width_m) - max(region.x_m, 0.0), 1e-9),
        max(min(region.y2_m, height_m) - max(region.y_m, 0.0), 1e-9),
    )
    mask = inside.mask(cells.shape, cell_m)
    open_m2 += float(np.count_nonzero(cells[mask] == UNKNOWN)) * cell_m**2
    return open_m2 / region.area_m2


def unknown_fraction(region: Region, cells: np.ndarray, cell_m: float) -> float:
    """Share of the region's in-grid cells that are still unknown (0 if none is in the grid)."""
    mask = region.mask(cells.shape, cell_m)
    n = int(mask.sum())
    return float(np.count_nonzero(cells[mask] == UNKNOWN)) / n if n else 0.0
