"""The strategy a Simulation runs when a learned policy, not a Strategy, decides.

Its agents never decide (the env supplies every action through ``Simulation.step``); with
meetings on it declares ``coordinates = True``, so the simulation's own coordination phase
detects meetings, elects the leader, fuses the maps and histories and holds the members for ΔT
steps exactly as for ARS or PRS (the paper's Algorithms 1 and 2) — it only plans nothing.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from bullet_search.strategies.base import Action, Agent, RobotView, Strategy
from bullet_search.strategies.params import StrategyParams


@dataclass(frozen=True)
class PolicyParams(StrategyParams):
    """A learned policy's run takes no strategy parameters (any key is an InputError)."""


class PolicyAgent(Agent):
    """A robot whose actions come from outside: asked to decide, it names the mistake."""

    def act(self, view: RobotView) -> Action:
        raise ValueError(
            f"robot_{self.robot_id} got no action at step {view.step}: without strategy= "
            "every live agent needs one"
        )


class PolicyStrategy(Strategy):
    """Learned-policy runs with meetings: the shared machinery fuses maps, nobody plans."""

    name = "policy"
    coordinates = True
    description = "actions from a learned policy (bullet_search.env); meetings fuse maps"
    params_type = PolicyParams

    def make_agent(self, robot_id: int) -> Agent:
        return PolicyAgent(robot_id, self.ctx, self.rng)


class SoloPolicyStrategy(PolicyStrategy):
    """Learned-policy runs without meetings: robots never coordinate."""

    coordinates = False
    description = "actions from a learned policy (bullet_search.env); no meetings"


def policy_strategy_class(name: str, meetings: bool) -> type[Strategy]:
    """A policy strategy class registered under ``name`` (the result.json "strategy")."""
    base: type[PolicyStrategy] = PolicyStrategy if meetings else SoloPolicyStrategy
    attrs: dict[str, Any] = {"name": name, "__doc__": base.__doc__}
    return type(f"{base.__name__}_{name}", (base,), attrs)
