"""The outcome of one run: metrics (``result.json``), time series and trajectories."""

from __future__ import annotations

import dataclasses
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


@dataclass(frozen=True)
class RobotLosses:
    """Where one robot's A(τ) went, by bucket (``metrics/losses.py``): cells and % of A(τ)."""

    cells: dict[str, float]
    pct: dict[str, float]

    def to_dict(self) -> dict[str, Any]:
        return {"cells": self.cells, "pct": self.pct}


@dataclass(frozen=True)
class RobotMetrics:
    """One robot's metrics (percentages of A(τ) and of τ); ``to_dict`` is its result.json entry.

    The optional fields (None: not measured) are left out of ``to_dict``; the breakdown of the
    interrupted steps by reason is None when the robot was never interrupted.
    """

    id: int
    coverage_pct: float
    coverage_cells: int
    sensed_pct: float
    sensed_cells: int
    interrupted_pct: float
    interrupted_steps: int
    distance_m: float
    explored_pct: float | None = None
    explored_cells: int | None = None
    interrupted_breakdown_steps: dict[str, int] | None = None
    losses: RobotLosses | None = None

    def to_dict(self) -> dict[str, Any]:
        out = _measured(self)
        if self.losses is not None:  # the last entry
            out["losses"] = self.losses.to_dict()
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> RobotMetrics:
        """The inverse of ``to_dict`` (a robot's entry of result.json)."""
        values = _field_values(cls, data)
        losses = values.pop("losses")
        return cls(
            **values, losses=None if losses is None else RobotLosses(losses["cells"], losses["pct"])
        )


@dataclass(frozen=True)
class TeamMetrics:
    """The team's metrics (``team_metrics``); ``to_dict`` is result.json's ``team``.

    The optional fields (None: some robot lacks the measure) are left out of ``to_dict``.
    """

    coverage_mean_pct: float
    coverage_std_pct: float
    interrupted_mean_pct: float
    union_cells: int
    union_pct_of_free: float
    distance_total_m: float
    explored_mean_pct: float | None = None
    explored_std_pct: float | None = None
    losses_mean_pct: dict[str, float] | None = None

    def to_dict(self) -> dict[str, Any]:
        return _measured(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> TeamMetrics:
        """The inverse of ``to_dict`` (result.json's ``team``)."""
        return cls(**_field_values(cls, data))


def _measured(record: Any) -> dict[str, Any]:
    """A record's fields that are not None (not measured), in the order they are declared."""
    values = ((f.name, getattr(record, f.name)) for f in dataclasses.fields(record))
    return {name: value for name, value in values if value is not None}


def _field_values(cls: Any, data: dict[str, Any]) -> dict[str, Any]:
    """``data``'s value (or None) for each field of the record type ``cls``."""
    return {f.name: data.get(f.name) for f in dataclasses.fields(cls)}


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
    robots: list[RobotMetrics]
    team: TeamMetrics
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
            "robots": [r.to_dict() for r in self.robots],
            "team": self.team.to_dict(),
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
            robots=[RobotMetrics.from_dict(r) for r in data["robots"]],
            team=TeamMetrics.from_dict(data["team"]),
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
) -> RobotMetrics:
    """One robot's metrics, its entry of result.json (percentages of A(τ) and of τ).

    ``explored`` (cells, free or occupied, first sensed by this robot) and ``losses`` (A(τ)
    split into buckets, ``metrics/losses.py``) are added when given (docs/metrics.md).
    """
    return RobotMetrics(
        id=robot_id,
        coverage_pct=_r(100.0 * coverage / area_max),
        coverage_cells=int(coverage),
        sensed_pct=_r(100.0 * sensed / area_max),
        sensed_cells=int(sensed),
        interrupted_pct=_r(100.0 * interrupted_steps / max(tau, 1)),
        interrupted_steps=int(interrupted_steps),
        distance_m=_r(distance_m, 4),
        explored_pct=None if explored is None else _r(100.0 * explored / area_max),
        explored_cells=None if explored is None else int(explored),
        interrupted_breakdown_steps=(
            {k: int(v) for k, v in sorted(breakdown.items())} if breakdown else None
        ),
        losses=None
        if losses is None
        else RobotLosses(
            cells={k: _r(v) for k, v in losses.items()},
            pct={k: _r(100.0 * v / area_max) for k, v in losses.items()},
        ),
    )


def team_metrics(
    robots: list[RobotMetrics], union_cells: int, free_cells: int, area_max: int
) -> TeamMetrics:
    """Team mean and std (population, ddof=0: the std is the paper's sustainability)."""
    cov = np.array([r.coverage_cells for r in robots], dtype=float) * 100.0 / area_max
    inter = np.array([r.interrupted_pct for r in robots], dtype=float)
    explored = [r.explored_cells for r in robots]
    exp_mean = exp_std = None
    if all(e is not None for e in explored):
        exp = np.array(explored, dtype=float) * 100.0 / area_max
        exp_mean, exp_std = _r(exp.mean()), _r(exp.std())
    split = [r.losses for r in robots]
    losses_mean = None
    if all(s is not None for s in split):
        pcts = [s.pct for s in split if s is not None]
        losses_mean = {k: _r(float(np.mean([p[k] for p in pcts]))) for k in pcts[0]}
    return TeamMetrics(
        coverage_mean_pct=_r(cov.mean()),
        coverage_std_pct=_r(cov.std()),
        interrupted_mean_pct=_r(inter.mean()),
        union_cells=int(union_cells),
        union_pct_of_free=_r(100.0 * union_cells / max(free_cells, 1)),
        distance_total_m=_r(sum(r.distance_m for r in robots), 4),
        explored_mean_pct=exp_mean,
        explored_std_pct=exp_std,
        losses_mean_pct=losses_mean,
    )
