"""The paper's worst-case path bounds of the Bug family (section III-B, eq. 2-4).

delta is the straight-line distance from start to goal, p_j obstacle j's perimeter and n_j the
number of times its boundary crosses the start-goal segment (``line_crossings``). The planner
itself is ``distance_bug.distance_bug_path``; ``tests/navigation/test_distance_bug.py``
measures its paths against these bounds (and shows eq. 4 is not a worst case: the long way
round exceeds it).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import shapely.geometry


def _delta(start: Sequence[float], goal: Sequence[float]) -> float:
    return float(math.hypot(goal[0] - start[0], goal[1] - start[1]))


def bug1_bound_m(
    start_xy_m: Sequence[float], goal_xy_m: Sequence[float], obstacle_perimeters_m: Sequence[float]
) -> float:
    """Bug 1 worst case, eq. 2: delta + 3/2 sum p_j."""
    return _delta(start_xy_m, goal_xy_m) + 1.5 * float(sum(obstacle_perimeters_m))


def bug2_bound_m(
    start_xy_m: Sequence[float],
    goal_xy_m: Sequence[float],
    obstacle_perimeters_m: Sequence[float],
    crossings: Sequence[int],
) -> float:
    """Bug 2 worst case, eq. 3: delta + 1/2 sum n_j p_j."""
    return _delta(start_xy_m, goal_xy_m) + 0.5 * _weighted(obstacle_perimeters_m, crossings)


def distance_bug_bound_m(
    start_xy_m: Sequence[float],
    goal_xy_m: Sequence[float],
    obstacle_perimeters_m: Sequence[float],
    crossings: Sequence[int],
) -> float:
    """The paper's Distance Bug bound, eq. 4: delta + 1/3 sum n_j p_j.

    n_j: times obstacle j's boundary crosses the start-goal segment (``line_crossings``).
    """
    return _delta(start_xy_m, goal_xy_m) + _weighted(obstacle_perimeters_m, crossings) / 3.0


def _weighted(perimeters: Sequence[float], crossings: Sequence[int]) -> float:
    if len(perimeters) != len(crossings):
        raise ValueError(f"{len(perimeters)} perimeters but {len(crossings)} crossing counts")
    return float(sum(n * p for n, p in zip(crossings, perimeters, strict=True)))


def line_crossings(
    start_xy_m: Sequence[float], goal_xy_m: Sequence[float], obstacle: shapely.geometry.Polygon
) -> int:
    """Number of points where the start-goal segment crosses the obstacle's boundary."""
    seg = shapely.geometry.LineString([tuple(start_xy_m), tuple(goal_xy_m)])
    inter = seg.intersection(obstacle.exterior)
    if inter.is_empty:
        return 0
    if inter.geom_type == "Point":
        return 1
    return len(getattr(inter, "geoms", [inter]))
