"""The planner's fast paths give the same bits as the plain constructions they replace.

Speed work on the decide phase (issue #11) must not change a decision: the CSR graph built
from shifted slices, the Dijkstra memo, the 4-cell pooling, the incremental inflation and the
frontier filter are each checked here against a straightforward reference on seeded random
grids (the references are the constructions the planner used before).
"""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from bullet_search.maps.cells import FREE, OCCUPIED, UNKNOWN
from bullet_search.navigation import frontier_cells as fr
from bullet_search.navigation.planner import (
    DIRECTIONS,
    MEMO_ENTRIES,
    Lattice,
    NavGrid,
    shortest_paths,
)
from bullet_search.navigation.pooling import Inflation, disk_kernel, pool_any, pool_mean

SQRT2 = float(np.sqrt(2.0))


def reference_paths(grid: NavGrid, source: int) -> tuple[np.ndarray, np.ndarray]:
    """Dijkstra on edges listed one by one: node-major, moves in ``DIRECTIONS`` order, a move
    kept when both ends (and, diagonal, both blocks passed) are free."""
    rows, cols = grid.shape
    free = ~grid.blocked
    free.flat[source] = True
    data, indices, indptr = [], [], [0]
    e = None if grid.extra_cost is None else grid.extra_cost.ravel()
    for r in range(rows):
        for c in range(cols):
            for dr, dc in DIRECTIONS:
                rr, cc = r + dr, c + dc
                if not (0 <= rr < rows and 0 <= cc < cols):
                    continue
                if not (free[r, c] and free[rr, cc] and free[rr, c] and free[r, cc]):
                    continue
                w = (SQRT2 if dr and dc else 1.0) * grid.block_m
                if e is not None:
                    # the planner's arithmetic: float32 sum and half, times the float64 weight
                    w = w + float(np.float32(0.5) * (e[r * cols + c] + e[rr * cols + cc])) * w
                data.append(w)
                indices.append(rr * cols + cc)
            indptr.append(len(data))
    n = rows * cols
    graph = csr_matrix(
        (np.array(data, float), np.array(indices, np.int32), np.array(indptr)), shape=(n, n)
    )
    return dijkstra(graph, directed=True, indices=source, return_predecessors=True)


def random_grid(rng: np.random.Generator, extra: bool) -> NavGrid:
    rows, cols = (int(v) for v in rng.integers(3, 14, 2))
    blocked = rng.random((rows, cols)) < rng.uniform(0.0, 0.4)
    unknown = rng.random((rows, cols)).astype(np.float32)
    cost = (rng.integers(0, 17, (rows, cols)) / 16 * 4.0).astype(np.float32) if extra else None
    return NavGrid(blocked, unknown, 4, 0.05, cost)


@pytest.mark.parametrize("extra", [False, True])
def test_shortest_paths_equal_the_edge_by_edge_graph(extra):
    rng = np.random.default_rng(11 if extra else 7)
    for _ in range(60):
        grid = random_grid(rng, extra)
        rows, cols = grid.shape
        start = np.array([rng.uniform(0, cols), rng.uniform(0, rows)]) * grid.block_m
        sp = shortest_paths(grid, start)
        dist, pred = reference_paths(grid, sp.source)
        assert dist.tobytes() == sp.dist.tobytes()
        assert pred.tobytes() == sp.pred.tobytes()


def test_memo_returns_the_same_arrays_for_the_same_graph_only():
    grid = NavGrid(np.zeros((6, 7), bool), np.zeros((6, 7), np.float32), 4, 0.05)
    lattice = Lattice(grid.shape)
    a = shortest_paths(grid, np.array([0.3, 0.3]), lattice)
    b = shortest_paths(grid, np.array([0.35, 0.25]), lattice)  # the same block
    assert b.dist is a.dist and b.pred is a.pred
    assert not a.dist.flags.writeable and not a.pred.flags.writeable
    grid.blocked[2, 3] = True  # another graph: computed anew, not the memo's
    c = shortest_paths(grid, np.array([0.3, 0.3]), lattice)
    assert c.dist is not a.dist and not np.isfinite(c.dist[2 * 7 + 3])
    for x in (0.5, 0.7, 0.9):
        shortest_paths(grid, np.array([x, 0.3]), lattice)
    assert len(lattice.memo) == MEMO_ENTRIES


@pytest.mark.parametrize("shape", [(480, 600), (40, 36), (42, 37)])
def test_pooling_equals_dilation_and_area_resize(shape):
    rng = np.random.default_rng(3)
    for p in (0.0, 0.02, 0.5, 1.0):
        mask = rng.random(shape) < p
        rows, cols = shape
        pr, pc = -rows % 4, -cols % 4
        m = np.pad(mask.astype(np.uint8), ((0, pr), (0, pc)))
        grown = cv2.dilate(m, np.ones((4, 4), np.uint8), anchor=(0, 0), borderValue=0)
        assert np.array_equal(pool_any(mask, 4), grown[::4, ::4] > 0)
        mean = pool_mean(mask, 4)
        if pr == 0 and pc == 0:
            ref = cv2.resize(
                mask.astype(np.float32), (cols // 4, rows // 4), interpolation=cv2.INTER_AREA
            )
            assert mean.dtype == np.float32 and mean.tobytes() == ref.tobytes()
        assert np.allclose(mean[: rows // 4, : cols // 4] * 16, _block_counts(mask))


def _block_counts(mask: np.ndarray) -> np.ndarray:
    r, c = mask.shape[0] // 4, mask.shape[1] // 4
    return mask[: 4 * r, : 4 * c].reshape(r, 4, c, 4).sum(axis=(1, 3))


def test_incremental_inflation_equals_whole_map_dilation():
    rng = np.random.default_rng(5)
    for k in (1, 4):
        inflation = Inflation(k)
        occ = rng.random((90, 70)) < 0.01
        for t in range(80):
            occ = occ.copy()
            if t % 9 == 0:
                occ = rng.random(occ.shape) < 0.02  # a whole new map (a merge)
            else:
                r, c = (int(v) for v in rng.integers(0, 90, 2))
                occ[r : r + 5, c : c + 4] = rng.random(occ[r : r + 5, c : c + 4].shape) < 0.5
            padded = cv2.copyMakeBorder(
                occ.astype(np.uint8), k, k, k, k, cv2.BORDER_CONSTANT, value=1
            )
            ref = cv2.dilate(padded, disk_kernel(k))[k:-k, k:-k] > 0
            assert np.array_equal(inflation.update(occ), ref)


def test_from_map_with_inflation_keeps_the_blocked_mask():
    cells = np.full((60, 40), FREE, np.uint8)
    cells[:30, 18:22] = OCCUPIED
    cells[40:, :] = UNKNOWN
    inflation = Inflation(4)
    first = NavGrid.from_map(cells, 0.05, 4, 4, inflation=inflation)
    cells[50:52, 5:7] = OCCUPIED  # seen later
    again = NavGrid.from_map(cells, 0.05, 4, 4, inflation=inflation)
    plain = NavGrid.from_map(cells, 0.05, 4, 4)
    assert np.array_equal(again.blocked, plain.blocked)
    assert not np.array_equal(first.blocked, again.blocked)
    assert again.unknown_share.tobytes() == plain.unknown_share.tobytes()


def test_frontier_filter_equals_connected_components():
    rng = np.random.default_rng(9)
    for _ in range(300):
        rows, cols = (int(v) for v in rng.integers(1, 25, 2))
        grid = NavGrid(
            rng.random((rows, cols)) < rng.uniform(0, 0.5),
            rng.random((rows, cols)).astype(np.float32),
            4,
            0.05,
        )
        unknown = grid.unknown_share > fr.UNKNOWN_BLOCK
        raw = fr.frontier_mask(grid, min_region_blocks=1)
        n, labels, stats, _ = cv2.connectedComponentsWithStats(raw.astype(np.uint8), 8)
        keep = stats[:, cv2.CC_STAT_AREA] >= 2
        keep[0] = False
        assert np.array_equal(fr.frontier_mask(grid), keep[labels] & raw)
        assert not (fr.frontier_mask(grid) & unknown).any()


def test_node_of_clips_and_floors_like_numpy():
    grid = NavGrid(np.zeros((5, 8), bool), np.zeros((5, 8), np.float32), 4, 0.05, origin=(2, 3))
    for x, y in [(0.0, 0.0), (0.79, 0.61), (1.0, 1.4), (-3.0, 9.0), (np.inf, -np.inf)]:
        col = int(np.clip(np.floor(x / 0.2) - 3, 0, 7))
        row = int(np.clip(np.floor(y / 0.2) - 2, 0, 4))
        assert grid.node_of(np.array([x, y])) == (row, col)
    with pytest.raises(ValueError):
        grid.node_of(np.array([np.nan, 0.0]))
