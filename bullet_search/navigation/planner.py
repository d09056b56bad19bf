"""Shortest paths on a robot's own map, on a coarse planning grid (Dijkstra via scipy).

The 5 cm map is pooled into square blocks (default 4 x 4 cells = 0.2 m) so a whole-map
Dijkstra costs milliseconds. A block is blocked when any of its cells is a known obstacle after
inflating obstacles by the robot's body radius (bullet backend; the grid backend's point robots
use no inflation). Unknown space is passable (optimistic planning, as in frontier exploration).
Paths go through block centres, 8-connected without cutting corners, so every point of a path
lies in unblocked blocks: the robot's centre stays at least the inflation radius from known
obstacles.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from bullet_search.maps.cells import OCCUPIED, UNKNOWN

SQRT2 = float(np.sqrt(2.0))


def _disk_kernel(radius_cells: int) -> np.ndarray:
    size = 2 * radius_cells + 1
    return cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (size, size))


def _pool_any(mask: np.ndarray, block: int) -> np.ndarray:
    rows, cols = mask.shape
    pr, pc = -rows % block, -cols % block
    if pr or pc:
        mask = np.pad(mask, ((0, pr), (0, pc)), constant_values=False)
    r, c = mask.shape
    return mask.reshape(r // block, block, c // block, block).any(axis=(1, 3))


def _pool_mean(mask: np.ndarray, block: int) -> np.ndarray:
    rows, cols = mask.shape
    pr, pc = -rows % block, -cols % block
    m = mask.astype(np.float32)
    if pr or pc:
        m = np.pad(m, ((0, pr), (0, pc)), constant_values=0.0)
    r, c = m.shape
    return m.reshape(r // block, block, c // block, block).mean(axis=(1, 3))


@dataclass
class NavGrid:
    """The coarse planning grid of one map at one moment."""

    blocked: np.ndarray  # bool (R, C)
    unknown_share: np.ndarray  # float (R, C): share of unknown fine cells per block
    block: int
    cell_m: float
    extra_cost: np.ndarray | None = None  # float (R, C) added per metre through a block

    @classmethod
    def from_map(
        cls,
        cells: np.ndarray,
        cell_m: float,
        block: int = 4,
        inflate_cells: int = 0,
        soft_mask: np.ndarray | None = None,
        soft_cost: float = 0.0,
    ) -> NavGrid:
        """Pool a fine map; ``soft_mask`` (fine bool) adds ``soft_cost`` per metre inside it."""
        occ = (cells == OCCUPIED).astype(np.uint8)
        if inflate_cells > 0 and occ.any():
            occ = cv2.dilate(occ, _disk_kernel(inflate_cells))
        blocked = _pool_any(occ.astype(bool), block)
        unknown_share = _pool_mean(cells == UNKNOWN, block)
        extra = None
        if soft_mask is not None and soft_cost > 0:
            extra = _pool_mean(soft_mask, block) * float(soft_cost)
        return cls(blocked, unknown_share, block, cell_m, extra)

    @property
    def shape(self) -> tuple[int, int]:
        return self.blocked.shape  # type: ignore[return-value]

    @property
    def block_m(self) -> float:
        return self.block * self.cell_m

    def node_of(self, xy_m: np.ndarray) -> tuple[int, int]:
        """(row, col) block of a point, clipped to the grid."""
        rows, cols = self.shape
        col = int(np.clip(np.floor(xy_m[0] / self.block_m), 0, cols - 1))
        row = int(np.clip(np.floor(xy_m[1] / self.block_m), 0, rows - 1))
        return row, col

    def centre_m(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """(k, 2) metres of block centres."""
        return np.stack([(cols + 0.5) * self.block_m, (rows + 0.5) * self.block_m], axis=1)


@dataclass
class ShortestPaths:
    """Dijkstra result from one source: distances (metres, with extra cost) and predecessors."""

    grid: NavGrid
    source: int
    dist: np.ndarray  # (R*C,)
    pred: np.ndarray  # (R*C,)

    def reachable(self) -> np.ndarray:
        return np.isfinite(self.dist).reshape(self.grid.shape)

    def path_nodes(self, target: int) -> list[int]:
        if not np.isfinite(self.dist[target]):
            return []
        nodes = [target]
        while nodes[-1] != self.source:
            p = int(self.pred[nodes[-1]])
            if p < 0:
                return []
            nodes.append(p)
        nodes.reverse()
        return nodes

    def path_m(self, target: int, drop_first: bool = True) -> np.ndarray:
        """Waypoints (k, 2) of block centres from the source's block to ``target``'s.

        ``drop_first`` leaves out the source block's centre (the robot already stands in it).
        """
        nodes = self.path_nodes(target)
        if not nodes:
            return np.zeros((0, 2))
        rows, cols = np.divmod(np.asarray(nodes), self.grid.shape[1])
        pts = self.grid.centre_m(rows, cols)
        if drop_first and len(pts) > 1:
            pts = pts[1:]  # the robot is already in the first block
        return pts


def _nearest_free(grid: NavGrid, node: tuple[int, int]) -> tuple[int, int]:
    if not grid.blocked[node]:
        return node
    free = np.argwhere(~grid.blocked)
    if len(free) == 0:
        return node
    d = np.abs(free - np.asarray(node)).sum(axis=1)
    r, c = free[int(np.argmin(d))]
    return int(r), int(c)


def shortest_paths(grid: NavGrid, start_xy_m: np.ndarray) -> ShortestPaths:
    """Dijkstra from the robot's block (or the nearest unblocked one when it stands in one)."""
    rows, cols = grid.shape
    start = _nearest_free(grid, grid.node_of(start_xy_m))
    free = ~grid.blocked
    free[start] = True
    idx = np.arange(rows * cols).reshape(rows, cols)
    extra = grid.extra_cost
    src_l: list[np.ndarray] = []
    dst_l: list[np.ndarray] = []
    w_l: list[np.ndarray] = []
    step = grid.block_m

    def add(a_sl, b_sl, length: float, ok: np.ndarray) -> None:
        a = idx[a_sl][ok]
        b = idx[b_sl][ok]
        w = np.full(a.shape, length * step)
        if extra is not None:
            w = w + 0.5 * (extra[a_sl][ok] + extra[b_sl][ok]) * length * step
        src_l.append(a)
        dst_l.append(b)
        w_l.append(w)

    # right and up
    add((slice(None), slice(0, -1)), (slice(None), slice(1, None)), 1.0,
        free[:, :-1] & free[:, 1:])
    add((slice(0, -1), slice(None)), (slice(1, None), slice(None)), 1.0,
        free[:-1, :] & free[1:, :])
    # diagonals without corner cutting
    diag = free[:-1, :-1] & free[1:, 1:] & free[:-1, 1:] & free[1:, :-1]
    add((slice(0, -1), slice(0, -1)), (slice(1, None), slice(1, None)), SQRT2, diag)
    add((slice(0, -1), slice(1, None)), (slice(1, None), slice(0, -1)), SQRT2, diag)
    src = np.concatenate(src_l)
    dst = np.concatenate(dst_l)
    w = np.concatenate(w_l)
    n = rows * cols
    graph = coo_matrix((w, (src, dst)), shape=(n, n)).tocsr()
    source = int(idx[start])
    dist, pred = dijkstra(graph, directed=False, indices=source, return_predecessors=True)
    return ShortestPaths(grid, source, dist, pred)


def simplify_path(points: np.ndarray) -> np.ndarray:
    """Drop interior points that lie on a straight run (same step direction)."""
    if len(points) <= 2:
        return points
    d = np.diff(points, axis=0)
    d = np.round(d / np.maximum(np.abs(d).max(axis=1, keepdims=True), 1e-12), 6)
    keep = np.ones(len(points), dtype=bool)
    keep[1:-1] = np.any(d[1:] != d[:-1], axis=1)
    return points[keep]


def path_blocked(grid: NavGrid, path_m: np.ndarray) -> bool:
    """True when any waypoint of the path now lies in a blocked block."""
    if len(path_m) == 0:
        return False
    rows, cols = grid.shape
    c = np.clip((path_m[:, 0] / grid.block_m).astype(int), 0, cols - 1)
    r = np.clip((path_m[:, 1] / grid.block_m).astype(int), 0, rows - 1)
    return bool(grid.blocked[r, c].any())
