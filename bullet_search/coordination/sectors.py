"""ARS sectors (after Wellman et al. 2011): the plane around a meeting point split among robots.

At a meeting the leader divides the plane around the apex (the meeting point) into P unbounded
angular sectors of width 2π/P, one per robot; afterwards each robot prefers frontiers inside its
own sector. Sectors ignore walls and world boundaries — which is what makes the assignment uneven
near a wall (docs/coordination.md). Angles are radians, counter-clockwise from +x, world frame.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import linear_sum_assignment

from bullet_search.coordination.fusion import HistoryEntry

TWO_PI = 2.0 * math.pi
APEX_RADIUS_M = 1e-3  # closer than this to the apex a robot's bearing is undefined: use heading


def wrap_angle(angle_rad: np.ndarray | float) -> np.ndarray | float:
    """Angle(s) wrapped into [0, 2π) (a float for a scalar input)."""
    wrapped = np.mod(angle_rad, TWO_PI)
    wrapped = np.where(wrapped >= TWO_PI, 0.0, wrapped)  # np.mod(-1e-17, 2π) rounds to 2π
    return float(wrapped) if wrapped.ndim == 0 else wrapped


def angular_difference(a_rad: np.ndarray | float, b_rad: np.ndarray | float) -> np.ndarray:
    """Absolute smallest difference between angles, in [0, π]."""
    d = np.mod(np.asarray(a_rad, dtype=float) - np.asarray(b_rad, dtype=float), TWO_PI)
    return np.minimum(d, TWO_PI - d)


@dataclass(frozen=True)
class Sector:
    """Points whose bearing from ``apex`` lies in [start_angle, end_angle) (unbounded wedge).

    ``start_angle`` is in [0, 2π); ``end_angle = start_angle + width`` may exceed 2π.
    ``owner`` is the robot id it is assigned to (None before assignment); ``step`` when planned.
    """

    apex: tuple[float, float]
    start_angle: float
    end_angle: float
    owner: int | None = None
    step: int = 0

    @property
    def width_rad(self) -> float:
        return self.end_angle - self.start_angle

    def contains(self, points_m: np.ndarray) -> np.ndarray:
        """Bool array (M,) for points (M, 2) (or one point (2,) -> shape (1,)).

        The apex itself has bearing 0 and so belongs to the sector that holds angle 0.
        """
        pts = np.atleast_2d(np.asarray(points_m, dtype=float))
        if pts.shape[1] != 2:
            raise ValueError(f"points must be (M, 2), got shape {pts.shape}")
        if self.width_rad >= TWO_PI:
            return np.ones(pts.shape[0], dtype=bool)
        bearing = np.arctan2(pts[:, 1] - self.apex[1], pts[:, 0] - self.apex[0])
        rel = np.mod(bearing - self.start_angle, TWO_PI)
        return rel < self.width_rad

    def bisector(self) -> float:
        """Direction of the sector's bisector, in [0, 2π)."""
        return float(wrap_angle(self.start_angle + self.width_rad / 2.0))

    def to_dict(self) -> dict:
        return {
            "apex": [float(self.apex[0]), float(self.apex[1])],
            "start_angle": float(self.start_angle),
            "end_angle": float(self.end_angle),
            "owner": self.owner,
            "step": int(self.step),
        }

    def history_entry(self) -> HistoryEntry:
        """Equation-8 record of this sector for its owner (sizes are infinite; centroid = apex)."""
        if self.owner is None:
            raise ValueError("sector has no owner to record in a history")
        return HistoryEntry(
            robot_id=self.owner,
            kind="sector",
            length_m=math.inf,
            height_m=math.inf,
            centroid_m=self.apex,
            step=self.step,
            data={"apex": self.apex, "start_angle": self.start_angle, "end_angle": self.end_angle},
        )


def make_sectors(
    apex_m: Sequence[float], P: int, offset_rad: float = 0.0, step: int = 0
) -> list[Sector]:
    """P sectors of width 2π/P; sector k starts at ``offset_rad + k·2π/P``. Together they
    partition the plane (half-open angular intervals)."""
    if int(P) != P or P < 1:
        raise ValueError(f"number of sectors must be a positive integer, got {P}")
    apex = (float(apex_m[0]), float(apex_m[1]))
    width = TWO_PI / P
    sectors = []
    for k in range(int(P)):
        start = float(wrap_angle(offset_rad + k * width))
        sectors.append(Sector(apex, start, start + width, None, int(step)))
    return sectors


def robot_angles(
    apex_m: Sequence[float],
    robot_positions_m: np.ndarray,
    robot_headings_rad: np.ndarray,
    apex_radius_m: float = APEX_RADIUS_M,
) -> np.ndarray:
    """Each robot's direction from the apex: its bearing, or its heading if it stands at the
    apex (closer than ``apex_radius_m``), in [0, 2π)."""
    pos = np.atleast_2d(np.asarray(robot_positions_m, dtype=float))
    headings = np.asarray(robot_headings_rad, dtype=float).reshape(-1)
    if pos.shape[1] != 2 or headings.shape[0] != pos.shape[0]:
        raise ValueError(
            f"need (N, 2) positions and N headings, got {pos.shape} and {headings.shape}"
        )
    rel = pos - np.asarray(apex_m, dtype=float)[None, :]
    at_apex = np.hypot(rel[:, 0], rel[:, 1]) < apex_radius_m
    angles = np.where(at_apex, headings, np.arctan2(rel[:, 1], rel[:, 0]))
    return np.asarray(wrap_angle(angles), dtype=float)


def _assignment(angles: np.ndarray, bisectors: np.ndarray) -> tuple[np.ndarray, float]:
    cost = angular_difference(angles[:, None], bisectors[None, :])
    rows, cols = linear_sum_assignment(cost)
    order = np.empty(len(angles), dtype=int)
    order[rows] = cols
    return order, float(cost[rows, cols].sum())


def assign_sectors(
    apex_m: Sequence[float],
    sectors: Sequence[Sector],
    robot_positions_m: np.ndarray,
    robot_headings_rad: np.ndarray,
    apex_radius_m: float = APEX_RADIUS_M,
) -> list[int]:
    """Index into ``sectors`` for each robot, by the Hungarian algorithm.

    Cost of robot i in sector k: the angular difference (in [0, π]) between the robot's
    direction from the apex (``robot_angles``: bearing, or heading at the apex) and sector k's
    bisector; the total is minimised, so robots keep the sector they already face.
    Needs at most as many robots as sectors.
    """
    angles = robot_angles(apex_m, robot_positions_m, robot_headings_rad, apex_radius_m)
    if len(angles) > len(sectors):
        raise ValueError(f"{len(angles)} robots but only {len(sectors)} sectors")
    bisectors = np.array([s.bisector() for s in sectors], dtype=float)
    order, _ = _assignment(angles, bisectors)
    return order.tolist()


def choose_offset(
    apex_m: Sequence[float],
    P: int,
    robot_positions_m: np.ndarray,
    robot_headings_rad: np.ndarray,
    apex_radius_m: float = APEX_RADIUS_M,
) -> float:
    """Sector offset in [0, 2π/P) that puts boundaries between robots where possible.

    Boundaries sit at ``offset + k·2π/P``; modulo the sector width they are one point, and the
    robots' directions (``robot_angles``) are points on that circle of circumference 2π/P.
    Candidates are the midpoints of the gaps between consecutive robot points. Chosen: the
    candidate that leaves the most sectors holding a robot (so robots facing different ways
    get different sectors), then the widest gap (boundaries farthest from any robot), then the
    smallest offset. With each robot alone in its sector, ``assign_sectors`` gives every robot
    the sector it stands in (its nearest bisector).
    """
    if int(P) != P or P < 1:
        raise ValueError(f"number of sectors must be a positive integer, got {P}")
    P = int(P)
    width = TWO_PI / P
    angles = robot_angles(apex_m, robot_positions_m, robot_headings_rad, apex_radius_m)
    if len(angles) == 0 or P == 1:
        return 0.0
    points = np.unique(np.mod(angles, width))
    gaps = np.diff(np.append(points, points[0] + width))
    tol = 1e-9
    scored = []  # (sectors holding a robot, gap, offset)
    for start, gap in zip(points.tolist(), gaps.tolist(), strict=True):
        offset = float(np.mod(start + gap / 2.0, width))
        sector_of = np.floor(np.mod(angles - offset, TWO_PI) / width).astype(int)
        scored.append((len(set(sector_of.tolist())), gap, offset))
    most = max(n for n, _, _ in scored)
    scored = [t for t in scored if t[0] == most]
    widest = max(g for _, g, _ in scored)
    return min(o for _, g, o in scored if g >= widest - tol)


def plan_sectors(
    apex_m: Sequence[float],
    robot_ids: Sequence[int],
    robot_positions_m: np.ndarray,
    robot_headings_rad: np.ndarray,
    step: int,
    apex_radius_m: float = APEX_RADIUS_M,
) -> dict[int, Sector]:
    """The leader's ARS plan: one sector per robot (offset by ``choose_offset``), keyed by id."""
    ids = [int(r) for r in robot_ids]
    P = len(ids)
    offset = choose_offset(apex_m, P, robot_positions_m, robot_headings_rad, apex_radius_m)
    sectors = make_sectors(apex_m, P, offset, step)
    order = assign_sectors(apex_m, sectors, robot_positions_m, robot_headings_rad, apex_radius_m)
    return {rid: replace(sectors[k], owner=rid) for rid, k in zip(ids, order, strict=True)}
