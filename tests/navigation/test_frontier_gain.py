"""Frontier goals by information gain (navigation/frontier_cells.py) on known geometry."""

from __future__ import annotations

import numpy as np
import pytest

from bullet_search.config import RunConfig
from bullet_search.maps.cells import FREE, UNKNOWN
from bullet_search.navigation.frontier_cells import (
    choose_by_gain,
    frontier_mask,
    gain_candidates,
    information_gain,
)
from bullet_search.navigation.planner import NavGrid, shortest_paths
from bullet_search.simulation.run import run
from bullet_search.world.model import StartArea, World

CELL = 0.05
BLOCK = 4


def _grid(known_cols: int, shape=(80, 160)) -> NavGrid:
    """A map whose west ``known_cols`` cells are known free, the rest unknown."""
    cells = np.full(shape, UNKNOWN, dtype=np.uint8)
    cells[:, :known_cols] = FREE
    return NavGrid.from_map(cells, CELL, BLOCK)


def test_information_gain_counts_unknown_cells_within_r():
    grid = _grid(0)  # all unknown: deep inside, a full disk of blocks x 16 cells
    gain = information_gain(grid, 1.0)  # r = 1 m = 5 blocks
    disk_blocks = sum(1 for a in range(-5, 6) for b in range(-5, 6) if a * a + b * b <= 25)
    assert gain[10, 20] == pytest.approx(disk_blocks * BLOCK * BLOCK)
    assert gain[0, 20] < gain[10, 20]  # the world's edge: nothing to gain beyond it
    half = _grid(80)  # west half known: a block on the boundary sees about half a disk
    g = information_gain(half, 1.0)
    assert g[10, 20] < 0.6 * gain[10, 20] and g[10, 20] > 0.4 * gain[10, 20]
    assert g[10, 5] == 0.0


def test_candidates_reach_about_r_into_the_unknown():
    grid = _grid(80)  # known columns 0..79 = blocks 0..19
    cand = gain_candidates(grid, frontier_mask(grid), 1.0)
    cols = np.flatnonzero(cand[10])
    assert cols.min() == 19  # the frontier block
    assert cols.max() == 24  # unknown blocks 20..24: 1..5 blocks (up to r) from a known one


def test_choose_by_gain_drives_into_the_unknown_not_along_its_edge():
    grid = _grid(80)
    start = np.array([3.7, 2.0, 0.0])  # near the frontier, facing the unknown
    paths = shortest_paths(grid, start[:2])
    gain = information_gain(grid, 1.0)
    cand = gain_candidates(grid, frontier_mask(grid), 1.0)
    choice = choose_by_gain(paths, cand, gain, 2 * 20 / CELL, None, start, 0.0)
    assert choice is not None
    assert choice.goal_m[0] > 4.0  # a goal inside the unknown, past the frontier at x = 4 m
    # a heavier path cost picks a nearer goal; an empty candidate set picks none
    near = choose_by_gain(paths, cand, gain, 50 * 2 * 20 / CELL, None, start, 0.0)
    assert near is not None and near.distance_m < choice.distance_m
    assert choose_by_gain(paths, np.zeros_like(cand), gain, 800.0) is None


def test_ars_gain_variant_covers_more_than_periodic_nearest_frontier_in_an_open_room():
    world = World(
        name="room",
        width_m=8.0,
        height_m=6.0,
        cell_m=CELL,
        start_area=StartArea((4.0, 3.0), (1.0, 1.0)),
    )
    base = RunConfig(world="room", strategy="ars", robots=2, backend="grid", seed=1)
    gain_variant = {"selection": "gain", "replan": "periodic", "replan_steps": 4}
    gain = run(base.replace(strategy_params=gain_variant), world=world).team.coverage_mean_pct
    periodic = {"selection": "nearest", "replan": "periodic", "replan_steps": 30}
    nearest = run(base.replace(strategy_params=periodic), world=world).team.coverage_mean_pct
    assert gain > nearest + 5.0
