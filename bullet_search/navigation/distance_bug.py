"""Distance Bug (DistBug, Kamon & Rivlin) on an occupancy grid -- the paper's section III-B.

The robot moves on the straight line to the goal. When the line is blocked it stops at the
hit point and follows the obstacle boundary (8-connected Moore tracing over free cells, no
corner cutting between diagonal obstacle cells), keeping the obstacle on one side. At every
boundary cell x it measures the free range F towards the goal (ray-marched on the grid, capped
at ``sensor_range_m`` when given) and leaves the boundary when

    d(x, goal) - F <= d_min - step     (d_min: least distance to the goal seen so far;
                                        step: one cell)

or when the goal is visible (F >= d(x, goal)). Each leave makes strict progress, so the path
is finite. Failure: the boundary tracer comes back to a state (cell, heading) it has been in
during the same boundary following -- it went all the way round without a leave point, so the
goal is unreachable -- or the tracer is enclosed, or ``max_steps`` runs out.

Following direction: ``side="left"`` keeps the obstacle on the robot's left, ``"right"`` on its
right; ``"auto"`` (default) traces both ways for ``lookahead_m`` (what a range sensor of about
that reach sees) and takes the side that leaves soonest, else the one ending nearer the goal.
A quick re-hit -- the same obstacle (8-connected blocked component) hit again within
``lookahead_m / 2`` of the point where the robot just left it -- keeps the previous side, so the
robot does not dither along a curved boundary.

Cells outside the grid count as free unless ``outside_blocked`` (robots do not know the
world's extent). A start inside a blocked cell (e.g. in an inflated clearance zone) first
moves along the line to the goal until it reaches a free cell.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import cv2
import numpy as np

from bullet_search import kernels
from bullet_search.navigation.bug_grid import (
    BugGrid,
    cell_centre,
    cell_of,
    goal_enclosed,
    path_length_m,
    simplify_path,
)

__all__ = ["BugResult", "Side", "distance_bug_path", "path_length_m"]

_EPS = 1e-9
_SAMPLE = 0.25  # ray-march step, in cells
_DIAGONAL = math.sqrt(2.0)  # a diagonal boundary move, cells
_NEAR_F = (0.35, 0.7, 1.0)  # sample distances (cells) of the quick F < 1 test
# (d_row, d_col) for headings k * 45 degrees counter-clockwise from +x
_DIRS = ((0, 1), (1, 1), (1, 0), (1, -1), (0, -1), (-1, -1), (-1, 0), (-1, 1))
# turn preference relative to the heading: obstacle on the left -> try left first
_ORDER = {
    "left": (2, 1, 0, -1, -2, -3, 4, 3),
    "right": (-2, -1, 0, 1, 2, 3, 4, -3),
}

Side = Literal["left", "right", "auto"]


@dataclass(frozen=True)
class BugResult:
    """A Distance Bug run: the path (metres), whether it reached the goal, and how."""

    path_m: np.ndarray
    reached: bool
    hits: int
    length_m: float
    crossed_soft: bool = False
    reason: str = ""


@dataclass
class _Trace:
    """Outcome of one boundary following."""

    points: list[tuple[float, float]]  # cell centres (x, y), cell units
    leave: np.ndarray | None
    reason: str
    d_min: float
    steps: int
    walked: float = 0.0  # path length of the points, cells (counted only under a budget)


class _DistanceBug:
    def __init__(
        self,
        grid: BugGrid,
        goal: np.ndarray,
        sensor_range: float,
        goal_tol: float,
        lookahead: int,
        side: Side,
    ) -> None:
        self.grid = grid
        self.goal = goal
        self._gx, self._gy = float(goal[0]), float(goal[1])
        self.sensor_range = sensor_range
        self.goal_tol = goal_tol
        self.lookahead = lookahead
        self.side = side
        self._labels: np.ndarray | None = None
        self._last: tuple[int, str, tuple[float, float]] | None = None
        self.max_len = math.inf  # cells: a path longer than this is given up (``max_length_m``)

    # boundary following ----------------------------------------------------------------
    def _next_heading(self, cell: tuple[int, int], heading: int, side: str) -> int | None:
        g = self.grid
        for rel in _ORDER[side]:
            k = (heading + rel) % 8
            dr, dc = _DIRS[k]
            if g.cell_blocked(cell[0] + dr, cell[1] + dc):
                continue
            if (
                dr
                and dc
                and (g.cell_blocked(cell[0] + dr, cell[1]) or g.cell_blocked(cell[0], cell[1] + dc))
            ):
                continue
            return k
        return None

    def _initial_heading(self, cell: tuple[int, int], side: str) -> int:
        """Heading that puts the blocked neighbour nearest the goal direction on ``side``."""
        c = cell_centre(cell)
        ang = math.atan2(self.goal[1] - c[1], self.goal[0] - c[0])
        kg = round(ang / (math.pi / 4)) % 8
        kb = kg
        for off in (0, 1, -1, 2, -2, 3, -3, 4):
            k = (kg + off) % 8
            dr, dc = _DIRS[k]
            if self.grid.cell_blocked(cell[0] + dr, cell[1] + dc):
                kb = k
                break
        return (kb - 2) % 8 if side == "left" else (kb + 2) % 8

    def _blocked_within_one_cell(self, x: float, y: float, d: float) -> bool:
        """Cheap filter: a sample within one cell towards the goal is blocked (so F < 1).

        The samples at ``_NEAR_F`` (0.35, 0.7, 1 cell) along the unit vector to the goal, on
        Python floats (the same operations as the array form ``x + near[:, None] * u``)."""
        ux = (self._gx - x) / d
        uy = (self._gy - y) / d
        blocked = self.grid.cell_blocked
        return any(blocked(math.floor(y + s * uy), math.floor(x + s * ux)) for s in _NEAR_F)

    def _trace(
        self, cell: tuple[int, int], side: str, d_min: float, limit: int, budget: float = math.inf
    ) -> _Trace:
        """One boundary following; ``budget``: the path length (cells) it may add before it is
        given up (reason ``"length"``; the boundary moves are 1 or sqrt 2 cells each).

        ``_trace_reference``, or with the compiled kernels (``bullet_search.kernels``) its loop
        in C: the same moves, distances and leave test on the same doubles."""
        if kernels.compiled is None:
            return self._trace_reference(cell, side, d_min, limit, budget)
        heading = self._initial_heading(cell, side)
        g = self.grid
        points, leave, reason, d_min, steps, walked = kernels.compiled.boundary_trace(
            g.blocked, g.outside_blocked, cell[0], cell[1], heading, side == "left",
            self._gx, self._gy, d_min, limit, budget, self.sensor_range,
        )  # fmt: skip
        return _Trace(
            points, None if leave is None else np.array(leave), reason, d_min, steps, walked
        )

    def _trace_reference(
        self, cell: tuple[int, int], side: str, d_min: float, limit: int, budget: float = math.inf
    ) -> _Trace:
        """``_trace`` in pure Python (the reference of the C port)."""
        heading = self._initial_heading(cell, side)
        bounded = budget != math.inf
        walked = 0.0
        seen: set[tuple[int, int, int]] = set()
        points: list[tuple[float, float]] = []
        gx, gy = self._gx, self._gy
        row, col = cell
        for step in range(1, limit + 1):
            k = self._next_heading((row, col), heading, side)
            if k is None:
                return _Trace(points, None, "enclosed", d_min, step, walked)
            row, col = row + _DIRS[k][0], col + _DIRS[k][1]
            heading = k
            if bounded:
                walked += _DIAGONAL if k % 2 else 1.0
                if walked > budget:
                    return _Trace(points, None, "length", d_min, step, walked)
            state = (row, col, heading)
            if state in seen:
                return _Trace(points, None, "unreachable", d_min, step, walked)
            seen.add(state)
            x, y = col + 0.5, row + 0.5
            points.append((x, y))
            d = float(np.hypot(gx - x, gy - y))
            d_min = min(d_min, d)
            if d > 1.0 and self._blocked_within_one_cell(x, y, d):
                continue  # F < 1: no leave condition can hold (it needs F >= 1)
            # the leave condition holds once F reaches the smaller threshold; past it (with a
            # margin of 1e-5 cells, far above rounding) the rest of the line need not be traced
            enough = min(d - _EPS, d - d_min + 1.0) + 1e-5
            free = self.grid.free_range_xy(x, y, gx, gy, min(self.sensor_range, d), enough)
            if free == math.inf or free >= d - _EPS or d - free <= d_min - 1.0:
                return _Trace(points, np.array([x, y]), "leave", d_min, step, walked)
        return _Trace(points, None, "limit", d_min, limit, walked)

    def _obstacle_label(self, cell: tuple[int, int]) -> int:
        """Label of the obstacle component next to ``cell`` (0 when none is in the grid)."""
        if self._labels is None:
            _, self._labels = cv2.connectedComponents(
                self.grid.blocked.astype(np.uint8), connectivity=8
            )
        for dr, dc in _DIRS:
            r, c = cell[0] + dr, cell[1] + dc
            if 0 <= r < self.grid.rows and 0 <= c < self.grid.cols and self._labels[r, c]:
                return int(self._labels[r, c])
        return 0

    def _choose_side(self, cell: tuple[int, int], d_min: float) -> str:
        """The following side; in auto mode by lookahead, kept for a quick re-hit."""
        if self.side != "auto":
            return self.side
        label = self._obstacle_label(cell)
        last = self._last
        if (
            last is not None
            and label
            and last[0] == label
            and math.dist(last[2], cell_centre(cell)) <= self.lookahead / 2.0
        ):
            return last[1]
        return self._lookahead_side(cell, d_min)

    def _remember(self, cell: tuple[int, int], side: str, leave: np.ndarray) -> None:
        """Note the obstacle, side and leave point of the boundary following just done."""
        if self.side == "auto":
            self._last = (self._obstacle_label(cell), side, (float(leave[0]), float(leave[1])))

    def _lookahead_side(self, cell: tuple[int, int], d_min: float) -> str:
        trials = {s: self._trace(cell, s, d_min, self.lookahead) for s in ("left", "right")}

        def score(tr: _Trace) -> tuple[int, float]:
            end = tr.points[-1] if tr.points else cell_centre(cell)
            dist = float(np.hypot(*(self.goal - end)))
            if tr.reason == "leave":
                return (0, tr.steps + dist)
            if tr.reason in ("unreachable", "enclosed"):
                return (2, dist)
            return (1, dist)

        return min(("left", "right"), key=lambda s: score(trials[s]))

    # main loop -------------------------------------------------------------------------
    def run(
        self, start: np.ndarray, max_steps: int
    ) -> tuple[list[np.ndarray | tuple[float, float]], bool, int, str]:
        p = start.copy()
        path: list[np.ndarray | tuple[float, float]] = [p.copy()]
        travelled = 0.0  # cells of path so far (only for ``max_len``)
        g = self.goal
        grid = self.grid
        # leave a blocked start cell along the line to the goal
        if grid.cell_blocked(*cell_of(p)):
            dist = float(np.hypot(*(g - p)))
            if dist > _EPS:
                t = np.arange(_SAMPLE, dist + _SAMPLE, _SAMPLE)
                pts = p + np.minimum(t, dist)[:, None] * (g - p) / dist
                open_idx = np.flatnonzero(~grid.points_blocked(pts))
                if open_idx.size == 0:
                    return path, False, 0, "start blocked"
                moved = pts[int(open_idx[0])]
                travelled += float(np.hypot(*(moved - p)))
                p = moved
                path.append(p.copy())
        hits = 0
        steps = 0
        d_min = float(np.hypot(*(g - p)))
        while steps < max_steps:
            d = float(np.hypot(*(g - p)))
            d_min = min(d_min, d)
            free = 0.0 if d <= self.goal_tol else grid.free_range(p, g, d)
            if d <= self.goal_tol or free >= d - _EPS:
                if travelled + d > self.max_len:  # the last leg makes it too long
                    return path, False, hits, "length"
                path.append(g.copy())
                return path, True, hits, "reached"
            if free > 0:
                moved = p + free * (g - p) / d
                travelled += float(np.hypot(*(moved - p)))
                p = moved
                path.append(p.copy())
                steps += math.ceil(free)
            d_min = min(d_min, float(np.hypot(*(g - p))))
            hits += 1
            cell = cell_of(p)
            side = self._choose_side(cell, d_min)
            centre = cell_centre(cell)
            travelled += float(np.hypot(*(centre - p)))
            budget = self.max_len - travelled
            if budget < 0.0:
                return path, False, hits, "length"
            trace = self._trace(cell, side, d_min, max(1, max_steps - steps), budget)
            path.append(centre)
            travelled += trace.walked
            path.extend(trace.points)
            steps += trace.steps
            d_min = trace.d_min
            if trace.leave is None:
                return path, False, hits, trace.reason if trace.reason != "limit" else "max_steps"
            self._remember(cell, side, trace.leave)
            p = trace.leave.copy()
        return path, False, hits, "max_steps"


def distance_bug_path(
    start_xy_m: Sequence[float] | np.ndarray,
    goal_xy_m: Sequence[float] | np.ndarray,
    blocked: np.ndarray,
    cell_m: float,
    max_steps: int = 50_000,
    *,
    side: Side = "auto",
    sensor_range_m: float | None = None,
    goal_tol_m: float | None = None,
    lookahead_m: float = 2.0,
    outside_blocked: bool = False,
    max_length_m: float = math.inf,
) -> BugResult:
    """Distance Bug from start to goal on a bool ``blocked`` grid (see module docstring).

    ``sensor_range_m`` caps the free range F used by the leave condition (None: the whole
    known line); ``goal_tol_m`` defaults to half a cell. ``max_steps`` bounds the number of
    cell moves. The path is in metres, simplified (straight runs collapsed).
    ``max_length_m``: give up (not reached, reason ``"length"``) as soon as the path so far is
    longer than this (by more than 1e-6 cells, far above rounding) -- for callers that would
    not keep a longer path; the path is the same as without it whenever one is found.
    """
    if side not in ("left", "right", "auto"):
        raise ValueError(f"side must be 'left', 'right' or 'auto', got {side!r}")
    if cell_m <= 0:
        raise ValueError(f"cell_m must be positive, got {cell_m!r}")
    start = np.asarray(start_xy_m, dtype=float).reshape(2) / cell_m
    goal = np.asarray(goal_xy_m, dtype=float).reshape(2) / cell_m
    grid = BugGrid(blocked, outside_blocked)
    goal_tol = 0.5 if goal_tol_m is None else goal_tol_m / cell_m
    if goal_enclosed(grid, goal, goal_tol):
        here = np.asarray(start_xy_m, dtype=float).reshape(1, 2)
        return BugResult(here, False, 0, 0.0, False, "goal blocked")
    bug = _DistanceBug(
        grid,
        goal,
        math.inf if sensor_range_m is None else sensor_range_m / cell_m,
        goal_tol,
        max(1, math.ceil(lookahead_m / cell_m)),
        side,
    )
    if max_length_m != math.inf:
        bug.max_len = max_length_m / cell_m + 1e-6
    points, reached, hits, reason = bug.run(start, int(max_steps))
    path = simplify_path(np.array(points)) * cell_m
    if reached:
        path[-1] = np.asarray(goal_xy_m, dtype=float).reshape(2)
    return BugResult(path, reached, hits, path_length_m(path), False, reason)
