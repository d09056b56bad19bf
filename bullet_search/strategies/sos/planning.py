"""Path planning pieces of an SOS robot: its cached masks, soft-aware travel, world clipping.

What the robot plans on (its own map only):

* **hard obstacles** -- known OCCUPIED cells inflated by ``ctx.inflate_cells`` (the bullet
  robot's body radius; 0 for the grid backend's point robots). Every path handed to the
  backend keeps clear of them.
* **soft obstacles for travel** -- the interference region Z (eq. 6: regions known to be
  assigned to others) grown by ``m/2`` minus a few cells, so that a robot travelling along a
  margin of width m = 2r senses (range r) no deeper than the neighbours' edges, yet two regions
  m apart leave a corridor open between their grown masks. The explored part C of B = C U Z
  (eq. 5) is not a travel obstacle: the robot always stands in C, and Distance Bug releases the
  soft component it stands in, so blocking C would release Z with it wherever Z touches C;
  crossing C only costs time, which Distance Bug's straight lines already minimise.
* travel is **Distance Bug** (section III-B) with the soft obstacles as obstacles; only when
  that cannot reach the goal (trapped) is it re-run on hard obstacles alone and the crossing
  counted (``soft_aware_path``).

Robots do not know the world's extent, but every waypoint must lie in the world: waypoints are
clipped into the world rectangle inset by the inflation (``clip_to_world``), and Distance Bug
runs with cells outside the grid blocked, so a travel path never leaves it.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from bullet_search.maps.cells import OCCUPIED, UNKNOWN
from bullet_search.navigation.distance_bug import BugResult, path_crosses, soft_aware_path
from bullet_search.navigation.grid import inflate, segment_blocked_m, xy_to_cell
from bullet_search.navigation.zigzag import ZigzagCoverer
from bullet_search.strategies.base import StrategyContext
from bullet_search.strategies.sos.regions import Region, regions_mask


def world_inset_m(ctx: StrategyContext) -> float:
    """How far inside the world rectangle waypoints stay: the inflation plus half a cell."""
    return (ctx.inflate_cells + 0.5) * ctx.cell_m


def clip_to_world(points_m: np.ndarray, shape: tuple[int, int], cell_m: float,
                  inset_m: float) -> np.ndarray:
    """(k, 2) points clipped into [inset, W - inset] x [inset, H - inset] (a new array)."""
    pts = np.asarray(points_m, dtype=float).reshape(-1, 2)
    width_m, height_m = shape[1] * cell_m, shape[0] * cell_m
    out = np.empty_like(pts)
    out[:, 0] = np.clip(pts[:, 0], inset_m, width_m - inset_m)
    out[:, 1] = np.clip(pts[:, 1], inset_m, height_m - inset_m)
    return out


def nearest_unblocked_m(point_m: np.ndarray, blocked: np.ndarray, cell_m: float,
                        max_radius_cells: int = 30) -> np.ndarray | None:
    """The point itself if its cell is free, else the nearest free cell centre within reach."""
    row, col = xy_to_cell(point_m, cell_m)
    rows, cols = blocked.shape
    row, col = min(max(row, 0), rows - 1), min(max(col, 0), cols - 1)
    if not blocked[row, col]:
        return np.asarray(point_m, dtype=float).copy()
    r0, r1 = max(row - max_radius_cells, 0), min(row + max_radius_cells + 1, rows)
    c0, c1 = max(col - max_radius_cells, 0), min(col + max_radius_cells + 1, cols)
    free = np.argwhere(~blocked[r0:r1, c0:c1])
    if len(free) == 0:
        return None
    d = np.hypot(free[:, 0] + r0 - row, free[:, 1] + c0 - col)
    fr, fc = free[int(np.argmin(d))]
    return np.array([(fc + c0 + 0.5) * cell_m, (fr + r0 + 0.5) * cell_m])


def polyline_blocked(start_m: np.ndarray, path_m: np.ndarray, blocked: np.ndarray,
                     cell_m: float) -> bool:
    """True when the polyline start -> path[0] -> path[1] ... passes a blocked cell."""
    pts = np.vstack([np.asarray(start_m, dtype=float).reshape(1, 2), path_m])
    return any(segment_blocked_m(a, b, blocked, cell_m) for a, b in zip(pts[:-1], pts[1:],
                                                                        strict=False))


class AgentMasks:
    """Masks derived from one robot's map and interference region, cached on revisions."""

    def __init__(self, ctx: StrategyContext, margin_m: float) -> None:
        self.ctx = ctx
        self.shape = ctx.grid_shape
        self._hard_key: int | None = None
        self._hard: np.ndarray | None = None
        self._labels: np.ndarray | None = None
        self._z_key: int | None = None
        self._z: np.ndarray = np.zeros(self.shape, dtype=bool)
        self._z_travel: np.ndarray = np.zeros(self.shape, dtype=bool)
        self.grow_cells = max(0, math.floor(margin_m / 2.0 / ctx.cell_m) - 3)

    def hard(self, cells: np.ndarray, obstacle_revision: int) -> np.ndarray:
        """Known obstacles inflated by the body radius (bool grid)."""
        if self._hard is None or self._hard_key != obstacle_revision:
            self._hard = inflate(cells == OCCUPIED, self.ctx.inflate_cells)
            self._hard_key = obstacle_revision
            self._labels = None
        return self._hard

    def labels(self) -> np.ndarray:
        """8-connected components of the free part of the last ``hard`` mask."""
        assert self._hard is not None
        if self._labels is None:
            _, self._labels = cv2.connectedComponents((~self._hard).astype(np.uint8),
                                                      connectivity=8)
        return self._labels

    def set_interference(self, regions: list[Region], version: int) -> None:
        """Rebuild Z's masks when the interference region changed."""
        if self._z_key == version:
            return
        self._z_key = version
        self._z = regions_mask(regions, self.shape, self.ctx.cell_m)
        self._z_travel = inflate(self._z, self.grow_cells) if self._z.any() else self._z

    @property
    def z(self) -> np.ndarray:
        """Z, eq. 6, as a cell mask."""
        return self._z

    @property
    def z_travel(self) -> np.ndarray:
        """Z grown for travel (see the module docstring)."""
        return self._z_travel


class CachedCoverer(ZigzagCoverer):
    """ZigzagCoverer that plans on the agent's cached hard-obstacle mask.

    The base class inflates the whole map on every call; here the agent hands in the mask it
    already keeps per obstacle revision (``use``), which also carries the body clearance.
    """

    def use(self, masks: AgentMasks, cells: np.ndarray, obstacle_revision: int) -> None:
        self._masks = masks
        self._hard = masks.hard(cells, obstacle_revision)

    def _blocked(self, known_map: np.ndarray) -> np.ndarray:
        return self._hard

    def _reachable(self, position: np.ndarray, point: np.ndarray, blocked: np.ndarray) -> bool:
        prow, pcol = xy_to_cell(position, self.cell_m)
        trow, tcol = xy_to_cell(point, self.cell_m)
        rows, cols = blocked.shape
        if not (0 <= prow < rows and 0 <= pcol < cols) or blocked[prow, pcol]:
            return True
        labels = self._masks.labels()
        return bool(labels[prow, pcol] == labels[trow, tcol])


def unknown_fraction(region: Region, cells: np.ndarray, cell_m: float) -> float:
    """Share of the region's in-grid cells that are still unknown (0 if none is in the grid)."""
    mask = region.mask(cells.shape, cell_m)
    n = int(mask.sum())
    return float(np.count_nonzero(cells[mask] == UNKNOWN)) / n if n else 0.0


def travel_path(start_m: np.ndarray, goal_m: np.ndarray, hard: np.ndarray, soft: np.ndarray,
                cell_m: float, max_steps: int) -> BugResult:
    """Distance Bug from start to goal, soft obstacles blocking unless trapped (section III-B).

    Cells outside the grid are blocked, so the path stays in the world.
    """
    return soft_aware_path(start_m, goal_m, hard, soft, cell_m, max_steps, outside_blocked=True)


def crosses(path_m: np.ndarray, mask: np.ndarray, cell_m: float) -> bool:
    """Whether a polyline passes through the mask."""
    return path_crosses(path_m, mask, cell_m)
