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
