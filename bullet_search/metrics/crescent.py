"""The crescent a moving sensing disk adds, counted over masks (the loss ledger's geometry).

Each step a robot's sensing disk D moves from the previous centre to the new one; the cells it
could gain are the crescent C = D(centre) \\ D(previous), split by ``crescent_counts`` into
(|C|, outside the world, own -- sensed before --, unsensed -- in the world and not sensed now --,
new). ``metrics/losses.py`` books those numbers into A(τ)'s buckets (docs/metrics.md). This is
the reference: exact for any centres (the bullet backend's are anywhere in a cell);
``cellcrescent.CellCrescents`` gives the same five numbers faster for cell-centred sensing.
"""

from __future__ import annotations

import math

import numpy as np

from bullet_search.metrics.cellcrescent import crescent_window, disk_window
from bullet_search.metrics.coverage import RobotSensed
from bullet_search.world.footprint import Footprint


def cell_centred(centre: tuple[float, float] | None) -> bool:
    """Whether a sensing centre (x, y in cells) is a cell centre (None: no centre, true)."""
    if centre is None:
        return True
    return abs(centre[0] % 1.0 - 0.5) < 1e-9 and abs(centre[1] % 1.0 - 0.5) < 1e-9


def sensing_centre_cells(x_m: float, y_m: float, cell_m: float, snap: bool) -> tuple[float, float]:
    """The sensing centre in cell units: its cell centre when ``snap`` (grid), else exact."""
    cx, cy = x_m / cell_m, y_m / cell_m
    if snap:
        return (math.floor(cx) + 0.5, math.floor(cy) + 0.5)
    return (cx, cy)


def crescent_counts(
    centre: tuple[float, float],
    previous: tuple[float, float] | None,
    r_cells: float,
    grid_shape: tuple[int, int],
    sensed_before: np.ndarray | RobotSensed,
    footprint: Footprint,
    cache: dict[tuple, tuple[np.ndarray, int]] | None = None,
) -> tuple[int, int, int, int, int]:
    """(|C|, outside, own, unsensed, new) of the crescent C = D(centre) \\ D(previous).

    ``sensed_before`` is the robot's own (rows, cols) set of cells sensed before this step (a
    bool array, or the tracker's bits of that robot: only a window of it is read);
    ``unsensed`` counts crescent cells in the world neither sensed before nor now, ``new`` the
    crescent cells sensed now for the first time. ``previous`` None: C is the whole disk.
    ``cache`` (optional) keeps crescent masks and their sizes by the centres' offsets in their
    window: on the grid the centres are cell centres, so a run needs only a handful of them.
    """
    row0, row1, col0, col1 = crescent_window(centre, previous, r_cells)
    shape = (row1 - row0, col1 - col0)
    key = (
        round(centre[0] - col0, 9),
        round(centre[1] - row0, 9),
        None if previous is None else (round(previous[0] - col0, 9), round(previous[1] - row0, 9)),
        shape,
    )
    cached = None if cache is None else cache.get(key)
    if cached is None:
        crescent = disk_window(centre, r_cells, row0, col0, shape)
        if previous is not None:
            crescent &= ~disk_window(previous, r_cells, row0, col0, shape)
        cached = (crescent, int(np.count_nonzero(crescent)))
        if cache is not None:
            cache[key] = cached
    crescent, total = cached
    return _split(crescent, total, (row0, row1, col0, col1), grid_shape, sensed_before, footprint)


def crescent_counts_many(
    centres: list[tuple[float, float]],
    previous: list[tuple[float, float] | None],
    r_cells: float,
    grid_shape: tuple[int, int],
    sensed_before: list[np.ndarray | RobotSensed],
    footprints: list[Footprint],
) -> list[tuple[int, int, int, int, int]]:
    """``crescent_counts`` of several robots (no cache), the disks of all of them in one pass.

    Each robot's window is padded to the largest one; the padding lies outside both of its
    disks (the window has a one-cell margin round them), so it adds no crescent cell, and
    every cell's distance is computed as ``disk_window`` computes it: the same counts, with
    one set of numpy calls for the N disks instead of N (the per-step cost of the bullet
    backend's exact sensing centres, which the mask cache cannot serve).
    """
    if not centres:
        return []
    windows = [crescent_window(c, p, r_cells) for c, p in zip(centres, previous, strict=True)]
    bounds = np.array(windows, dtype=np.int64)  # (K, 4): row0, row1, col0, col1
    h = int((bounds[:, 1] - bounds[:, 0]).max())
    w = int((bounds[:, 3] - bounds[:, 2]).max())
    limit = r_cells**2 + 1e-9
    base_r = bounds[:, 0, None] + np.arange(h) + 0.5
    base_c = bounds[:, 2, None] + np.arange(w) + 0.5
    c = np.asarray(centres, dtype=float).reshape(-1, 2)

    def disks(xy: np.ndarray, rows0: np.ndarray, cols0: np.ndarray) -> np.ndarray:
        rows = rows0 - xy[:, 1, None]
        cols = cols0 - xy[:, 0, None]
        out: np.ndarray = (rows[:, :, None] ** 2 + cols[:, None, :] ** 2) <= limit
        return out

    crescent = disks(c, base_r, base_c)
    has_prev = np.array([p is not None for p in previous])
    if has_prev.all():
        crescent &= ~disks(np.asarray(previous, dtype=float), base_r, base_c)
    elif has_prev.any():
        p = np.array([q for q in previous if q is not None], dtype=float)
        crescent[has_prev] &= ~disks(p, base_r[has_prev], base_c[has_prev])
    totals = np.count_nonzero(crescent, axis=(1, 2)).tolist()
    out = []
    for k, (row0, row1, col0, col1) in enumerate(windows):
        mask = crescent[k, : row1 - row0, : col1 - col0]
        out.append(
            _split(
                mask,
                int(totals[k]),
                (row0, row1, col0, col1),
                grid_shape,
                sensed_before[k],
                footprints[k],
            )
        )
    return out


def _split(
    crescent: np.ndarray,
    total: int,
    window: tuple[int, int, int, int],
    grid_shape: tuple[int, int],
    sensed_before: np.ndarray | RobotSensed,
    footprint: Footprint,
) -> tuple[int, int, int, int, int]:
    """(|C|, outside, own, unsensed, new) of a crescent mask on its window (row0, row1, ...)."""
    row0, row1, col0, col1 = window
    rows, cols = grid_shape
    r_lo, r_hi = max(row0, 0), min(row1, rows)
    c_lo, c_hi = max(col0, 0), min(col1, cols)
    if r_lo >= r_hi or c_lo >= c_hi:
        return total, total, 0, 0, 0
    inside = crescent[r_lo - row0 : r_hi - row0, c_lo - col0 : c_hi - col0]
    n_inside = total if inside.shape == crescent.shape else int(np.count_nonzero(inside))
    # own: sensed before; the rest of the crescent in the world (inside and not mine) is new
    # where the footprint sensed it now, else unsensed
    mine = sensed_before[r_lo:r_hi, c_lo:c_hi] & inside
    own = int(np.count_nonzero(mine))
    new = 0
    fp_r0, fp_c0 = footprint.row0, footprint.col0
    fp_h, fp_w = footprint.free.shape
    fr0, fc0 = max(fp_r0, r_lo), max(fp_c0, c_lo)
    fr1, fc1 = min(fp_r0 + fp_h, r_hi), min(fp_c0 + fp_w, c_hi)
    if fr0 < fr1 and fc0 < fc1 and own < n_inside:
        now = footprint.sensed[fr0 - fp_r0 : fr1 - fp_r0, fc0 - fp_c0 : fc1 - fp_c0]
        win = (slice(fr0 - r_lo, fr1 - r_lo), slice(fc0 - c_lo, fc1 - c_lo))
        not_mine = inside[win] > mine[win]  # inside & ~mine (mine lies inside)
        new = int(np.count_nonzero(now & not_mine))
    unsensed = n_inside - own - new
    return total, total - n_inside, own, unsensed, new
