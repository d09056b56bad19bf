"""Seeds over a finished region (paper section III-B): what is left, and whether to cover it.

"To determine the unexplored area, a robot generates seeds over its exploration region, sampled
from a uniform distribution. The seeds indicate the size and location of the unexplored area."
``sample_seeds`` draws them from the run's generator, ``unexplored_estimate`` keeps the
unexplored, accessible ones, ``worth_covering`` decides between them and a fresh region "based
on the remaining search time".
"""

from __future__ import annotations

import cv2
import numpy as np

from bullet_search.navigation.cell_walks import FREE, OCCUPIED, UNKNOWN, xy_to_cell, xy_to_cells
from bullet_search.strategies.sos.region import Region


def sample_seeds(region: Region, n: int, rng: np.random.Generator) -> np.ndarray:
    """(n, 2) points uniform over the region (section III-B: seeds estimate what is unexplored)."""
    if n < 0:
        raise ValueError(f"seed count must be >= 0, got {n!r}")
    lo = np.array([region.x_m, region.y_m])
    hi = np.array([region.x2_m, region.y2_m])
    return rng.uniform(lo, hi, size=(n, 2))


def unexplored_estimate(
    region: Region,
    known_map: np.ndarray,
    seeds: np.ndarray,
    cell_m: float,
    from_xy_m: np.ndarray | tuple[float, float] | None = None,
) -> tuple[float, np.ndarray]:
    """(fraction_unexplored, points_unexplored_accessible) from seeds over the region.

    A seed counts when it lies inside the grid, in the region, on an UNKNOWN cell, and is
    accessible: its 8-connected component of non-OCCUPIED cells is the robot's (when
    ``from_xy_m`` is given and on a free cell) or, without a position, contains at least one
    FREE cell -- so unknown pockets sealed by known obstacles (e.g. a box's unseen interior)
    do not count. The fraction is over all seeds, so it estimates the share of the region's
    area still unexplored and accessible.
    """
    seeds = np.asarray(seeds, dtype=float).reshape(-1, 2)
    if len(seeds) == 0:
        return 0.0, np.zeros((0, 2))
    rows, cols = xy_to_cells(seeds, cell_m)
    grid_rows, grid_cols = known_map.shape
    inside = (rows >= 0) & (rows < grid_rows) & (cols >= 0) & (cols < grid_cols)
    x1, y1, x2, y2 = region.bounds_m
    in_region = (
        (seeds[:, 0] >= x1) & (seeds[:, 0] <= x2) & (seeds[:, 1] >= y1) & (seeds[:, 1] <= y2)
    )
    cand = inside & in_region
    cand[cand] = known_map[rows[cand], cols[cand]] == UNKNOWN
    if cand.any():
        passable = (known_map != OCCUPIED).astype(np.uint8)
        _, labels = cv2.connectedComponents(passable, connectivity=8)
        seed_labels = labels[rows[cand], cols[cand]]
        good: np.ndarray
        if from_xy_m is not None:
            prow, pcol = xy_to_cell(from_xy_m, cell_m)
            if 0 <= prow < grid_rows and 0 <= pcol < grid_cols and passable[prow, pcol]:
                good = seed_labels == labels[prow, pcol]
            else:
                good = seed_labels > 0
        else:
            free_labels = np.unique(labels[known_map == FREE])
            good = np.isin(seed_labels, free_labels[free_labels > 0])
        cand[cand] = good
    return float(cand.sum()) / len(seeds), seeds[cand]


def worth_covering(
    fraction_unexplored: float,
    area_m2: float,
    time_left_steps: float,
    *,
    lane_width_m: float,
    step_m: float,
    min_fraction: float = 0.1,
    fresh_overhead_steps: float = 0.0,
) -> bool:
    """Whether to cover a region's remaining unexplored, accessible part (section III-B).

    Rule, with U = fraction * area the unexplored accessible area: nothing left -> False. If
    the time left cannot pay for reaching a fresh region (``time_left_steps <=
    fresh_overhead_steps``: travel plus margin) -> True, the remnants are the only new cells
    within reach. Otherwise cover the remnants when they are significant compared with what a
    fresh region would give: U >= ``min_fraction`` * min(area, lane_width * step * time left)
    -- the second term is what the robot can still sweep (eq. 7), so near the end of the
    search even small remnants are worth it, and early on only sizeable ones are.
    """
    if fraction_unexplored <= 0.0 or time_left_steps <= 0.0:
        return False
    if time_left_steps <= fresh_overhead_steps:
        return True
    unexplored_m2 = fraction_unexplored * area_m2
    sweepable_m2 = lane_width_m * step_m * time_left_steps
    return unexplored_m2 >= min_fraction * min(area_m2, sweepable_m2)
