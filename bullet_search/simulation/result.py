"""The outcome of one run: metrics (``result.json``), time series and trajectories."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


def _r(x: float, nd: int = 6) -> float:
    return float(round(float(x), nd))


@dataclass
class Series:
    """Per step (0..steps) and robot: cumulative coverage/sensed cells, pose, interrupted flag."""

    coverage_cells: np.ndarray  # (T+1, N) int
    sensed_cells: np.ndarray  # (T+1, N) int
    poses: np.ndarray  # (T+1, N, 3)
    interrupted: np.ndarray  # (T+1, N) bool (step 0 is never interrupted)
    union_cells: np.ndarray  # (T+1,) int


@dataclass
class Result:
    """Everything a run produced; ``to_dict`` is the content of result.json."""

    config: dict[str, Any]
    world: str
    backend: str
    strategy: str
    tau: int
    steps_run: int
    area_max_cells: int
    free_cells: int
    robots: list[dict[str, Any]]
    team: dict[str, Any]
    meetings: list[dict[str, Any]]
    strategy_outputs: dict[str, Any]
    timing: dict[str, Any]
    series: Series
    extras: dict[str, Any] = field(default_factory=dict)
    coverage_owner: np.ndarray | None = None  # (rows, cols) int16: first robot to sense, -1 none

    def robots_frame(self) -> Any:
        """One row per robot as a pandas DataFrame (needs pandas; ``simulation/frames.py``)."""
        from bullet_search.simulation.frames import robots_frame

        return robots_frame(self)

    def team_frame(self) -> Any:
        """The team's metrics as a one-row pandas DataFrame (needs pandas)."""
        from bullet_search.simulation.frames import team_frame

        return team_frame(self)

    def _repr_html_(self) -> str:
        """The run's table, for a notebook (Jupyter calls this to display a Result)."""
        from bullet_search.simulation.frames import result_html

        return result_html(self)

    def to_dict(self) -> dict[str, Any]:
        return {
            "world": self.world,
            "backend": self.backend,
            "strategy": self.strategy,
            "n_robots": len(self.robots),
            "seed": self.config.get("seed"),
            "tau": self.tau,
            "steps_run": self.steps_run,
            "area_max_cells": self.area_max_cells,
            "free_cells": self.free_cells,
            "robots": self.robots,
            "team": self.team,
            "meetings": self.meetings,
            "strategy_outputs": self.strategy_outputs,
            **self.extras,
            "timing": self.timing,
        }

    @classmethod
    def from_dict(
        cls,
        data: dict[str, Any],
        config: dict[str, Any],
        series: Series,
        coverage_owner: np.ndarray | None = None,
    ) -> Result:
        """The inverse of ``to_dict`` (result.json), given the config, series and explored map
        that are stored beside it. Keys ``to_dict`` does not write itself become ``extras``."""
        return cls(
            config=config,
            world=data["world"],
            backend=data["backend"],
            strategy=data["strategy"],
            tau=data["tau"],
            steps_run=data["steps_run"],
            area_max_cells=data["area_max_cells"],
            free_cells=data["free_cells"],
            robots=data["robots"],
            team=data["team"],
            meetings=data["meetings"],
            strategy_outputs=data["strategy_outputs"],
            timing=data["timing"],
            series=series,
            extras={k: v for k, v in data.items() if k not in RESULT_KEYS},
            coverage_owner=coverage_owner,
        )


RESULT_KEYS = frozenset(
    {
        "world",
        "backend",
        "strategy",
        "n_robots",
        "seed",
        "tau",
        "steps_run",
        "area_max_cells",
        "free_cells",
        "robots",
        "team",
        "meetings",
        "strategy_outputs",
        "timing",
    }
)
"""The keys ``Result.to_dict`` writes itself (everything else in result.json is an extra)."""


def robot_metrics(
    robot_id: int,
    coverage: int,
    sensed: int,
    interrupted_steps: int,
    distance_m: float,
    area_max: int,
    tau: int,
    breakdown: dict[str, int] | None = None,
    explored: int | None = None,
    losses: dict[str, float] | None = None,
) -> dict[str, Any]:
    """One robot's entry of result.json (percentages of A(τ) and of τ).

    ``explored`` (cells, free or occupied, first sensed by this robot) and ``losses`` (A(τ)
    split into buckets, ``metrics/losses.py``) are added when given (docs/metrics.md).
    """
    entry: dict[str, Any] = {
        "id": robot_id,
        "coverage_pct": _r(100.0 * coverage / area_max),
        "coverage_cells": int(coverage),
        "sensed_pct": _r(100.0 * sensed / area_max),
        "sensed_cells": int(sensed),
        "interrupted_pct": _r(100.0 * interrupted_steps / max(tau, 1)),
        "interrupted_steps": int(interrupted_steps),
        "distance_m": _r(distance_m, 4),
    }
    if explored is not None:
        entry["explored_pct"] = _r(100.0 * explored / area_max)
        entry["explored_cells"] = int(explored)
    if breakdown:
        entry["interrupted_breakdown_steps"] = {k: int(v) for k, v in sorted(breakdown.items())}
    if losses is not None:
        entry["losses"] = {
            "cells": {k: _r(v) for k, v in losses.items()},
            "pct": {k: _r(100.0 * v / area_max) for k, v in losses.items()},
        }
    return entry


def team_metrics(
    robots: list[dict[str, Any]], union_cells: int, free_cells: int, area_max: int
) -> dict[str, Any]:
    """Team mean and std (population, ddof=0: the std is the paper's sustainability)."""
    cov = np.array([r["coverage_cells"] for r in robots], dtype=float) * 100.0 / area_max
    inter = np.array([r["interrupted_pct"] for r in robots], dtype=float)
    team: dict[str, Any] = {
        "coverage_mean_pct": _r(cov.mean()),
        "coverage_std_pct": _r(cov.std()),
        "interrupted_mean_pct": _r(inter.mean()),
        "union_cells": int(union_cells),
        "union_pct_of_free": _r(100.0 * union_cells / max(free_cells, 1)),
        "distance_total_m": _r(sum(r["distance_m"] for r in robots), 4),
    }
    if all("explored_cells" in r for r in robots):
        exp = np.array([r["explored_cells"] for r in robots], dtype=float) * 100.0 / area_max
        team["explored_mean_pct"] = _r(exp.mean())
        team["explored_std_pct"] = _r(exp.std())
    if all("losses" in r for r in robots):
        names = list(robots[0]["losses"]["pct"])
        team["losses_mean_pct"] = {
            k: _r(np.mean([r["losses"]["pct"][k] for r in robots])) for k in names
        }
    return team
