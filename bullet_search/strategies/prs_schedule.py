"""PRS's schedule and rendezvous rules as pure functions (paper section IV-A; Hourani et al.
2013): t_r = 2a + b, a = 50 for a team's first rendezvous and ceil(sqrt(A) / γ) afterwards,
the rendezvous point in the shared explored region, the turn-back rule, and the sector offset
that shares the unknown within reach evenly. The robot and the leader using them are in
``strategies/prs.py``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from bullet_search.maps.cells import UNKNOWN
from bullet_search.navigation.planner import Lattice, NavGrid, shortest_paths

FIRST_A_STEPS = 50  # the paper's a for the first rendezvous (section IV-A)


def balanced_offset(
    cells: np.ndarray,
    cell_m: float,
    apex_m: np.ndarray,
    P: int,
    reach_m: float,
    candidates: int = 72,
) -> float:
    """Sector offset in [0, 2π/P) sharing the unknown cells within ``reach_m`` of the apex
    most evenly among P sectors (smallest max − min count; ties: the smallest offset).

    What a robot can explore before it must turn back lies within about that reach of the
    rendezvous point. Equal sectors of the plane hold very unequal amounts of it once the
    ground around the point is partly explored (or lies beyond the map): the robot given the
    explored side drives through known cells (``own``/``others`` losses) while the other
    explores, which is what made one of two PRS robots cover less (measured on the three
    worlds, 6 seeds, N = 2: mean within-run std 3.77 -> 1.89 points).
    """
    if P <= 1:
        return 0.0
    rows, cols = cells.shape
    rad = int(math.ceil(reach_m / cell_m))
    cr, cc = int(apex_m[1] / cell_m), int(apex_m[0] / cell_m)
    r0, r1 = max(cr - rad, 0), min(cr + rad + 1, rows)
    c0, c1 = max(cc - rad, 0), min(cc + rad + 1, cols)
    yy, xx = np.nonzero(cells[r0:r1, c0:c1] == UNKNOWN)
    dx = (xx + c0 + 0.5) * cell_m - float(apex_m[0])
    dy = (yy + r0 + 0.5) * cell_m - float(apex_m[1])
    near = dx * dx + dy * dy <= reach_m * reach_m
    angles = np.mod(np.arctan2(dy[near], dx[near]), 2 * math.pi)
    if len(angles) == 0:
        return 0.0
    width = 2 * math.pi / P
    best, best_spread = 0.0, math.inf
    ordered = np.sort(angles)  # counts do not depend on the order
    for k in range(int(candidates)):
        offset = width * k / int(candidates)
        counts = _sector_counts(ordered, offset, width, P)
        spread = float(counts.max() - counts.min())
        if spread < best_spread - 1e-9:
            best, best_spread = offset, spread
    return best


SECTOR_MARGIN_RAD = 1e-9
"""Angles this near a sector boundary (or 0, 2π) are put in a sector by the float formula
itself; the rest by their place among the boundaries, which the formula's rounding (~ 1e-15
rad) cannot change."""


def _sector(angles: np.ndarray, offset: float, width: float, P: int) -> np.ndarray:
    """The sector (0 … P-1) of each angle: ``floor(((a - offset) mod 2π) / width)``."""
    return (np.mod(angles - offset, 2 * math.pi) // width).astype(int).clip(0, P - 1)


def _sector_counts(ordered: np.ndarray, offset: float, width: float, P: int) -> np.ndarray:
    """``np.bincount(_sector(ordered, ...), minlength=P)`` for sorted angles in [0, 2π], from
    P binary searches: sector j holds [offset + j width, offset + (j+1) width), the last one
    also [0, offset). Only the angles within ``SECTOR_MARGIN_RAD`` of a boundary go through
    ``_sector`` (72 offsets x every unknown cell in reach was measured costly at every meeting;
    this costs less, the same counts: tests/strategies/test_prs_sector_counts.py,
    benchmarks/results-timings.md)."""
    n = len(ordered)
    bounds = offset + width * np.arange(P)
    idx = np.searchsorted(ordered, bounds)
    counts = np.empty(P, dtype=np.int64)
    counts[:-1] = np.diff(idx)
    counts[-1] = n - idx[-1] + idx[0]
    m = SECTOR_MARGIN_RAD
    lo = np.searchsorted(ordered, np.concatenate([bounds - m, [-1.0, 2 * math.pi - m]]))
    hi = np.searchsorted(ordered, np.concatenate([bounds + m, [m, 7.0]]), side="right")
    near = np.zeros(n + 1, dtype=np.int64)
    np.add.at(near, lo, 1)
    np.add.at(near, hi, -1)
    doubt = np.flatnonzero(np.cumsum(near[:-1]) > 0)
    if len(doubt):
        placed = np.searchsorted(idx, doubt, side="right") - 1  # -1: before offset -> last
        counts -= np.bincount(np.where(placed < 0, P - 1, placed), minlength=P)
        counts += np.bincount(_sector(ordered[doubt], offset, width, P), minlength=P)
    return counts


# ---------------------------------------------------------------------------------------------
# The schedule (pure functions)


def travel_steps(shared_area_cells: float, gamma: float) -> int:
    """a after the first rendezvous: ceil(sqrt(A) / γ) steps, A the shared explored area (cells).

    sqrt(A) is the side of a square of area A; driven at γ cells per step.
    """
    if not (shared_area_cells >= 0 and gamma > 0):
        raise ValueError(f"need area >= 0 and gamma > 0, got {shared_area_cells}, {gamma}")
    return int(math.ceil(math.sqrt(shared_area_cells) / gamma))


def rendezvous_interval_steps(
    first: bool,
    shared_area_cells: float,
    gamma: float,
    b_steps: int,
    first_a_steps: int = FIRST_A_STEPS,
) -> int:
    """2a + b (Hourani et al. 2013): a = ``first_a_steps`` the first time, else ``travel_steps``."""
    if b_steps < 0 or first_a_steps < 0:
        raise ValueError(f"b and a must be >= 0 steps, got b = {b_steps}, a = {first_a_steps}")
    a = int(first_a_steps) if first else travel_steps(shared_area_cells, gamma)
    return 2 * a + int(b_steps)


def rendezvous_time_steps(
    now_step: int,
    first: bool,
    shared_area_cells: float,
    gamma: float,
    b_steps: int,
    first_a_steps: int = FIRST_A_STEPS,
) -> int:
    """The rendezvous step t_r = now + 2a + b (paper section IV-A)."""
    return int(now_step) + rendezvous_interval_steps(
        first, shared_area_cells, gamma, b_steps, first_a_steps
    )


def rendezvous_point(
    fused_cells: np.ndarray,
    cell_m: float,
    member_positions_m: np.ndarray,
    block_cells: int = 4,
    inflate_cells: int = 0,
) -> np.ndarray | None:
    """The leader's rendezvous point (metres), or None if no block qualifies.

    Rule: among the planning-grid blocks of the fused map that are wholly known and free
    (no unknown cell, not blocked after inflation) and reachable on that map from every
    member's position, the block whose centre is nearest the centroid of the shared explored
    region (every known cell); ties -> lowest block index. Returns that block's centre.
    """
    cells = np.asarray(fused_cells)
    known = cells != UNKNOWN
    if not known.any():
        return None
    grid = NavGrid.from_map(cells, cell_m, block_cells, inflate_cells)
    candidates = (grid.unknown_share <= 1e-9) & ~grid.blocked
    lattice = Lattice(grid.shape)
    for xy in np.atleast_2d(np.asarray(member_positions_m, dtype=float)):
        candidates &= shortest_paths(grid, xy, lattice).reachable()
    if not candidates.any():
        return None
    rows, cols = np.nonzero(known)
    centroid = np.array([(cols.mean() + 0.5) * cell_m, (rows.mean() + 0.5) * cell_m])
    flat = np.flatnonzero(candidates.ravel())
    r, c = np.divmod(flat, grid.shape[1])
    centres = grid.centre_m(r, c)
    d2 = ((centres - centroid) ** 2).sum(axis=1)
    return centres[int(np.argmin(d2))]  # argmin: lowest index on ties


def return_steps_needed(
    distance_m: float, step_m: float, margin_steps: int, margin_rel: float
) -> float:
    """Steps a robot allows itself to drive ``distance_m`` back: ceil(d/v (1 + rel)) + margin."""
    if not math.isfinite(distance_m):
        return math.inf
    return math.ceil(distance_m / step_m * (1.0 + margin_rel) - 1e-9) + margin_steps


# ---------------------------------------------------------------------------------------------
# A robot's memory of its team's schedule


@dataclass(frozen=True)
class Rendezvous:
    """One scheduled rendezvous: where, when (t_r), who is expected, who planned it and when."""

    index: int  # its entry in the strategy's log (outputs)
    point_m: tuple[float, float]
    step: int  # t_r
    members: tuple[int, ...]
    scheduled_at: int
    leader: int
    a_steps: int
    b_steps: int

    def to_dict(self) -> dict[str, Any]:
        return {
            "point_m": [round(float(self.point_m[0]), 6), round(float(self.point_m[1]), 6)],
            "step": int(self.step),
            "members": [int(m) for m in self.members],
            "scheduled_at": int(self.scheduled_at),
            "leader": int(self.leader),
            "a_steps": int(self.a_steps),
            "b_steps": int(self.b_steps),
        }
