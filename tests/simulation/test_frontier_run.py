"""The issue's done-when: frontier with 3 robots on world2, both backends, full length.

Each robot's coverage is well above zero and the team union grows over time; the run stops at
τ; nobody leaves the world or stands in an obstacle.
"""

from __future__ import annotations

import numpy as np
import pytest

from bullet_search.config import RunConfig
from bullet_search.simulation.run import run
from bullet_search.world import load_world, rasterize_obstacles


@pytest.mark.parametrize("backend", ["grid", "bullet"])
def test_frontier_world2_full_run(backend):
    result = run(RunConfig(world="world2", strategy="frontier", backend=backend, robots=3))
    assert result.tau == 1421 and result.steps_run == 1421
    assert result.series.coverage_cells.shape == (1422, 3)
    for robot in result.robots:
        assert robot.coverage_pct > 5.0, robot
        assert robot.sensed_cells <= result.area_max_cells * 1.05
    union = result.series.union_cells
    assert np.all(np.diff(union) >= 0)
    assert union[-1] > 3 * union[len(union) // 10] > 0  # keeps growing after the start
    world = load_world("world2")
    occ = rasterize_obstacles(world)
    xy = result.series.poses[:, :, :2].reshape(-1, 2)
    assert (xy[:, 0] >= 0).all() and (xy[:, 0] <= world.width_m).all()
    assert (xy[:, 1] >= 0).all() and (xy[:, 1] <= world.height_m).all()
    rows = np.floor(xy[:, 1] / world.cell_m).astype(int)
    cols = np.floor(xy[:, 0] / world.cell_m).astype(int)
    assert not occ[rows, cols].any()
