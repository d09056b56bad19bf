"""The flat-index crescent counts equal the window ones (metrics/cellcrescent.py)."""

from __future__ import annotations

import numpy as np

from bullet_search.backends.grid import disk_mask
from bullet_search.metrics.cellcrescent import CellCrescents
from bullet_search.metrics.coverage import CoverageTracker, SensedBits
from bullet_search.metrics.crescent import crescent_counts
from bullet_search.world.footprint import Footprint


def test_cell_crescents_equal_crescent_counts_on_and_off_the_edges():
    """Random cell-centred moves of 0-2 cells (and first steps), centres inside and outside
    the grid, footprints clipped to the grid and shifted off their centre: the same five
    counts as the window computation, for several radii."""
    rng = np.random.default_rng(11)
    shape = (30, 50)
    for r in (1.0, 2.5, 5.0, 7.3):
        cells = CellCrescents(r, shape)
        rad = int(np.floor(r))
        disk = disk_mask(r)
        for trial in range(300):
            before = rng.random(shape) < rng.uniform(0.0, 1.0)
            row, col = int(rng.integers(-4, shape[0] + 4)), int(rng.integers(-4, shape[1] + 4))
            centre = (col + 0.5, row + 0.5)
            dr, dc = rng.integers(-2, 3, 2)
            previous = None if trial % 7 == 0 else (col + dc + 0.5, row + dr + 0.5)
            # the footprint: the disk around a cell near the centre, clipped to the grid
            fr, fc = row + int(rng.integers(-1, 2)), col + int(rng.integers(-1, 2))
            r0, r1 = max(fr - rad, 0), min(fr + rad + 1, shape[0])
            c0, c1 = max(fc - rad, 0), min(fc + rad + 1, shape[1])
            if r0 >= r1 or c0 >= c1:
                r0, r1, c0, c1 = 0, 1, 0, 1
                free = np.zeros((1, 1), bool)
            else:
                free = disk[r0 - (fr - rad) : r1 - (fr - rad), c0 - (fc - rad) : c1 - (fc - rad)]
                free = free & (rng.random(free.shape) < 0.8)
            occ = ~free & (rng.random(free.shape) < 0.3)
            for fp in (Footprint(r0, c0, free, occ), Footprint(r0, c0, free, occ, free | occ)):
                want = crescent_counts(centre, previous, r, shape, before, fp)
                assert cells.counts(centre, previous, before, fp) == want


def test_the_ledger_keeps_one_offset_set_per_move():
    cells = CellCrescents(5.0, (40, 40))
    before = np.zeros((40, 40), bool)
    fp = Footprint(15, 15, disk_mask(5.0), np.zeros((11, 11), bool))
    for previous in ((19.5, 20.5), (19.5, 20.5), (21.5, 20.5), None):
        total, outside, own, unsensed, new = cells.counts((20.5, 20.5), previous, before, fp)
        assert (outside, own, unsensed) == (0, 0, 0) and new == total
    assert sorted(map(str, cells._moves)) == ["(0, -1)", "(0, 1)", "None"]
    assert cells.counts((20.5, 20.5), None, before, fp)[0] == int(disk_mask(5.0).sum())


def test_tracker_flat_booking_equals_window_booking():
    """The tracker's new cells by flat index (dense) and by window (packed bits) agree."""
    rng = np.random.default_rng(2)
    shape = (25, 35)
    truth_free = rng.random(shape) < 0.8
    dense, packed = CoverageTracker(truth_free, 4), CoverageTracker(truth_free, 4)
    packed.sensed_bits = SensedBits(shape, 4, packed=True)
    packed._planes = []
    for _ in range(60):
        fps = []
        for _ in range(4):
            r0, c0 = int(rng.integers(0, 20)), int(rng.integers(0, 30))
            h, w = int(rng.integers(1, 6)), int(rng.integers(1, 6))
            free = rng.random((h, w)) < 0.6
            occ = ~free & (rng.random((h, w)) < 0.5)
            fps.append(Footprint(r0, c0, free, occ))
        assert list(dense.update(fps)) == list(packed.update(fps))
        assert (dense.last_split == packed.last_split).all()
    assert (dense.first_by == packed.first_by).all()
    assert (dense.sensed_any == packed.sensed_any).all()
    for name in ("coverage_cells", "explored_cells", "sensed_cells"):
        assert (getattr(dense, name) == getattr(packed, name)).all()
