"""team_metrics by hand: means, population std, union share and the distance total's rounding."""

from __future__ import annotations

import pytest

from bullet_search.simulation.result import RobotMetrics, team_metrics


def test_team_metrics_exact_values():
    robots = [  # the team's figures use coverage_cells, interrupted_pct and distance_m only
        RobotMetrics(0, 0.0, 30, 0.0, 0, 10.0, 0, 1.23456),
        RobotMetrics(1, 0.0, 10, 0.0, 0, 20.0, 0, 2.0),
    ]
    team = team_metrics(robots, union_cells=50, free_cells=200, area_max=100)
    assert team.to_dict() == {
        "coverage_mean_pct": 20.0,
        "coverage_std_pct": 10.0,  # population std (ddof=0): the paper's sustainability
        "interrupted_mean_pct": 15.0,
        "union_cells": 50,
        "union_pct_of_free": 25.0,
        "distance_total_m": 3.2346,  # rounded to 4 digits
    }
    assert team_metrics(robots, 50, 0, 100).union_pct_of_free == pytest.approx(5000.0)
