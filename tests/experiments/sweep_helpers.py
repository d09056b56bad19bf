"""Helpers shared by the experiment tests: tiny sweep options, child environments, payloads."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from bullet_search.config import RunConfig
from bullet_search.experiments.codec import config_hash, encode_series
from bullet_search.experiments.store import Store
from bullet_search.simulation.result import Series, robot_metrics, team_metrics

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
EXTRA = "sweep_test_strategies:ExplodingStrategy,sweep_test_strategies:CrashingStrategy"
TINY = ["--steps", "4", "--k", "0.05", "--log-level", "warning"]  # no progress; the result line
"""Options that make every run of a test sweep take a fraction of a second on the grid."""


def subprocess_env(**extra: str) -> dict[str, str]:
    """Environment for a child process: the test strategies importable, the hook set."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(HERE), str(REPO)] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else [])
    )
    env["BULLET_SEARCH_EXTRA_STRATEGIES"] = EXTRA
    env.update(extra)
    return env


def fake_payload(
    config: RunConfig,
    coverage_pct: list[float],
    interrupted_pct: list[float] | None = None,
    tau: int = 100,
) -> dict[str, Any]:
    """An ok payload with chosen per-robot coverage (% of A(τ)), as a worker would return."""
    area = 10_000
    n = len(coverage_pct)
    interrupted_pct = interrupted_pct or [0.0] * n
    robots = [
        robot_metrics(
            i, round(c * area / 100), round(c * area / 100), round(p * tau / 100), 1.0, area, tau
        )
        for i, (c, p) in enumerate(zip(coverage_pct, interrupted_pct, strict=True))
    ]
    steps = 3
    series = Series(
        np.zeros((steps + 1, n), np.int64),
        np.zeros((steps + 1, n), np.int64),
        np.zeros((steps + 1, n, 3)),
        np.zeros((steps + 1, n), bool),
        np.zeros(steps + 1, np.int64),
    )
    result = {
        "world": config.world,
        "backend": config.backend,
        "strategy": config.strategy,
        "n_robots": n,
        "seed": config.seed,
        "tau": tau,
        "steps_run": steps,
        "area_max_cells": area,
        "free_cells": 50_000,
        "robots": [r.to_dict() for r in robots],
        "team": team_metrics(robots, 1000, 50_000, area).to_dict(),
        "meetings": [],
        "strategy_outputs": {},
        "timing": {"wall_s": 0.01},
    }
    return {
        "config": config.to_dict(),
        "status": "ok",
        "error": None,
        "result": result,
        "series": encode_series(series),
        "explored": None,
        "started_at": "2026-01-01T00:00:00.000000+00:00",
        "finished_at": "2026-01-01T00:00:01.000000+00:00",
        "wall_s": 1.0,
        "host": "test",
        "pid": 1,
        "versions": {"bullet_search": "test"},
    }


COVERAGE = {  # (N, strategy) -> per-run robot coverages, chosen so the paper's claims hold
    (2, "sos"): [[88.0, 87.0], [86.0, 89.0]],
    (2, "ars"): [[80.0, 72.0], [79.0, 77.0]],
    (2, "prs"): [[50.0, 51.0], [50.5, 50.5]],
}


def fake_store(path: Path, backend: str = "grid", coverage: dict = COVERAGE) -> None:
    """A store of fake ok runs on world1 with the given per-robot coverages."""
    with Store.open(path) as store:
        for (n, strategy), runs in coverage.items():
            for seed, cov in enumerate(runs):
                config = RunConfig(
                    world="world1", strategy=strategy, robots=n, seed=seed, backend=backend
                )
                store.record(config_hash(config), fake_payload(config, cov, [10.0] * n))
