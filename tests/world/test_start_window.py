"""Start poses are chosen from the lattice's central window, exactly as from the whole lattice."""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest

from bullet_search.world.model import StartArea, World
from bullet_search.world.start import START_SPACING_M, _central_indices, start_poses


def _nearest(xs: np.ndarray, ys: np.ndarray, n: int, cx: float, cy: float) -> np.ndarray:
    gx, gy = np.meshgrid(xs, ys)
    p = np.column_stack([gx.ravel(), gy.ravel()])
    d = np.hypot(p[:, 0] - cx, p[:, 1] - cy)
    return p[np.lexsort((p[:, 0], p[:, 1], np.round(d, 9)))[:n]]


@pytest.mark.parametrize("seed", range(4))
def test_the_central_window_holds_the_n_nearest_lattice_points(seed):
    rng = np.random.default_rng(seed)
    for _ in range(300):
        nx, ny = (int(v) for v in rng.integers(1, 50, 2))
        n = int(rng.integers(1, nx * ny + 1))
        cx, cy = rng.uniform(-5.0, 30.0, 2)
        full_x = cx + (np.arange(nx) - (nx - 1) / 2.0) * START_SPACING_M
        full_y = cy + (np.arange(ny) - (ny - 1) / 2.0) * START_SPACING_M
        win_x = cx + (_central_indices(nx, n) - (nx - 1) / 2.0) * START_SPACING_M
        win_y = cy + (_central_indices(ny, n) - (ny - 1) / 2.0) * START_SPACING_M
        full = _nearest(full_x, full_y, n, cx, cy)
        assert np.array_equal(full, _nearest(win_x, win_y, n, cx, cy))


def test_a_start_area_of_a_thousand_kilometres_costs_what_a_small_one_does():
    side_m = 1e9
    world = World(
        name="huge",
        width_m=side_m,
        height_m=side_m,
        cell_m=1e8,
        start_area=StartArea(center_m=(side_m / 2, side_m / 2), size_m=(2e8, 2e8)),
    )
    tracemalloc.start()
    poses = start_poses(world, 8)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert peak < 1_000_000  # bytes: the whole lattice would be 4e8 x 4e8 points
    spacing = np.hypot(*(poses[1, :2] - poses[0, :2]))
    assert spacing == pytest.approx(START_SPACING_M)
