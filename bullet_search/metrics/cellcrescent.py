"""The loss ledger's crescent counts for cell-centred sensing (the grid), on flat cell indices.

``crescent.crescent_counts`` builds the crescent C = D(centre) \\ D(previous) as a mask over a
window and intersects it with windows of the robot's sensed set and footprint: a dozen numpy
calls over ~1 900 cells per robot and step, most of a grid run's update phase (docs/metrics.md).
When both centres are cell centres the crescent is the same set of cell *offsets* from the
centre cell for every step with the same move (integers and halves are exact in floating point,
so ``disk_window``'s distances do not depend on where the disks are). ``CellCrescents`` keeps
those offsets per move (a run has a handful of moves: up to 9 for γ = 1), and counts C's cells
with a few gathers of the ~2 r γ crescent cells: the same five numbers as ``crescent_counts``.
"""

from __future__ import annotations

import math

import numpy as np

from bullet_search.world.footprint import Footprint


def disk_window(
    centre: tuple[float, float], r_cells: float, row0: int, col0: int, shape: tuple[int, int]
) -> np.ndarray:
    """Bool window: cells (row0.., col0..) whose centre is within ``r_cells`` of ``centre``."""
    rows = row0 + np.arange(shape[0]) + 0.5 - centre[1]
    cols = col0 + np.arange(shape[1]) + 0.5 - centre[0]
    return (rows[:, None] ** 2 + cols[None, :] ** 2) <= r_cells**2 + 1e-9


def crescent_window(
    centre: tuple[float, float], previous: tuple[float, float] | None, r_cells: float
) -> tuple[int, int, int, int]:
    """(row0, row1, col0, col1): the window of both disks with a one-cell margin."""
    xs = [centre[0]] + ([] if previous is None else [previous[0]])
    ys = [centre[1]] + ([] if previous is None else [previous[1]])
    row0 = int(math.floor(min(ys) - r_cells)) - 1
    col0 = int(math.floor(min(xs) - r_cells)) - 1
    row1 = int(math.ceil(max(ys) + r_cells)) + 1
    col1 = int(math.ceil(max(xs) + r_cells)) + 1
    return row0, row1, col0, col1


class _Offsets:
    """One move's crescent: cell offsets (rows, cols, flat) from the centre cell."""

    def __init__(self, rows: np.ndarray, cols: np.ndarray, grid_cols: int) -> None:
        self.rows = rows
        self.cols = cols
        self.flat = rows * grid_cols + cols
        self.total = int(rows.size)
        self.bounds = (
            (int(rows.min()), int(rows.max()), int(cols.min()), int(cols.max()))
            if rows.size
            else (0, 0, 0, 0)
        )


class CellCrescents:
    """Crescent counts of cell-centred disks of radius ``r_cells`` on a ``grid_shape`` grid."""

    def __init__(self, r_cells: float, grid_shape: tuple[int, int]) -> None:
        self.r = float(r_cells)
        self.grid_shape = grid_shape
        self._moves: dict[tuple[int, int] | None, _Offsets] = {}

    def _offsets(self, move: tuple[int, int] | None) -> _Offsets:
        """The crescent of a move (previous cell minus centre cell; None: the whole disk),
        as ``crescent.crescent_counts`` draws it around the centre cell (0, 0)."""
        centre = (0.5, 0.5)
        previous = None if move is None else (0.5 + move[1], 0.5 + move[0])
        row0, row1, col0, col1 = crescent_window(centre, previous, self.r)
        shape = (row1 - row0, col1 - col0)
        mask = disk_window(centre, self.r, row0, col0, shape)
        if previous is not None:
            mask &= ~disk_window(previous, self.r, row0, col0, shape)
        rr, cc = np.nonzero(mask)
        return _Offsets(rr.astype(np.int64) + row0, cc.astype(np.int64) + col0, self.grid_shape[1])

    def counts(
        self,
        centre: tuple[float, float],
        previous: tuple[float, float] | None,
        sensed_before: np.ndarray,
        footprint: Footprint,
    ) -> tuple[int, int, int, int, int]:
        """(|C|, outside, own, unsensed, new), as ``crescent.crescent_counts``; ``centre`` and
        ``previous`` are cell centres (x, y), ``sensed_before`` the robot's own contiguous
        (rows, cols) bool plane."""
        crow, ccol = math.floor(centre[1]), math.floor(centre[0])
        move = (
            None
            if previous is None
            else (math.floor(previous[1]) - crow, math.floor(previous[0]) - ccol)
        )
        off = self._moves.get(move)
        if off is None:
            off = self._moves[move] = self._offsets(move)
        total = off.total
        if not total:
            return 0, 0, 0, 0, 0
        rows_n, cols_n = self.grid_shape
        lo_r, hi_r, lo_c, hi_c = off.bounds
        if crow + lo_r >= 0 and crow + hi_r < rows_n and ccol + lo_c >= 0 and ccol + hi_c < cols_n:
            rows = off.rows + crow
            cols = off.cols + ccol
            flat = off.flat + (crow * cols_n + ccol)
            n_inside = total
        else:
            rows = off.rows + crow
            cols = off.cols + ccol
            keep = (rows >= 0) & (rows < rows_n) & (cols >= 0) & (cols < cols_n)
            rows, cols = rows[keep], cols[keep]
            flat = rows * cols_n + cols
            n_inside = int(rows.size)
            if not n_inside:
                return total, total, 0, 0, 0
        before = sensed_before.reshape(-1)[flat]
        own = int(np.count_nonzero(before))
        new = 0
        if own < n_inside:
            fr0, fc0 = footprint.row0, footprint.col0
            sensed = footprint.sensed
            h, w = sensed.shape
            lr, lc = rows - fr0, cols - fc0
            if not (
                crow + lo_r >= fr0
                and crow + hi_r < fr0 + h
                and ccol + lo_c >= fc0
                and ccol + hi_c < fc0 + w
            ):  # part of the crescent lies beyond the footprint's window
                keep = (lr >= 0) & (lr < h) & (lc >= 0) & (lc < w)
                lr, lc, before = lr[keep], lc[keep], before[keep]
            new = int(np.count_nonzero(sensed[lr, lc] > before))  # sensed now, not before
        return total, total - n_inside, own, n_inside - own - new, new
