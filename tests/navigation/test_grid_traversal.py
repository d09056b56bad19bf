"""The fast cell walk and segment check against a plain reference implementation.

The reference is the straightforward formulation (all grid-line crossings concatenated,
sorted, clipped; the midpoint of each piece names its cell); the fast versions in
``navigation/cell_walks.py`` must return exactly the same cells, entry distances and verdicts.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from bullet_search.navigation.cell_walks import (
    first_blocked_t,
    inflate,
    polyline_blocked_m,
    segment_blocked_m,
    traverse_cells,
)


def reference_traverse(p: np.ndarray, q: np.ndarray):
    p = np.asarray(p, dtype=float)
    q = np.asarray(q, dtype=float)
    d = q - p
    length = float(math.hypot(d[0], d[1]))
    if length <= 1e-12:
        return np.array([math.floor(p[1])]), np.array([math.floor(p[0])]), np.zeros(1), 0.0
    u = d / length
    ts = [np.array([0.0, length])]
    for axis in (0, 1):
        if abs(u[axis]) > 1e-12:
            lo, hi = sorted((p[axis], q[axis]))
            ts.append((np.arange(math.floor(lo) + 1, math.ceil(hi)) - p[axis]) / u[axis])
    t = np.sort(np.clip(np.concatenate(ts), 0.0, length))
    t0, t1 = t[:-1], t[1:]
    keep = t1 - t0 > 1e-9
    t0, t1 = t0[keep], t1[keep]
    mid = p + ((t0 + t1) / 2.0)[:, None] * u
    return np.floor(mid[:, 1]).astype(np.int64), np.floor(mid[:, 0]).astype(np.int64), t0, length


def reference_blocked(a_m, b_m, blocked: np.ndarray, cell_m: float) -> bool:
    rows, cols, _, _ = reference_traverse(np.asarray(a_m) / cell_m, np.asarray(b_m) / cell_m)
    inside = (rows >= 0) & (rows < blocked.shape[0]) & (cols >= 0) & (cols < blocked.shape[1])
    return bool(blocked[rows[inside], cols[inside]].any())


def random_segments(rng: np.random.Generator, n: int, span: float) -> list[tuple]:
    """Mixed segments: generic, on integer lines, axis-parallel, diagonal, tiny, in one cell."""
    out = []
    for i in range(n):
        p = rng.uniform(-2.0, span, 2)
        kind = i % 6
        if kind == 0:
            q = rng.uniform(-2.0, span, 2)
        elif kind == 1:  # endpoints on grid lines and corners
            p = np.round(p)
            q = np.round(rng.uniform(-2.0, span, 2))
        elif kind == 2:  # axis-parallel
            q = p.copy()
            q[i % 2] += rng.uniform(-span / 2, span / 2)
        elif kind == 3:  # exact diagonal through corners
            k = rng.integers(-8, 9)
            p = np.round(p)
            q = p + np.array([k, k * rng.choice([-1, 1])], dtype=float)
        elif kind == 4:  # tiny
            q = p + rng.normal(0.0, 1e-6, 2)
        else:  # inside one cell
            p = np.floor(p) + rng.uniform(0.1, 0.9, 2)
            q = np.floor(p) + rng.uniform(0.1, 0.9, 2)
        out.append((p, q))
    return out


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_traverse_cells_equals_reference(seed: int) -> None:
    rng = np.random.default_rng(seed)
    for p, q in random_segments(rng, 600, 40.0):
        got = traverse_cells(p, q)
        want = reference_traverse(p, q)
        np.testing.assert_array_equal(got[0], want[0])
        np.testing.assert_array_equal(got[1], want[1])
        np.testing.assert_array_equal(got[2], want[2])
        assert got[3] == want[3]


def test_traverse_cells_accepts_tuples() -> None:
    rows, cols, t_enter, length = traverse_cells((0.5, 0.5), (2.5, 0.5))
    assert rows.tolist() == [0, 0, 0]
    assert cols.tolist() == [0, 1, 2]
    assert t_enter.tolist() == [0.0, 0.5, 1.5]
    assert length == 2.0


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_segment_blocked_equals_reference(seed: int) -> None:
    rng = np.random.default_rng(seed)
    cell_m = 0.05
    blocked = np.zeros((60, 80), dtype=bool)
    for _ in range(12):  # a few boxes, some touching the border
        r, c = rng.integers(0, 60), rng.integers(0, 80)
        blocked[r : r + rng.integers(1, 8), c : c + rng.integers(1, 8)] = True
    verdicts = []
    for p, q in random_segments(rng, 900, 80.0):
        a_m, b_m = p * cell_m, q * cell_m
        got = segment_blocked_m(a_m, b_m, blocked, cell_m)
        assert got == reference_blocked(a_m, b_m, blocked, cell_m), (a_m, b_m)
        verdicts.append(got)
    assert 0.1 < np.mean(verdicts) < 0.9  # both verdicts exercised


@pytest.mark.parametrize("seed", [0, 1])
@pytest.mark.parametrize("density", [0.002, 0.05])
def test_first_blocked_t_equals_reference(seed: int, density: float) -> None:
    """Entry distance of the first blocked cell (cells outside blocked or not), exactly; with
    ``stop_t``, inf only when no blocked cell is entered before it."""
    rng = np.random.default_rng(seed)
    blocked = rng.random((60, 80)) < density
    hits = stops = 0
    for i, (p, q) in enumerate(random_segments(rng, 1200, 80.0)):
        outside_blocked = i % 4 == 0
        rows, cols, t_enter, _ = reference_traverse(p, q)
        inside = (rows >= 0) & (rows < 60) & (cols >= 0) & (cols < 80)
        hit = np.full(len(rows), outside_blocked)
        hit[inside] = blocked[rows[inside], cols[inside]]
        idx = np.flatnonzero(hit)
        want = None if idx.size == 0 else float(t_enter[idx[0]])
        args = (float(p[0]), float(p[1]), float(q[0]), float(q[1]), blocked, outside_blocked)
        assert first_blocked_t(*args) == want, (p, q, outside_blocked)
        stop_t = float(rng.uniform(0.0, 40.0))
        got = first_blocked_t(*args, stop_t)
        if got == math.inf:
            stops += 1
            assert want is None or want >= stop_t
        else:
            assert got == want
        hits += want is not None
    assert 100 < hits < 1100 and stops > 50  # hits, clear lines and early stops all exercised


@pytest.mark.parametrize("max_pieces", [1, 3, 16])
def test_first_blocked_t_reading_the_rest_from_arrays_keeps_the_contract(max_pieces: int) -> None:
    """With ``max_pieces`` the walk hands over to ``traverse_cells``: without ``stop_t`` the
    same entry distance; with it the same distance before ``stop_t``, else inf or None."""
    rng = np.random.default_rng(7)
    blocked = rng.random((60, 80)) < 0.01
    handed_over = 0
    for i, (p, q) in enumerate(random_segments(rng, 1200, 80.0)):
        outside_blocked = i % 3 == 0
        args = (float(p[0]), float(p[1]), float(q[0]), float(q[1]), blocked, outside_blocked)
        want = first_blocked_t(*args)
        assert first_blocked_t(*args, math.inf, max_pieces) == want, (p, q)
        stop_t = float(rng.uniform(0.0, 40.0))
        got = first_blocked_t(*args, stop_t, max_pieces)
        if want is not None and want < stop_t:
            assert got == want
        else:
            assert got in (None, math.inf) and (got is None) <= (want is None)
        handed_over += abs(q[0] - p[0]) + abs(q[1] - p[1]) > 2 * max_pieces
    assert handed_over > 100  # long segments that the arrays finished were exercised


def test_segment_blocked_skips_clear_box_and_sees_a_single_cell() -> None:
    blocked = np.zeros((10, 10), dtype=bool)
    blocked[5, 5] = True
    assert not segment_blocked_m((0.1, 0.1), (0.4, 0.2), blocked, 0.1)  # box holds no block
    assert segment_blocked_m((0.05, 0.55), (0.95, 0.55), blocked, 0.1)  # crosses cell (5, 5)
    # the diagonal through the corners passes (5, 5) itself
    assert segment_blocked_m((0.0, 0.0), (1.0, 1.0), blocked, 0.1)
    # entirely outside the grid: nothing to hit
    assert not segment_blocked_m((-1.0, -1.0), (-0.5, -0.2), blocked, 0.1)


def test_polyline_blocked_equals_reference_legs() -> None:
    rng = np.random.default_rng(5)
    cell_m = 0.05
    blocked = np.zeros((60, 80), dtype=bool)
    blocked[20:26, 30:33] = True
    blocked[45:47, 5:60] = True
    verdicts = []
    for _ in range(400):
        k = int(rng.integers(0, 6))
        pts = rng.uniform(-0.2, 4.2, (k, 2)) * np.array([1.0, 0.75])
        want = any(
            reference_blocked(a, b, blocked, cell_m) for a, b in zip(pts[:-1], pts[1:], strict=True)
        )
        assert polyline_blocked_m(pts, blocked, cell_m) == want
        verdicts.append(want)
    assert 0.1 < np.mean(verdicts) < 0.9
    assert not polyline_blocked_m(np.zeros((0, 2)), blocked, cell_m)


@pytest.mark.parametrize("radius", [0, 1, 3, 6])
def test_inflate_equals_a_disk_dilation_by_distance(radius: int) -> None:
    """A cell is set when some set cell lies within ``radius`` (Euclidean, in cells)."""
    rng = np.random.default_rng(radius)
    mask = rng.random((40, 50)) < 0.01
    mask[0, 0] = mask[39, 49] = True  # corners: the border is not set by itself
    got = inflate(mask, radius)
    assert got.dtype == bool and got.shape == mask.shape
    rr, cc = np.nonzero(mask)
    yy, xx = np.mgrid[0:40, 0:50]
    d2 = (yy[..., None] - rr) ** 2 + (xx[..., None] - cc) ** 2
    np.testing.assert_array_equal(got, (d2 <= radius * radius).any(axis=-1))
    assert got is not mask and not np.shares_memory(got, mask)
