"""Distance Bug with soft obstacles: avoided unless the robot would otherwise be trapped.

SOS's travel (paper section III-A, eq. 5): the explored cells and the other robots' regions,
B = C U Z, are *soft* obstacles -- a path avoids them when it can and crosses them "only if it
would otherwise be trapped". ``soft_aware_path`` runs ``distance_bug.distance_bug_path`` first
with hard and soft cells blocking (less the soft components the robot stands in or its goal
lies in: ``release_components``), then with hard cells only, and says whether that second
path crossed a soft cell.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any

import cv2
import numpy as np

from bullet_search.navigation.cell_walks import polyline_blocked_m, xy_to_cells
from bullet_search.navigation.distance_bug import BugResult, distance_bug_path


def release_components(
    soft: np.ndarray, points_m: Sequence[np.ndarray], cell_m: float
) -> np.ndarray:
    """Soft mask without the 8-connected soft components that contain any of the points.

    Each point's component is cleared by ``cv2.floodFill`` (8-connected, filling the seed's
    value 1 with 0) on a uint8 copy of the mask: only the released components are visited.
    Measured several times faster than labelling the whole map with
    ``cv2.connectedComponents`` and keeping the other labels (the same cells;
    benchmarks/results-timings.md).
    """
    out = np.array(soft, dtype=bool, order="C")  # a copy, also when ``soft`` is bool already
    cells = out.view(np.uint8)
    n_rows, n_cols = out.shape
    for p in points_m:
        rows, cols = xy_to_cells(np.asarray(p, dtype=float).reshape(1, 2), cell_m)
        r, c = int(rows[0]), int(cols[0])
        if 0 <= r < n_rows and 0 <= c < n_cols and cells[r, c]:
            cv2.floodFill(cells, None, (c, r), 0, flags=8)
    return out


def soft_aware_path(
    start_xy_m: Sequence[float] | np.ndarray,
    goal_xy_m: Sequence[float] | np.ndarray,
    hard_blocked: np.ndarray,
    soft_blocked: np.ndarray,
    cell_m: float,
    max_steps: int = 50_000,
    **kwargs: Any,
) -> BugResult:
    """Distance Bug that avoids soft obstacles unless trapped (paper section III-A).

    First attempt: hard and soft obstacles both block -- except the soft components that
    contain the start or the goal, which the robot must be able to leave or enter (a robot
    stands in its own explored area). If that does not reach the goal, retry with hard
    obstacles only; the result then says ``crossed_soft=True`` when its path goes through a
    soft cell. Extra keyword arguments go to ``distance_bug_path``.
    """
    hard = np.asarray(hard_blocked, dtype=bool)
    soft = np.asarray(soft_blocked, dtype=bool)
    if hard.shape != soft.shape:
        raise ValueError(f"hard mask shape {hard.shape} differs from soft mask {soft.shape}")
    start = np.asarray(start_xy_m, dtype=float).reshape(2)
    goal = np.asarray(goal_xy_m, dtype=float).reshape(2)
    soft_here = release_components(soft, [start, goal], cell_m)
    first = distance_bug_path(start, goal, hard | soft_here, cell_m, max_steps, **kwargs)
    if first.reached:
        return first
    second = distance_bug_path(start, goal, hard, cell_m, max_steps, **kwargs)
    return replace(second, crossed_soft=polyline_blocked_m(second.path_m, soft_here, cell_m))
