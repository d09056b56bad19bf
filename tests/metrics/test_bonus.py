"""The lane bonus: the negative parts of slack and shadow, shown apart from the losses."""

from __future__ import annotations

import pytest

from bullet_search import RunConfig, run
from bullet_search.metrics.bonus import split_bonus


def test_negative_buckets_become_the_bonus_and_the_sum_is_kept():
    pct = {"covered": 60.0, "others": 20.0, "shadow": -1.5, "slack": -2.5, "unrun": 24.0}
    losses, bonus = split_bonus(pct)
    assert bonus == 4.0
    assert losses == {"covered": 60.0, "others": 20.0, "shadow": 0.0, "slack": 0.0, "unrun": 24.0}
    assert sum(losses.values()) - bonus == sum(pct.values()) == 100.0
    assert split_bonus({"covered": 90.0, "slack": 10.0}) == ({"covered": 90.0, "slack": 10.0}, 0)


def test_a_grid_robot_gains_at_most_the_lane_cells_its_moves_reveal(tiny_world):
    """A move of the sensing disk's cell by (dx, dy) reveals at most (2r + 1)(|dx| + |dy|) new
    cells, where A(tau) counts 2 gamma r = 2r a step: the bonus is bounded by the moves the run
    made (an axis move: one extra cell; a diagonal one: up to 2r + 2), plus the first disk's few
    cells beyond pi r^2 (and A(tau) is truncated)."""
    import numpy as np

    steps = 40
    config = RunConfig(world="tiny", strategy="frontier", backend="grid", robots=1, steps=steps)
    result = run(config, world=tiny_world)
    robot = result.robots[0]
    losses, bonus = split_bonus(robot.losses.pct)
    assert min(losses.values()) >= 0 and bonus > 0
    assert sum(losses.values()) - bonus == pytest.approx(100.0, abs=1e-3)
    r = config.sensing_range_cells
    cells = np.floor(result.series.poses[:, 0, :2] / tiny_world.cell_m)
    moves = np.abs(np.diff(cells, axis=0)).sum(axis=1)  # |dx| + |dy| of each step, in cells
    revealed_beyond_budget = float(np.sum(np.maximum((2 * r + 1) * moves - 2 * r, 0.0)))
    bonus_cells = bonus / 100.0 * result.area_max_cells
    assert bonus_cells <= revealed_beyond_budget + 10


def test_the_reports_loss_table_shows_the_bonus_apart():
    from bullet_search.experiments.loss_tables import LossGroup, loss_table
    from bullet_search.metrics.losses import BUCKETS

    pct = dict.fromkeys(BUCKETS, 0.0)
    pct.update(covered=60.0, others=40.0, slack=-2.5, unrun=2.5)
    headers, rows = loss_table([LossGroup("grid", "", 2, "sos", "", 3, 6, pct)])
    assert headers == ["backend", "N", "strategy", "runs", "covered", "others", "unrun", "bonus"]
    assert rows == [["grid", "2", "sos", "3", "60.00", "40.00", "2.50", "2.50"]]
