"""The variant ``travel="dijkstra"``: shortest paths with Z as a cost, not as an obstacle.

A departure from the paper's Distance Bug travel (docs/paper-map.md, "Variants"); what it
plans with besides the hard obstacles of ``planning.AgentMasks``:

* **soft obstacles** -- the interference region Z (eq. 6: regions known to be assigned to
  others). A metre inside Z costs ``soft_cost`` (40) extra metres, and a metre within r of Z,
  where the robot's sensor reaches into Z, up to a quarter of that, falling linearly to 0 at
  distance r (a margin of width m = 2r is travelled along its middle line, sensing nothing of
  the neighbours' regions). The explored part C of B = C U Z (eq. 5) is not a travel obstacle:
  the robot always stands in C, and crossing C costs only time, which shortest paths minimise.
* **trapped rule** (``Traveller``): the robot crosses Z only when the path that avoids it is
  longer than ``trap_factor`` (1.5) x the shortest path ignoring Z + ``trap_slack_m`` (5 m);
  then it takes the path that crosses Z least (``trap_cost`` 3 per metre), and the crossing is
  counted (``knowledge.Interference``).
* **travel**, variant ``travel="dijkstra"`` (the default is the paper's Distance Bug,
  ``travel.Navigator._bug_path``): the shortest path on the coarse planning grid
  (``navigation.planner``, Dijkstra on 0.2 m blocks) under those costs, string-pulled into
  straight legs clear of obstacles and of Z. The paper's Distance Bug is local (it only
  knows the obstacle it follows); run on the soft obstacles, which the robot knows exactly,
  it followed the boundary of the union of 4-9 m rectangles the long way round (measured:
  robots sent 10-20 m the wrong way, convoys, stuck) -- what the variant avoids.
"""

from __future__ import annotations

import cv2
import numpy as np

from bullet_search.maps.cells import OCCUPIED
from bullet_search.navigation.planner import Lattice, NavGrid, shortest_paths, simplify_path
from bullet_search.strategies.base import StrategyContext
from bullet_search.strategies.sos.planning import AgentMasks, escape_point, string_pull


def _pool_mean(field: np.ndarray, block: int) -> np.ndarray:
    rows, cols = field.shape
    pr, pc = -rows % block, -cols % block
    f = np.pad(field.astype(np.float32), ((0, pr), (0, pc)), mode="edge") if pr or pc else field
    r, c = f.shape
    return f.reshape(r // block, block, c // block, block).mean(axis=(1, 3))


def soft_cost_field(z: np.ndarray, r_cells: float, soft_cost: float) -> np.ndarray:
    """Extra cost per metre (fine cells): ``soft_cost`` in Z, a quarter of it falling to 0 at r."""
    if not z.any():
        return np.zeros(z.shape, dtype=np.float32)
    d = cv2.distanceTransform((~z).astype(np.uint8), cv2.DIST_L2, 5)
    near = 0.25 * soft_cost * np.clip(1.0 - d / r_cells, 0.0, 1.0)
    return np.where(z, soft_cost, near).astype(np.float32)


class Traveller:
    """Shortest soft-aware paths for one robot (module docstring), one Lattice kept.

    Trapped rule: the path avoiding Z (``soft_cost`` per metre inside it) is taken unless it is
    longer than ``trap_factor`` times the shortest path ignoring Z plus ``trap_slack_m``; then
    the robot is trapped and takes the path that crosses Z least at ``trap_cost`` per metre.
    """

    def __init__(
        self,
        ctx: StrategyContext,
        block: int,
        soft_cost: float,
        trap_cost: float,
        trap_factor: float,
        trap_slack_m: float,
    ) -> None:
        self.ctx = ctx
        self.block = block
        self.costs = (float(soft_cost), float(trap_cost))
        self.trap_factor = float(trap_factor)
        self.trap_slack_m = float(trap_slack_m)
        self._lattice: Lattice | None = None
        self._cost_key: int | None = None
        self._cost: dict[float, np.ndarray] = {}
        self.last_trapped = False

    def block_cost(self, masks: AgentMasks, z_version: int, soft_cost: float) -> np.ndarray:
        if self._cost_key != z_version:
            self._cost = {}
            self._cost_key = z_version
        if soft_cost not in self._cost:
            fine = soft_cost_field(masks.z, self.ctx.r_cells, soft_cost)
            self._cost[soft_cost] = _pool_mean(fine, self.block)
        return self._cost[soft_cost]

    def _route(
        self, grid: NavGrid, start: np.ndarray, node: int, limit_m: float = np.inf
    ) -> np.ndarray | None:
        assert self._lattice is not None
        paths = shortest_paths(grid, start, self._lattice, limit_m)
        if not np.isfinite(paths.dist[node]):
            return None
        pts = paths.path_m(node)
        return pts if len(pts) else np.zeros((0, 2))

    def path(
        self,
        start_m: np.ndarray,
        goal_m: np.ndarray,
        cells: np.ndarray,
        hard: np.ndarray,
        masks: AgentMasks,
        z_version: int,
        clear: np.ndarray | None = None,
    ) -> np.ndarray | None:
        """Waypoints from start to goal (start excluded), or None when no path is known.

        ``clear`` (default ``hard``) is what the straight shortcuts keep clear of."""
        c = self.ctx
        grid = NavGrid.from_map(cells, c.cell_m, self.block, c.inflate_cells)
        if self._lattice is None or self._lattice.shape != grid.shape:
            self._lattice = Lattice(grid.shape)
        start = np.asarray(start_m, dtype=float).reshape(2)
        goal = np.asarray(goal_m, dtype=float).reshape(1, 2)
        lead: list[np.ndarray] = []
        if grid.blocked[grid.node_of(start)]:  # next to an obstacle: first step out of it
            escape = escape_point(start, grid, cells == OCCUPIED, hard, c.cell_m)
            if escape is None:
                return None
            lead = [escape]
            start = escape
        row, col = grid.node_of(goal[0])
        if grid.blocked[row, col]:
            return None
        node = row * grid.shape[1] + col
        self.last_trapped = False
        straight = float(np.hypot(*(goal[0] - start)))
        pts = None
        if masks.z.any():
            grid.extra_cost = self.block_cost(masks, z_version, self.costs[0])
            # a Z-avoiding path longer than this (in cost) means trapped anyway: search no
            # farther, then take the least-crossing path below
            pts = self._route(grid, start, node, 3.0 * straight + 4.0 * self.trap_slack_m)
            if pts is None:
                grid.extra_cost = self.block_cost(masks, z_version, self.costs[1])
                pts, self.last_trapped = self._route(grid, start, node), True
        else:
            pts = self._route(grid, start, node)
        if pts is None:
            return None
        length = _length(np.vstack([start, pts, goal]))
        if (
            masks.z.any()
            and not self.last_trapped
            and (length > self.trap_factor * straight + self.trap_slack_m)
        ):
            grid.extra_cost = None
            # only a free path shorter than this makes the robot trapped: search no farther
            limit = (length - self.trap_slack_m) / self.trap_factor
            free = self._route(grid, start, node, limit)
            if (
                free is not None
                and length
                > self.trap_factor * _length(np.vstack([start, free, goal])) + self.trap_slack_m
            ):
                grid.extra_cost = self.block_cost(masks, z_version, self.costs[1])
                trapped = self._route(grid, start, node)
                if trapped is not None:
                    pts, self.last_trapped = trapped, True
        route = np.vstack([simplify_path(pts), goal]) if len(pts) else goal
        pulled = string_pull(start, route, (hard if clear is None else clear) | masks.z, c.cell_m)
        return np.vstack([*lead, pulled]) if lead else pulled


def _length(points: np.ndarray) -> float:
    return float(np.hypot(*np.diff(points, axis=0).T).sum()) if len(points) > 1 else 0.0
