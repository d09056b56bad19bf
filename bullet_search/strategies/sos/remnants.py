"""Which remnant seeds an SOS robot visits (paper section III-B leaves the visit open).

The paper's seeds estimate how much of a finished region is left and where; the robot then
visits them (``RemnantVisits``, nearest first). How it visits them is ours: a seed can lie
in a sliver the zigzag left between two lane ends (the pattern covers 99.9 % of the region, the
rest is such slivers) or at the world's edge, a few hundred cells, while the trip there crosses
the region the robot has just covered and re-senses its own cells all the way (the ``own``
loss, docs/metrics.md). ``worth_the_trip`` keeps a seed only when its unexplored pocket -- the
8-connected unknown cells of the region around it, on the robot's own map -- holds at least
``share`` of what the trip's steps could sense, 2 gamma r per step over the distance less r
(the seed is sensed from r away); the distance is the way round the known obstacles
(``trip_lengths_m``), not the straight line.

Measured (open world, N = 2, seed 3): a robot crossed its 15 m region twice for two slivers
at its edges, 230 steps re-sensing its own cells (20.7 % of A(tau) ``own`` for that robot).
Weighed by the straight line, a pocket behind a wall looked close: world1, N = 2, seed 0,
robot 1 took a strip 2.4 m off in a straight line and 15 m by the way round the wall's end
(306 remnant steps, ``own`` 23.3 % of A(tau)); by the way, 186 steps and 20.5 %.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from bullet_search.navigation.cell_walks import UNKNOWN, xy_to_cells
from bullet_search.navigation.planner import Lattice, NavGrid, shortest_paths
from bullet_search.strategies.base import RobotView, StrategyContext
from bullet_search.strategies.sos.region import Region
from bullet_search.strategies.sos.seeds import sample_seeds, unexplored_estimate, worth_covering

TRIP_SHARE = 0.5  # a pocket must hold this share of what the trip's steps could sense


def remnant_seeds(
    region: Region,
    view: RobotView,
    rng: np.random.Generator,
    z_mask: np.ndarray,
    *,
    seeds: int,
    min_fraction: float,
    time_left: float,
    lane_m: float,
    step_m: float,
    fresh_overhead_steps: float,
) -> np.ndarray | None:
    """The seeds left to visit when a region's pattern ends (section III-B), or None.

    ``seeds`` points uniform over the region (from the run's generator) estimate what is
    still unexplored and accessible on the robot's map (``seeds.unexplored_estimate``); those
    in Z (others' regions) are left out. When that share is worth the time left against a
    fresh region (``seeds.worth_covering``) the remaining points are returned, else None.
    """
    cell_m = view.map.cell_m
    samples = sample_seeds(region, seeds, rng)
    _, points = unexplored_estimate(region, view.map.cells, samples, cell_m, from_xy_m=view.xy_m)
    if len(points):
        rows, cols = xy_to_cells(points, cell_m)
        points = points[~z_mask[rows, cols]]
    if worth_covering(
        len(points) / seeds,
        region.area_m2,
        time_left,
        lane_width_m=lane_m,
        step_m=step_m,
        min_fraction=min_fraction,
        fresh_overhead_steps=fresh_overhead_steps,
    ):
        return points
    return None


def pocket_cells(
    region: Region, known_map: np.ndarray, points_m: np.ndarray, cell_m: float
) -> np.ndarray:
    """For each point, the size (cells) of the 8-connected unknown pocket of the region (on
    the grid) that holds it; 0 for a point on a known cell or outside that window."""
    points_m = np.asarray(points_m, dtype=float).reshape(-1, 2)
    out = np.zeros(len(points_m), dtype=np.int64)
    if len(points_m) == 0:
        return out
    rows, cols = known_map.shape
    c0 = max(0, math.floor(region.x_m / cell_m))
    c1 = min(cols, math.ceil(region.x2_m / cell_m))
    r0 = max(0, math.floor(region.y_m / cell_m))
    r1 = min(rows, math.ceil(region.y2_m / cell_m))
    if r0 >= r1 or c0 >= c1:
        return out
    unknown = (known_map[r0:r1, c0:c1] == UNKNOWN).astype(np.uint8)
    _, labels, stats, _ = cv2.connectedComponentsWithStats(unknown, connectivity=8)
    pr, pc = xy_to_cells(points_m, cell_m)
    inside = (pr >= r0) & (pr < r1) & (pc >= c0) & (pc < c1)
    lab = labels[pr[inside] - r0, pc[inside] - c0]
    sizes = stats[:, cv2.CC_STAT_AREA].astype(np.int64)
    out[inside] = np.where(lab > 0, sizes[lab], 0)
    return out


def worth_the_trip(
    pockets_cells: np.ndarray,
    distances_m: np.ndarray,
    r_m: float,
    r_cells: float,
    gamma: float,
    cell_m: float,
    share: float = TRIP_SHARE,
) -> np.ndarray:
    """Bool per seed: its pocket >= ``share`` x (2 gamma r cells per step) x the trip's steps,
    the trip being the distance given (the way there, ``trip_lengths_m``) less r at gamma cells
    per step."""
    trip_steps = np.maximum(np.asarray(distances_m, dtype=float) - r_m, 0.0) / (gamma * cell_m)
    return np.asarray(pockets_cells) >= share * 2.0 * gamma * r_cells * trip_steps


def trip_lengths_m(
    grid: NavGrid, start_m: np.ndarray, points_m: np.ndarray, lattice: Lattice | None = None
) -> np.ndarray:
    """The way from ``start_m`` to each point round the known obstacles (metres, the planning
    grid's shortest path, never less than the straight line; the straight line where the
    grid finds no way, e.g. through a gap narrower than a block)."""
    points_m = np.asarray(points_m, dtype=float).reshape(-1, 2)
    straight = np.hypot(*(points_m - np.asarray(start_m, dtype=float)[:2]).T)
    if len(points_m) == 0:
        return straight
    paths = shortest_paths(grid, np.asarray(start_m, dtype=float)[:2], lattice)
    rows, cols = grid.shape
    br = np.clip((points_m[:, 1] / grid.block_m).astype(np.int64), 0, rows - 1)
    bc = np.clip((points_m[:, 0] / grid.block_m).astype(np.int64), 0, cols - 1)
    way = paths.dist[br * cols + bc]
    return np.where(np.isfinite(way), np.maximum(way, straight), straight)


class RemnantVisits:
    """One robot's remnant round: the seeds still to visit and the one it heads for.

    ``next_target`` drops the seeds sensed since (their cell is known), and when the target is
    gone chooses the nearest seed by the way round the known obstacles (``trip_lengths_m``),
    first dropping those not ``worth_the_trip`` (``trip_share`` None: every seed is visited).
    """

    def __init__(
        self, ctx: StrategyContext, block_cells: int, trip_share: float | None = TRIP_SHARE
    ) -> None:
        self.ctx = ctx
        self.block_cells = int(block_cells)
        self.trip_share = trip_share
        self.points = np.zeros((0, 2))
        self.target: np.ndarray | None = None
        self._lattice: Lattice | None = None  # the planning grid's graph, kept between trips

    def start(self, points_m: np.ndarray) -> None:
        """A new round over these seeds."""
        self.points = points_m
        self.target = None

    def drop_target(self) -> None:
        """Give the seed headed for up (no way there, or no progress)."""
        if self.target is not None and len(self.points):
            d = np.hypot(*(self.points - self.target).T)
            self.points = self.points[d > 1e-9]
        self.target = None

    def next_target(self, view: RobotView, region: Region) -> np.ndarray | None:
        """The seed to head for now, or None when none is left worth the trip."""
        cells = view.map.cells
        cell_m = self.ctx.cell_m
        if len(self.points) == 0:
            return None
        rows, cols = xy_to_cells(self.points, cell_m)
        self.points = self.points[cells[rows, cols] == UNKNOWN]
        if len(self.points) == 0:
            return None
        if self.target is None or not (self.points == self.target).all(axis=1).any():
            # (the target still among the seeds: np.array_equal(target, q) for any q, at once)
            d = self.trip_lengths_m(view, self.points)
            if self.trip_share is not None:  # slivers far off are not worth the trip
                c = self.ctx
                keep = worth_the_trip(
                    pocket_cells(region, cells, self.points, cell_m),
                    d,
                    c.r_m,
                    c.r_cells,
                    c.gamma,
                    cell_m,
                    self.trip_share,
                )
                self.points, d = self.points[keep], d[keep]
                if len(self.points) == 0:
                    return None
            self.target = self.points[int(np.argmin(d))].copy()
        return self.target

    def trip_lengths_m(self, view: RobotView, points_m: np.ndarray) -> np.ndarray:
        """The way from the robot to each point round the known obstacles."""
        grid = NavGrid.from_map(
            view.map.cells, self.ctx.cell_m, self.block_cells, self.ctx.inflate_cells
        )
        if self._lattice is None or self._lattice.shape != grid.shape:
            self._lattice = Lattice(grid.shape)
        return trip_lengths_m(grid, view.xy_m, points_m, self._lattice)
