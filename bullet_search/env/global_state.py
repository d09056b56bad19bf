"""``state()``: the global state a centralised critic (MAPPO, QMIX) takes.

A float32 vector: the team's fused ground-truth map of the whole world, pooled into
``state_cells`` x ``state_cells`` pixels (grey levels as the flat observation,
``bullet_search.env.flat.MAP_LEVELS``: a cell anyone has sensed shows its true state, free or
occupied, the rest is unknown; a pixel takes its worst cell, occupied > unknown > free; the
pixels beyond the world are occupied), then every robot's pose (x_m, y_m, yaw_rad) and the
fraction of the budget τ left. The world is pooled by ``scale = ceil(max(rows, cols) /
state_cells)`` cells per pixel side, from the world's origin, rows along +y.
"""

from __future__ import annotations

import math

import numpy as np
from gymnasium import spaces

from bullet_search.env.crops import block_max, to_badness, window
from bullet_search.env.flat import MAP_LEVELS
from bullet_search.env.spaces import pose_values
from bullet_search.maps.cells import FREE, OCCUPIED, UNKNOWN


def state_scale(rows: int, cols: int, state_cells: int) -> int:
    """Cells per state pixel side: the smallest that fits the world into the pixels."""
    return max(1, math.ceil(max(rows, cols) / state_cells))


def state_space(width_m: float, height_m: float, n_robots: int, state_cells: int) -> spaces.Box:
    """The Box of ``state()``: S·S map levels, N poses, time left."""
    pi = math.pi
    low = np.concatenate(
        [np.zeros(state_cells * state_cells), np.tile([0.0, 0.0, -pi], n_robots), [0.0]]
    )
    high = np.concatenate(
        [
            np.full(state_cells * state_cells, 255.0),
            np.tile([width_m, height_m, pi], n_robots),
            [1.0],
        ]
    )
    return spaces.Box(low.astype(np.float32), high.astype(np.float32), dtype=np.float32)


def team_map(first_any: np.ndarray, truth_occupied: np.ndarray) -> np.ndarray:
    """(rows, cols) uint8 states: the truth where anyone sensed a cell, unknown elsewhere."""
    cells = np.where(truth_occupied, np.uint8(OCCUPIED), np.uint8(FREE))
    cells[first_any < 0] = UNKNOWN
    return cells


def pooled_team_map(cells: np.ndarray, state_cells: int) -> np.ndarray:
    """(S, S) uint8 states: ``cells`` pooled to the state's pixel grid (worst cell wins)."""
    rows, cols = cells.shape
    s = state_scale(rows, cols, state_cells)
    n = state_cells * s
    return block_max(to_badness(window(cells, 0, 0, n, n, OCCUPIED)), s) ^ 1


def state_vector(
    first_any: np.ndarray,
    truth_occupied: np.ndarray,
    poses: list[np.ndarray],
    width_m: float,
    height_m: float,
    time_left: float,
    state_cells: int,
) -> np.ndarray:
    """The state (the module docstring)."""
    levels = MAP_LEVELS[pooled_team_map(team_map(first_any, truth_occupied), state_cells)]
    pose_part = [v for p in poses for v in pose_values(p, width_m, height_m)]
    return np.concatenate(
        [levels.reshape(-1).astype(np.float32), np.array([*pose_part, time_left], np.float32)]
    )
