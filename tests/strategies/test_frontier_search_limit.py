"""The whole-map goal search stops where no goal can beat the window's: the same choices."""

from __future__ import annotations

import numpy as np
import pytest

from bullet_search.maps.cells import FREE, OCCUPIED
from bullet_search.maps.occupancy import OccupancyMap
from bullet_search.navigation.planner import Lattice
from bullet_search.strategies.base import RobotView
from bullet_search.strategies.frontier import FrontierAgent, GainFrontierParams

from .helpers import make_context

SHAPE = (240, 300)  # 12 m x 15 m of 5 cm cells


def _view(rng: np.random.Generator) -> RobotView:
    """A map known in a few random free rectangles round the robot, with random boxes."""
    omap = OccupancyMap(SHAPE, 0.05)
    cells = omap.cells
    centre = np.array([rng.integers(60, 180), rng.integers(60, 240)])
    for _ in range(int(rng.integers(2, 7))):
        r0, c0 = centre + rng.integers(-50, 30, 2)
        h, w = rng.integers(20, 90, 2)
        cells[max(r0, 0) : r0 + h, max(c0, 0) : c0 + w] = FREE
    cells[centre[0] - 10 : centre[0] + 10, centre[1] - 10 : centre[1] + 10] = FREE
    for _ in range(int(rng.integers(0, 6))):
        r0, c0 = rng.integers(0, SHAPE[0] - 10), rng.integers(0, SHAPE[1] - 10)
        cells[r0 : r0 + rng.integers(4, 30), c0 : c0 + rng.integers(4, 30)] = OCCUPIED
    cells[centre[0] - 4 : centre[0] + 4, centre[1] - 4 : centre[1] + 4] = FREE
    pose = np.array([(centre[1] + 0.5) * 0.05, (centre[0] + 0.5) * 0.05, rng.uniform(-3, 3)])
    return RobotView(robot_id=0, step=0, pose=pose, map=omap)


@pytest.mark.parametrize("with_preferred", [False, True])
def test_the_limited_search_chooses_what_the_unlimited_one_does(with_preferred):
    ctx = make_context(SHAPE, 1, 500, 10_000)
    params = GainFrontierParams()
    rng = np.random.default_rng(7 if with_preferred else 3)
    limited = 0
    for _ in range(60):
        view = _view(rng)
        agent = FrontierAgent(0, ctx, np.random.default_rng(0), params)
        grid = agent.nav_grid(view)
        preferred = rng.random(grid.shape) < 0.5 if with_preferred else None
        agent.lattice = Lattice(grid.shape)
        seen: list[float] = []
        original = agent._search_limit_m

        def spy(*args, original=original, seen=seen):
            value = original(*args)
            seen.append(value)
            return value

        agent._search_limit_m = spy  # type: ignore[method-assign]
        got = agent._plan_by_gain(view, grid, preferred)
        agent._search_limit_m = lambda *args: float(np.inf)  # type: ignore[method-assign]
        agent.lattice = Lattice(grid.shape)
        want = agent._plan_by_gain(view, grid, preferred)
        limited += sum(np.isfinite(v) for v in seen)
        if want is None:
            assert got is None
            continue
        assert got is not None
        assert got.node == want.node
        assert got.utility == pytest.approx(want.utility, abs=1e-9)
        assert np.array_equal(got.path_m, want.path_m)
    assert limited >= 10  # the bound was in force often enough to matter
