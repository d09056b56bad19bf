"""Frontier detection and selection (Yamauchi 1997), on the coarse planning grid.

A frontier block is a reachable, known-free block (mostly known cells, not blocked) that
touches a mostly-unknown block (4-neighbourhood). Frontier blocks are grouped into regions
with OpenCV's connected components; tiny regions (sensor speckle) are ignored. The best
frontier is the one nearest by path distance on the robot's own map, optionally restricted
to a preferred area (ARS sectors) with a fall-back to any frontier.

Frontiers "differ in how they are selected" (the paper, section III): ``choose_by_gain``
weighs the information a goal would give (unknown cells within r of it, ``information_gain``)
against the path to it, over the frontier blocks and the unknown blocks up to about r inside
the unknown (``gain_candidates``), so a robot drives into the unknown with its whole sensing
disk instead of creeping along the edge of what it knows.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from bullet_search.maps.cells import OCCUPIED, UNKNOWN
from bullet_search.navigation.planner import NavGrid, ShortestPaths

UNKNOWN_BLOCK = 0.5  # a block is "unknown" when more than half its cells are unknown


def frontier_mask(grid: NavGrid, min_region_blocks: int = 2) -> np.ndarray:
    """Bool (R, C): frontier blocks."""
    unknown = grid.unknown_share > UNKNOWN_BLOCK
    known_free = (~unknown) & (~grid.blocked)
    touch = np.zeros_like(unknown)
    touch[1:, :] |= unknown[:-1, :]
    touch[:-1, :] |= unknown[1:, :]
    touch[:, 1:] |= unknown[:, :-1]
    touch[:, :-1] |= unknown[:, 1:]
    mask = known_free & touch
    if min_region_blocks == 2 and mask.any():
        # a region of one block is a block with none of its 8 neighbours in the mask: the
        # same blocks as the connected components below drop, without labelling (cheaper)
        return mask & _has_neighbour(mask)
    if min_region_blocks > 1 and mask.any():
        n, labels, stats, _ = cv2.connectedComponentsWithStats(
            mask.astype(np.uint8), connectivity=8
        )
        small = stats[:, cv2.CC_STAT_AREA] < min_region_blocks
        small[0] = True
        mask = ~small[labels] & mask
    return mask


def goal_still_frontier(cells: np.ndarray, block: int, row: int, col: int) -> bool:
    """Is block (``row``, ``col``) of the planning grid still a frontier of the fine map ``cells``?

    ``frontier_mask``'s test on one block, read from the fine cells around it (cheap enough
    for every step, Yamauchi's "goal no longer a frontier" event): the block is mostly known,
    holds no known obstacle, and one of its 4 neighbours inside the map is mostly unknown.
    (Inflation and the one-block speckle rule are left to the next plan.)
    """
    rows, cols = -(-cells.shape[0] // block), -(-cells.shape[1] // block)

    def share_unknown(r: int, c: int) -> float:  # as pool_mean: a partial block pads known
        win = cells[r * block : (r + 1) * block, c * block : (c + 1) * block]
        return float(np.count_nonzero(win == UNKNOWN)) / float(block * block)

    if not (0 <= row < rows and 0 <= col < cols) or share_unknown(row, col) > UNKNOWN_BLOCK:
        return False
    own = cells[row * block : (row + 1) * block, col * block : (col + 1) * block]
    if bool(np.any(own == OCCUPIED)):
        return False
    for r, c in ((row - 1, col), (row + 1, col), (row, col - 1), (row, col + 1)):
        if 0 <= r < rows and 0 <= c < cols and share_unknown(r, c) > UNKNOWN_BLOCK:
            return True
    return False


def _has_neighbour(mask: np.ndarray) -> np.ndarray:
    """Bool (R, C): blocks with at least one of their 8 neighbours in ``mask``."""
    rows, cols = mask.shape
    pad = np.zeros((rows + 2, cols + 2), bool)
    pad[1:-1, 1:-1] = mask
    out = np.zeros((rows, cols), bool)
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            if dr or dc:
                out |= pad[1 + dr : rows + 1 + dr, 1 + dc : cols + 1 + dc]
    return out


@dataclass(frozen=True)
class FrontierChoice:
    """The selected frontier: its block index, metres, path distance and path."""

    node: int
    goal_m: np.ndarray
    distance_m: float
    path_m: np.ndarray
    preferred: bool
    utility: float = float("nan")  # choose_by_gain: gain minus path cost, in cells


def choose_frontier(
    paths: ShortestPaths,
    frontiers: np.ndarray,
    min_distance_m: float = 0.0,
    preferred: np.ndarray | None = None,
    pose: np.ndarray | None = None,
    turn_cost_m: float = 0.0,
) -> FrontierChoice | None:
    """Nearest reachable frontier by path distance (farther than ``min_distance_m`` if any).

    ``preferred`` (bool (R, C)) restricts the choice to those blocks when any is reachable.
    With a ``pose`` and ``turn_cost_m`` > 0 the cost is path distance plus ``turn_cost_m``
    times the turn (in units of π) from the robot's heading to the frontier's bearing: robots
    keep going the way they face instead of dithering between equally near frontiers.
    """
    dist = paths.dist.reshape(paths.grid.shape)
    candidates = frontiers & np.isfinite(dist)
    if not candidates.any():
        return None
    chosen_pref = False
    if preferred is not None and (candidates & preferred).any():
        candidates = candidates & preferred
        chosen_pref = True
    far = candidates & (dist >= min_distance_m)
    if far.any():
        candidates = far
    flat = np.flatnonzero(candidates.ravel())
    d = paths.dist[flat]
    cost = d
    if pose is not None and turn_cost_m > 0:
        rr, cc = np.divmod(flat, paths.grid.shape[1])
        centres = paths.grid.centre_m(rr, cc)
        bearing = np.arctan2(centres[:, 1] - pose[1], centres[:, 0] - pose[0])
        turn = np.abs((bearing - pose[2] + np.pi) % (2 * np.pi) - np.pi) / np.pi
        cost = d + turn_cost_m * turn
    node = int(flat[int(np.argmin(cost))])  # argmin takes the lowest index on ties: deterministic
    r, c = divmod(node, paths.grid.shape[1])
    goal = paths.grid.centre_m(np.array([r]), np.array([c]))[0]
    return FrontierChoice(node, goal, float(paths.dist[node]), paths.path_m(node), chosen_pref)


def information_gain(grid: NavGrid, radius_m: float) -> np.ndarray:
    """Float (R, C): unknown fine cells within ``radius_m`` of each block's centre.

    The unknown share of every block is summed over a disk of blocks (``cv2.filter2D``); what
    lies beyond the map (the world's edge) counts as nothing to gain.
    """
    rad = max(int(round(radius_m / grid.block_m)), 1)
    d = np.arange(-rad, rad + 1)
    kernel = ((d[:, None] ** 2 + d[None, :] ** 2) <= rad * rad).astype(np.float32)
    share = grid.unknown_share.astype(np.float32)
    summed = cv2.filter2D(share, -1, kernel, borderType=cv2.BORDER_CONSTANT)
    return summed * float(grid.block * grid.block)


def gain_candidates(grid: NavGrid, frontiers: np.ndarray, depth_m: float) -> np.ndarray:
    """Bool (R, C): frontier blocks and unknown blocks at most ``depth_m`` inside the unknown.

    Depth is the Euclidean distance from a mostly-unknown block to the nearest block that is
    not; blocked blocks are never candidates.
    """
    unknown = (grid.unknown_share > UNKNOWN_BLOCK).astype(np.uint8)
    if unknown.any() and not unknown.all():
        depth = cv2.distanceTransform(unknown, cv2.DIST_L2, 5) * grid.block_m
    else:
        depth = np.zeros(unknown.shape, np.float32)
    inside = (unknown > 0) & (depth <= depth_m + 0.5 * grid.block_m)
    return (frontiers | inside) & ~grid.blocked


def choose_by_gain(
    paths: ShortestPaths,
    candidates: np.ndarray,
    gain_cells: np.ndarray,
    cells_per_m: float,
    preferred: np.ndarray | None = None,
    pose: np.ndarray | None = None,
    turn_cost_m: float = 0.0,
    min_gain_cells: float = 1.0,
) -> FrontierChoice | None:
    """The reachable candidate of best utility: gain minus what the path to it costs.

    utility = gain − ``cells_per_m`` × (path metres + ``turn_cost_m`` × turn / π): a path
    metre costs what a robot moving along it could sense at best (2 r cells per cell moved,
    the paper's 2 γ r per step), so a goal pays off when it shows more than the way there would.
    ``preferred`` restricts the choice as in ``choose_frontier``; candidates with less than
    ``min_gain_cells`` to gain are ignored.
    """
    dist = paths.dist.reshape(paths.grid.shape)
    ok = candidates & np.isfinite(dist) & (gain_cells >= min_gain_cells)
    if not ok.any():
        return None
    chosen_pref = False
    if preferred is not None and (ok & preferred).any():
        ok = ok & preferred
        chosen_pref = True
    flat = np.flatnonzero(ok.ravel())
    cost_m = paths.dist[flat].copy()
    if pose is not None and turn_cost_m > 0:
        rr, cc = np.divmod(flat, paths.grid.shape[1])
        centres = paths.grid.centre_m(rr, cc)
        bearing = np.arctan2(centres[:, 1] - pose[1], centres[:, 0] - pose[0])
        turn = np.abs((bearing - pose[2] + np.pi) % (2 * np.pi) - np.pi) / np.pi
        cost_m = cost_m + turn_cost_m * turn
    utility = gain_cells.ravel()[flat] - cells_per_m * cost_m
    best = int(np.argmax(utility))  # argmax: lowest index on ties, deterministic
    node = int(flat[best])
    r, c = divmod(node, paths.grid.shape[1])
    goal = paths.grid.centre_m(np.array([r]), np.array([c]))[0]
    return FrontierChoice(
        node, goal, float(paths.dist[node]), paths.path_m(node), chosen_pref, float(utility[best])
    )
