"""On the bullet backend wheeled robots do not drive into one another (avoidance module).

Without the filter, the first 400 steps of 8 PRS robots on world2 (seed 0) had robots within
2 r + 5 mm of another in 549 robot-steps, down to 0.167 m between centres (bodies pressed
into each other), and 8 frontier robots in 202 of their first 200 x 8 robot-steps.
"""

from __future__ import annotations

import numpy as np
import pytest

from bullet_search.config import RunConfig
from bullet_search.simulation.run import run

pytest.importorskip("pybullet")

RADIUS_M = 0.15


@pytest.mark.parametrize(("strategy", "steps"), [("prs", 400), ("frontier", 200)])
def test_eight_robots_never_touch(strategy: str, steps: int) -> None:
    res = run(RunConfig(world="world2", strategy=strategy, robots=8, seed=0, steps=steps))
    xy = res.series.poses[:, :, :2]
    gap = np.hypot(*(xy[:, :, None, :] - xy[:, None, :, :]).transpose(3, 0, 1, 2))
    gap[:, np.arange(8), np.arange(8)] = np.inf
    assert gap.min() >= 2 * RADIUS_M + 0.005  # never touching, at every step of the series


def test_the_time_robots_give_way_is_booked_as_yielding() -> None:
    res = run(RunConfig(world="world2", strategy="prs", robots=8, seed=0, steps=400)).to_dict()
    robots = res["robots"]
    yielding = [r["losses"]["cells"]["yielding"] for r in robots]
    assert min(yielding) >= 0.0 and sum(yielding) > 0.0  # PRS robots meet and part in a crowd
    for r in robots:  # and the books still add up to A(τ)
        # result.json rounds each bucket to 1e-6 cells
        assert sum(r["losses"]["cells"].values()) == pytest.approx(res["area_max_cells"], abs=1e-4)
