"""The bad-cell window beyond the grid's edge: the slicing fast path against its definition."""

import numpy as np
import pytest

from bullet_search.strategies.sos.candidates import BadCells, extended_window


def _by_definition(bad, known, row0, col0, rows, cols) -> np.ndarray:
    """Each window cell: its grid cell inside; outside, bad iff ``known`` at the nearest edge."""
    out = np.zeros((rows, cols), dtype=bool)
    for i in range(rows):
        for j in range(cols):
            r, c = row0 + i, col0 + j
            rc, cc = min(max(r, 0), bad.shape[0] - 1), min(max(c, 0), bad.shape[1] - 1)
            if (r, c) == (rc, cc):
                out[i, j] = bad[r, c]
            elif known is not None:
                out[i, j] = known[rc, cc]
    return out


@pytest.mark.parametrize("seed", range(30))
def test_the_window_is_its_definition_inside_across_and_beyond_the_edges(seed: int) -> None:
    rng = np.random.default_rng(seed)
    grid_rows, grid_cols = (int(v) for v in rng.integers(1, 15, 2))
    bad = rng.random((grid_rows, grid_cols)) < 0.3
    known = None if seed % 4 == 0 else rng.random((grid_rows, grid_cols)) < 0.5
    row0, col0 = (int(v) for v in rng.integers(-20, 20, 2))
    rows, cols = (int(v) for v in rng.integers(1, 25, 2))
    got = extended_window(bad, known, row0, col0, rows, cols)
    assert np.array_equal(got, _by_definition(bad, known, row0, col0, rows, cols))


def test_bad_cells_counts_a_rectangle_reaching_beyond_a_known_edge() -> None:
    bad = np.zeros((4, 5), dtype=bool)
    bad[1, 2] = True
    known = np.zeros((4, 5), dtype=bool)
    known[:, 0] = True  # the west edge was sensed: beyond it is bad
    cells = BadCells(bad, known)
    # rows 0-3, cols -2..2: the bad cell (1, 2), plus 4 rows x 2 columns beyond the west edge
    count = cells.counts(np.array([0]), np.array([4]), np.array([-2]), np.array([3]))
    assert count.tolist() == [1 + 8]


def test_fractions_scored_in_chunks_are_the_fractions_scored_at_once(monkeypatch) -> None:
    from bullet_search.strategies.sos import candidates

    rng = np.random.default_rng(5)
    bad = rng.random((40, 50)) < 0.2
    cells = BadCells(bad, rng.random((40, 50)) < 0.5)
    xy = rng.uniform(-1.0, 6.0, (1000, 2))
    boxes = np.concatenate([xy, xy + rng.uniform(0.05, 2.0, (1000, 2))], axis=1)
    whole = cells.fractions(boxes, 0.1)
    monkeypatch.setattr(candidates, "FRACTION_CHUNK", 7)
    chunked = cells.fractions(boxes, 0.1)
    assert np.array_equal(whole, chunked)
    assert 0.0 < whole.mean() < 1.0
