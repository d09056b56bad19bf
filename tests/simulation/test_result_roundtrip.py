"""``Result.from_dict`` is the inverse of ``Result.to_dict`` (the store rebuilds results)."""

from __future__ import annotations

import numpy as np

from bullet_search.config import RunConfig
from bullet_search.simulation.result import RESULT_KEYS, Result, RobotMetrics, robot_metrics
from bullet_search.simulation.run import run


def test_round_trip(tiny_world):
    result = run(RunConfig(strategy="ars", backend="grid", robots=2, steps=20), world=tiny_world)
    result.extras["note"] = {"kept": True}
    data = result.to_dict()
    back = Result.from_dict(data, result.config, result.series, result.coverage_owner)
    assert back.to_dict() == data
    assert back.robots == result.robots and back.team == result.team  # the typed records
    assert back.extras == result.extras and back.extras["note"] == {"kept": True}
    assert back.series is result.series
    np.testing.assert_array_equal(back.coverage_owner, result.coverage_owner)
    assert set(data) - RESULT_KEYS == set(result.extras)


def test_a_robots_entry_keeps_result_json_order_and_leaves_out_what_was_not_measured():
    full = robot_metrics(0, 25, 40, 3, 1.5, 100, 10, {"meeting": 3}, 30, {"covered": 25.0})
    assert list(full.to_dict()) == [
        "id",
        "coverage_pct",
        "coverage_cells",
        "sensed_pct",
        "sensed_cells",
        "interrupted_pct",
        "interrupted_steps",
        "distance_m",
        "explored_pct",
        "explored_cells",
        "interrupted_breakdown_steps",
        "losses",
    ]
    assert full.to_dict()["losses"] == {"cells": {"covered": 25.0}, "pct": {"covered": 25.0}}
    assert RobotMetrics.from_dict(full.to_dict()) == full
    bare = robot_metrics(1, 25, 40, 0, 1.5, 100, 10, {})  # never interrupted: no breakdown
    assert len(bare.to_dict()) == 8 and bare.explored_cells is None and bare.losses is None
