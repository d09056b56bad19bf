"""``StrategyPolicy``: any registered Strategy as a policy over the env.

The env must run that strategy (``parallel_env(..., strategy="ars")``): its coordination phase
then calls the strategy's ``coordinate`` with the strategy's own agents at every meeting, as
the CLI does, and the policy asks those same agents for their actions, each from the
``RobotView`` the tick loop would give it (its pose and its own map, never ground truth). Its
actions are the strategies' native ``FollowPath``/``Idle``, which the env passes through
unchanged. Agents are asked in robot order and frozen robots are not asked, exactly like the
decide phase, so the strategy's shared random generator is drawn in the same order and an
episode driven by a StrategyPolicy is the CLI run of that strategy, result.json for
result.json (timing aside).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from bullet_search.errors import InputError
from bullet_search.strategies.base import Action, Idle


class StrategyPolicy:
    """Actions for (some of) an env's robots from the env's strategy's own agents."""

    def __init__(self, env: Any, agents: Iterable[str] | None = None) -> None:
        base = env.unwrapped
        if base.options.strategy is None:
            raise InputError(
                "StrategyPolicy needs an env that runs the strategy: parallel_env(..., "
                "strategy='ars') (its meetings call the strategy's coordinate)"
            )
        self.env = base
        self.strategy = base.options.strategy
        chosen = list(base.possible_agents if agents is None else agents)
        for agent in chosen:
            if agent not in base.agent_index:
                raise InputError(f"unknown agent {agent!r}; agents are {base.possible_agents}")
        self.agents = sorted(chosen, key=base.agent_index.__getitem__)

    def act(self, agent: str) -> Action:
        """One robot's action now (``Idle(interrupted=True)`` while it stands in a meeting)."""
        view = self.env.robot_view(agent)
        if view is None:
            return Idle(interrupted=True)
        return self.env.simulation.agents[self.env.agent_index[agent]].act(view)

    def __call__(self, observations: dict[str, Any] | None = None) -> dict[str, Action]:
        """Actions of this policy's live agents, in robot order (observations are not needed)."""
        live = set(self.env.agents)
        return {a: self.act(a) for a in self.agents if a in live}
