"""What every part of one SOS robot is built from: ``RobotSetup`` (``SOSStrategy.robot_setup``).

The agent, its ``Succession``, ``FreshPlanner`` and ``Roamer`` take it whole instead of the
same six arguments each.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bullet_search.strategies.base import StrategyContext
from bullet_search.strategies.sos.sos_params import SOSParams


@dataclass(frozen=True)
class RobotSetup:
    """One robot's fixed inputs: who it is, the run, its generator and the parsed parameters."""

    robot_id: int
    ctx: StrategyContext
    rng: np.random.Generator  # the run's one generator (docs/design.md, determinism)
    params: SOSParams
    margin_m: float  # m, eq. 9 (``params.sos_params``)
    separation_m: float  # between two regions: 2m with margin_layout="own", else m
