"""How much of a world's free space its start area reaches (a walled-in start is said, not run
silently: coverage is then bounded by the pocket the robots start in)."""

from __future__ import annotations

import cv2
import numpy as np

from bullet_search.world.model import World
from bullet_search.world.raster import rasterize_obstacles

POCKET_WARN_SHARE = 0.9
"""Below this share of the free cells reachable from the start area, a run says so."""


def start_reach_share(world: World, obstacles: np.ndarray | None = None) -> float:
    """The share of the world's free cells 4-connected to a free cell of its start area (or
    of its start zone, where the start area moves per run); 1.0 for a world without free cells."""
    occupied = rasterize_obstacles(world) if obstacles is None else obstacles
    free = (~occupied).astype(np.uint8)
    total = int(free.sum())
    if total == 0:
        return 1.0
    _, labels = cv2.connectedComponents(free, connectivity=4)
    x0, y0, x1, y1 = world.start_bounds_m
    c = world.cell_m
    rows, cols = free.shape
    r0, r1 = max(0, int(y0 / c)), min(rows, int(np.ceil(y1 / c)))
    c0, c1 = max(0, int(x0 / c)), min(cols, int(np.ceil(x1 / c)))
    inside = labels[r0:r1, c0:c1]
    seeds = np.unique(inside[free[r0:r1, c0:c1] > 0])
    if seeds.size == 0:
        return 0.0
    return float(np.isin(labels, seeds).sum()) / total
