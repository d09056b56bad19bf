"""The env's rewards: each robot's new coverage, a team share, a step cost, or a user function.

Built in (docs/env.md, "Rewards"): robot i's reward for a step is

    (1 - w) Δcoverage_i + w Σ_j Δcoverage_j - p (Δsensed_i - Δcoverage_i) - c

with ``team_weight`` w (the team's new cells: the union's increment, since every free cell is
credited to exactly one robot), ``overlap_penalty`` p (the paper's interference, cells the
robot sensed that another robot had covered first) and ``step_cost`` c. A ``reward_fn``
replaces the formula: it receives the step's ``StepCounts`` and returns N numbers.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from bullet_search.env.options import EnvOptions
from bullet_search.simulation.loop import Simulation


@dataclass(frozen=True)
class StepCounts:
    """One step's per-robot counts, what a reward is made of ((N,) arrays; read, do not keep).

    ``coverage_cells``: free cells the robot sensed first of the team this step (its coverage
    increment); ``sensed_cells``: free cells new to the robot itself; ``overlap_cells``: the
    difference (cells another robot had covered already); ``moved_m``: distance driven;
    ``interrupted``: True when the robot stood in a meeting; ``team_coverage_cells``: the sum
    of ``coverage_cells`` (the team's new cells); ``step``: steps run, ``steps_total`` of them.
    """

    coverage_cells: np.ndarray
    sensed_cells: np.ndarray
    overlap_cells: np.ndarray
    moved_m: np.ndarray
    interrupted: np.ndarray
    team_coverage_cells: int
    step: int
    steps_total: int


def formula_rewards(
    coverage_cells: np.ndarray, overlap_cells: np.ndarray, options: EnvOptions
) -> list[float]:
    """The built-in reward of every robot (the module docstring's formula)."""
    w = options.team_weight
    values = coverage_cells.astype(np.float64)
    if w:
        values = (1.0 - w) * values + w * float(coverage_cells.sum())
    if options.overlap_penalty:
        values = values - options.overlap_penalty * overlap_cells
    if options.step_cost:
        values = values - options.step_cost
    return [float(v) for v in values.tolist()]


def user_rewards(fn: Callable[[StepCounts], Any], counts: StepCounts) -> list[float]:
    """``fn(counts)`` checked: N finite numbers (a sequence or an array), else a ValueError."""
    out = fn(counts)
    n = len(counts.coverage_cells)
    try:
        values = [float(v) for v in np.asarray(out, dtype=np.float64).reshape(-1).tolist()]
    except (TypeError, ValueError):
        raise ValueError(f"reward_fn must return {n} numbers, got {out!r}") from None
    if len(values) != n or not all(math.isfinite(v) for v in values):
        raise ValueError(f"reward_fn must return {n} finite numbers, got {out!r}")
    return values


class StepRewards:
    """The rewards of one episode's steps: call ``step()`` after every ``Simulation.step``."""

    def __init__(self, sim: Simulation, options: EnvOptions) -> None:
        self.sim = sim
        self.options = options
        self.coverage = sim.tracker.coverage_cells.copy()
        self.sensed = sim.tracker.sensed_cells.copy()
        self.moved = np.array([r.distance_m for r in sim.robots])
        self.held = np.array([r.interrupted_steps for r in sim.robots])

    def step(self) -> list[float]:
        """Each robot's reward for the step just simulated."""
        sim, opts = self.sim, self.options
        cov, sensed = sim.tracker.coverage_cells, sim.tracker.sensed_cells
        gained = cov - self.coverage
        new_sensed = sensed - self.sensed
        self.coverage, self.sensed = cov.copy(), sensed.copy()
        if opts.reward_fn is None:
            return formula_rewards(gained, new_sensed - gained, opts)
        moved = np.array([r.distance_m for r in sim.robots])
        held = np.array([r.interrupted_steps for r in sim.robots])
        counts = StepCounts(
            coverage_cells=gained,
            sensed_cells=new_sensed,
            overlap_cells=new_sensed - gained,
            moved_m=moved - self.moved,
            interrupted=held > self.held,
            team_coverage_cells=int(gained.sum()),
            step=sim.step_index,
            steps_total=sim.steps_total,
        )
        self.moved, self.held = moved, held
        return user_rewards(opts.reward_fn, counts)
