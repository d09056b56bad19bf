"""PRS sectors sized by what each robot can explore before it must be back (section IV-A).

Between rendezvous a PRS robot leaves the rendezvous point, drives through the team's explored
region to the unknown in its sector, explores, and drives back by t_r (after the last
rendezvous: explores to τ). What it can cover is therefore limited twice: by the unknown its
sector holds within reach, and by the time left once it has driven to that unknown (and back).
Equal sectors of the plane, rotated only to share the unknown *within reach* evenly
(``prs.balanced_offset``), ignore the second limit: the reach is several times what a robot
explores, so both halves hold plenty of unknown while one half's nearest unknown is metres
farther away, through known cells. That robot drives out and back through the explored
region while the other explores (measured on world1, N = 2, seed 0: 141 vs 191 steps driven
out before sensing anything new, and after the last rendezvous one robot needed 90 of 148
steps to reach unknown ground: 3,854 vs 1,498 cells gained).

``prospect_offset`` rotates the sectors so that the robot with the poorer prospect gets the
most: for each sector k, with d_k the path distance (on the team's fused map, from the apex)
to the nearest frontier in the sector less r (the robot senses r ahead),

    E_k = min(U_k, 2 γ r · (T − m · d_k / v)),

U_k the unknown cells of the sector within reach (path distance ≤ v T / m + r), T the steps
until the robots must be back (t_r − now; τ − now after the last rendezvous), m = 2 for a
round trip and 1 for the last stretch, v the distance driven per step and 2 γ r what a moving
robot senses per step (docs/metrics.md). The offset maximises min_k E_k, then minimises
max_k E_k − min_k E_k, then is the smallest. The paper does not say how PRS robots divide the
ground between rendezvous, so this is no departure from a stated rule.
"""

from __future__ import annotations

import math

import numpy as np

from bullet_search.navigation.frontier import UNKNOWN_BLOCK, frontier_mask
from bullet_search.navigation.planner import Lattice, NavGrid, shortest_paths


def sector_prospects(
    grid: NavGrid,
    dist_m: np.ndarray,
    apex_m: np.ndarray,
    P: int,
    offset_rad: float,
    budget_steps: float,
    step_m: float,
    r_cells: float,
    gamma: float,
    round_trip: bool,
) -> np.ndarray:
    """E_k (cells) for the P sectors starting at ``offset_rad`` (see the module docstring).

    ``dist_m`` is the (R, C) path distance from the apex to every block (inf: unreachable).
    """
    width = 2 * math.pi / P
    trips = 2.0 if round_trip else 1.0
    r_m = r_cells * grid.cell_m
    reach_m = budget_steps * step_m / trips + r_m
    rows, cols = np.indices(grid.shape)
    centres = grid.centre_m(rows.ravel(), cols.ravel())
    bearing = np.arctan2(centres[:, 1] - apex_m[1], centres[:, 0] - apex_m[0])
    which = (np.mod(bearing - offset_rad, 2 * math.pi) // width).astype(int).clip(0, P - 1)
    dist = dist_m.ravel()
    frontier = frontier_mask(grid).ravel() & np.isfinite(dist)
    unknown = (grid.unknown_share.ravel() > UNKNOWN_BLOCK) & (dist <= reach_m)
    unknown_cells = grid.unknown_share.ravel() * grid.block**2
    out = np.zeros(P)
    for k in range(P):
        mine = which == k
        u = float(unknown_cells[mine & unknown].sum())
        near = dist[mine & frontier]
        if len(near) == 0 or u <= 0:
            continue
        d = max(float(near.min()) - r_m, 0.0)
        left = max(budget_steps - trips * d / step_m, 0.0)
        out[k] = min(u, 2.0 * gamma * r_cells * left)
    return out


def prospect_offset(
    fused_cells: np.ndarray,
    cell_m: float,
    apex_m: np.ndarray,
    P: int,
    budget_steps: float,
    step_m: float,
    r_cells: float,
    gamma: float,
    round_trip: bool,
    block_cells: int = 4,
    inflate_cells: int = 0,
    candidates: int = 72,
) -> float:
    """Sector offset in [0, 2π/P) giving the poorest sector the best prospect E_k (module
    docstring): max of min E_k, then the smallest spread, then the smallest offset."""
    if P <= 1:
        return 0.0
    apex = np.asarray(apex_m, dtype=float)
    grid = NavGrid.from_map(np.asarray(fused_cells), cell_m, block_cells, inflate_cells)
    field = shortest_paths(grid, apex, Lattice(grid.shape))
    dist = field.dist.reshape(grid.shape)
    width = 2 * math.pi / P
    best, best_key = 0.0, (-math.inf, -math.inf)
    for k in range(int(candidates)):
        offset = width * k / int(candidates)
        e = sector_prospects(
            grid, dist, apex, P, offset, budget_steps, step_m, r_cells, gamma, round_trip
        )
        key = (float(e.min()), -float(e.max() - e.min()))
        if key[0] > best_key[0] + 1e-9 or (
            abs(key[0] - best_key[0]) <= 1e-9 and key[1] > best_key[1] + 1e-9
        ):
            best, best_key = offset, key
    return best
