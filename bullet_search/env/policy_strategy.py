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


_MADE: dict[str, type[Strategy]] = {}


def policy_strategy_class(name: str, meetings: bool) -> type[Strategy]:
    """A policy strategy class registered under ``name`` (the result.json "strategy").

    The class is this module's attribute ``PolicyStrategy_<name>`` (or
    ``SoloPolicyStrategy_<name>``), made again on demand by the module's ``__getattr__``,
    so that an env holding it pickles with the standard pickle too (multiprocessing).
    """
    base: type[PolicyStrategy] = PolicyStrategy if meetings else SoloPolicyStrategy
    cls_name = f"{base.__name__}_{name}"
    made = _MADE.get(cls_name)
    if made is None:
        attrs: dict[str, Any] = {
            "name": name,
            "__doc__": base.__doc__,
            "__module__": __name__,
            "__qualname__": cls_name,
        }
        made = _MADE[cls_name] = type(cls_name, (base,), attrs)
    return made


def __getattr__(attr: str) -> type[Strategy]:
    """``PolicyStrategy_<name>`` / ``SoloPolicyStrategy_<name>``: the class for an unpickler."""
    for prefix, meetings in (("SoloPolicyStrategy_", False), ("PolicyStrategy_", True)):
        if attr.startswith(prefix):
            return policy_strategy_class(attr[len(prefix) :], meetings)
    raise AttributeError(f"module {__name__!r} has no attribute {attr!r}")
