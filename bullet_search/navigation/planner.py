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

import functools
import math
from dataclasses import dataclass

import numpy as np

from bullet_search.maps.cells import OCCUPIED, UNKNOWN
from bullet_search.navigation.pooling import Inflation, pool_any, pool_mean

SQRT2 = float(np.sqrt(2.0))


@dataclass
class NavGrid:
    """The coarse planning grid of one map at one moment."""

    blocked: np.ndarray  # bool (R, C)
    unknown_share: np.ndarray  # float (R, C): share of unknown fine cells per block
    block: int
    cell_m: float
    extra_cost: np.ndarray | None = None  # float (R, C) added per metre through a block
    origin: tuple[int, int] = (0, 0)  # (row, col) of this grid's block [0, 0] in the full grid

    @classmethod
    def from_map(
        cls,
        cells: np.ndarray,
        cell_m: float,
        block: int = 4,
        inflate_cells: int = 0,
        soft_mask: np.ndarray | None = None,
        soft_cost: float = 0.0,
        inflation: Inflation | None = None,
    ) -> NavGrid:
        """Pool a fine map; ``soft_mask`` (fine bool) adds ``soft_cost`` per metre inside it.

        ``inflation`` (a robot's own ``Inflation``) re-inflates only where the map changed.
        """
        occ = cells == OCCUPIED
        if inflate_cells > 0:
            if inflation is None or inflation.inflate_cells != inflate_cells:
                inflation = Inflation(inflate_cells)
            occ = inflation.update(occ)
        blocked = pool_any(occ, block)
        unknown_share = pool_mean(cells == UNKNOWN, block)
        extra = None
        if soft_mask is not None and soft_cost > 0:
            extra = pool_mean(soft_mask, block) * float(soft_cost)
        return cls(blocked, unknown_share, block, cell_m, extra)

    @property
    def shape(self) -> tuple[int, int]:
        rows, cols = self.blocked.shape
        return rows, cols

    @property
    def block_m(self) -> float:
        return self.block * self.cell_m

    def node_of(self, xy_m: np.ndarray) -> tuple[int, int]:
        """(row, col) block of a point in this grid, clipped to the grid."""
        rows, cols = self.shape
        col = _floor_clip(xy_m[0] / self.block_m, self.origin[1], cols - 1)
        row = _floor_clip(xy_m[1] / self.block_m, self.origin[0], rows - 1)
        return row, col

    def centre_m(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """(k, 2) metres of block centres (rows, cols in this grid)."""
        x = (cols + self.origin[1] + 0.5) * self.block_m
        y = (rows + self.origin[0] + 0.5) * self.block_m
        out = np.empty((np.size(x), 2), dtype=np.result_type(x, y))
        out[:, 0] = x
        out[:, 1] = y
        return out

    def window(self, xy_m: np.ndarray, half_blocks: int) -> tuple[NavGrid, tuple[slice, slice]]:
        """A (2h+1)-square sub-grid centred on a point's block, padded with blocked blocks.

        Returns the window and the slices of the full grid it holds (for cropping masks with
        ``crop``). The fixed size lets one Lattice serve every window.
        """
        size = 2 * half_blocks + 1
        r, c = self.node_of(xy_m)
        r0, c0 = r - half_blocks, c - half_blocks
        blocked = np.ones((size, size), dtype=bool)
        unknown = np.zeros((size, size), dtype=np.float32)
        extra = None if self.extra_cost is None else np.zeros((size, size), np.float32)
        rows, cols = self.shape
        sr = slice(max(r0, 0), min(r0 + size, rows))
        sc = slice(max(c0, 0), min(c0 + size, cols))
        dr = slice(sr.start - r0, sr.stop - r0)
        dc = slice(sc.start - c0, sc.stop - c0)
        blocked[dr, dc] = self.blocked[sr, sc]
        unknown[dr, dc] = self.unknown_share[sr, sc]
        if extra is not None and self.extra_cost is not None:
            extra[dr, dc] = self.extra_cost[sr, sc]
        win = NavGrid(
            blocked,
            unknown,
            self.block,
            self.cell_m,
            extra,
            (self.origin[0] + r0, self.origin[1] + c0),
        )
        return win, (sr, sc, dr, dc)  # type: ignore[return-value]


def _floor_clip(v: float, offset: int, hi: int) -> int:
    """int(clip(floor(v) - offset, 0, hi)) on a scalar, without numpy's scalar overhead
    (node_of runs ~ 3 times a plan). Infinite v clips to an end; NaN raises, as before."""
    f = math.floor(v) if math.isfinite(v) else v
    return int(min(max(f - offset, 0), hi))


def crop(mask: np.ndarray, slices: tuple, size: int, fill: bool = False) -> np.ndarray:
    """Cut a full-grid mask to a window made by ``NavGrid.window``."""
    sr, sc, dr, dc = slices
    out = np.full((size, size), fill, dtype=mask.dtype)
    out[dr, dc] = mask[sr, sc]
    return out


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


DIRECTIONS = ((0, 1), (0, -1), (1, 0), (-1, 0), (1, 1), (1, -1), (-1, 1), (-1, -1))
"""The 8 moves in the order a block's edges are stored (straight ones first)."""

MEMO_ENTRIES = 2
"""Dijkstra results a ``Lattice`` keeps, keyed by the graph's content and the source."""


class Lattice:
    """All 8-neighbour edges of an (R, C) block grid, in the order Dijkstra is given them.

    Built once per grid shape (an agent keeps one) so that each plan only masks edges.
    Node ``i``'s edges come in ``DIRECTIONS`` order, skipping moves off the grid; a diagonal
    move needs both orthogonal blocks it passes free, so corners are never cut.

    The lattice also remembers its last ``MEMO_ENTRIES`` Dijkstra results keyed by content
    (free mask, source, limit, extra cost, block size): a robot in open space often plans
    from the same window with the same free blocks, and the answer is then the same arrays
    (world2, ARS, grid, 3 robots: 503 of 1,585 calls). A result depends on nothing else, so
    the memo changes no decision.
    """

    def __init__(self, shape: tuple[int, int]) -> None:
        rows, cols = (int(v) for v in shape)
        self.shape = shape
        self.src, self.dst, self.length = _lattice_arrays(rows, cols)
        self.n = rows * cols
        self.memo: dict[bytes, tuple[np.ndarray, np.ndarray]] = {}


@functools.lru_cache(maxsize=8)
def _lattice_arrays(rows: int, cols: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per (node, direction) slot, flattened node-major: the node, the neighbour (int32; a
    move off the grid points back at the node, it is never kept) and the move's length in
    blocks. Built once per shape and shared read-only by every agent's ``Lattice``."""
    idx = np.arange(rows * cols, dtype=np.int32).reshape(rows, cols)
    dst = np.empty((rows, cols, len(DIRECTIONS)), np.int32)
    length = np.empty((rows, cols, len(DIRECTIONS)), np.float64)
    for k, (dr, dc) in enumerate(DIRECTIONS):
        inside = np.zeros((rows, cols), bool)
        inside[max(0, -dr) : rows - max(0, dr), max(0, -dc) : cols - max(0, dc)] = True
        rr = np.clip(np.arange(rows) + dr, 0, rows - 1)
        cc = np.clip(np.arange(cols) + dc, 0, cols - 1)
        dst[:, :, k] = np.where(inside, idx[rr][:, cc], idx)
        length[:, :, k] = SQRT2 if dr and dc else 1.0
    src = np.repeat(idx.ravel(), len(DIRECTIONS))
    arrays = (src, dst.ravel(), length.ravel())
    for arr in arrays:
        arr.setflags(write=False)
    return arrays


def _edge_mask(free: np.ndarray) -> np.ndarray:
    """Bool (R*C*8,) node-major: the slots whose move stays on free blocks (and, diagonal,
    passes two free orthogonal blocks). Shifted slices of a padded mask, measured faster than
    gathering the four ends of every edge (benchmarks/results-timings.md)."""
    rows, cols = free.shape
    pad = np.zeros((rows + 2, cols + 2), bool)
    pad[1:-1, 1:-1] = free
    ok = np.empty((len(DIRECTIONS), rows, cols), bool)
    straight: dict[tuple[int, int], int] = {}
    for k, (dr, dc) in enumerate(DIRECTIONS):
        nbr = pad[1 + dr : rows + 1 + dr, 1 + dc : cols + 1 + dc]
        if dr and dc:  # the diagonal passes the straight moves (dr, 0) and (0, dc)
            np.logical_and(ok[straight[(dr, 0)]], ok[straight[(0, dc)]], out=ok[k])
            ok[k] &= nbr
        else:
            np.logical_and(free, nbr, out=ok[k])
            straight[(dr, dc)] = k
    return ok.transpose(1, 2, 0).ravel()


def shortest_paths(
    grid: NavGrid, start_xy_m: np.ndarray, lattice: Lattice | None = None, limit_m: float = np.inf
) -> ShortestPaths:
    """Dijkstra from the robot's block (or the nearest unblocked one when it stands in one).

    ``limit_m`` stops the search at that path length (blocks beyond stay unreachable).
    The returned ``dist`` and ``pred`` are read-only (a lattice's memo may share them).
    """
    if lattice is None or lattice.shape != grid.shape:
        lattice = Lattice(grid.shape)
    start = _nearest_free(grid, grid.node_of(start_xy_m))
    free = ~grid.blocked
    free[start] = True
    source = int(start[0] * grid.shape[1] + start[1])
    extra = b"" if grid.extra_cost is None else grid.extra_cost.tobytes()
    head = np.array([source, limit_m, grid.block_m, len(extra)], np.float64).tobytes()
    key = head + free.tobytes() + extra
    hit = lattice.memo.get(key)
    if hit is not None:
        return ShortestPaths(grid, source, hit[0], hit[1])
    ok = _edge_mask(free)
    dst = lattice.dst[ok]
    w = lattice.length[ok] * grid.block_m
    if grid.extra_cost is not None:
        e = grid.extra_cost.ravel()
        src = lattice.src[ok]
        w = w + 0.5 * (e[src] + e[dst]) * w
    from scipy.sparse import csr_matrix  # lazy: a costly import (benchmarks/results-timings.md)
    from scipy.sparse.csgraph import dijkstra

    indptr = np.zeros(lattice.n + 1, dtype=np.int64)
    # 8 bools of a node's slots are one uint64: its set bits count the node's edges
    np.cumsum(np.bitwise_count(ok.view(np.uint64)), out=indptr[1:])
    graph = csr_matrix((w, dst, indptr), shape=(lattice.n, lattice.n))
    dist, pred = dijkstra(
        graph, directed=True, indices=source, return_predecessors=True, limit=limit_m
    )
    dist.setflags(write=False)
    pred.setflags(write=False)
    if len(lattice.memo) >= MEMO_ENTRIES:
        del lattice.memo[next(iter(lattice.memo))]  # the oldest entry
    lattice.memo[key] = (dist, pred)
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


def path_blocked_near(
    cells: np.ndarray,
    cell_m: float,
    path_m: np.ndarray,
    xy_m: np.ndarray,
    radius_m: float,
    clearance_cells: int,
) -> bool:
    """True when a waypoint within ``radius_m`` of the robot has a known obstacle within
    ``clearance_cells`` (square neighbourhood) on the fine map.

    New obstacles only appear within sensing range, so after the map changed only the nearby
    part of a path needs checking; this is a cheap, slightly conservative stand-in for
    rebuilding the planning grid (it may ask for a re-plan the planner would not need).
    """
    if len(path_m) == 0:
        return False
    near = path_m[np.hypot(path_m[:, 0] - xy_m[0], path_m[:, 1] - xy_m[1]) <= radius_m]
    if len(near) == 0:
        return False
    rows, cols = cells.shape
    k = clearance_cells
    for x, y in near:
        c, r = int(x / cell_m), int(y / cell_m)
        win = cells[max(r - k, 0) : min(r + k + 1, rows), max(c - k, 0) : min(c + k + 1, cols)]
        if (win == OCCUPIED).any():
            return True
    return False
