"""A PettingZoo environment over bullet-search's worlds, backends, maps, meetings and metrics.

Needs the optional extra ``pip install bullet-search[env]`` (pettingzoo, gymnasium); nothing
outside this package imports them. ``parallel_env(...)`` returns a ``ParallelEnv`` stepping the
simulator's own tick loop, ``env(...)`` (also ``aec_env``) the same through PettingZoo's
``parallel_to_aec`` and ``raw_env(...)`` without the order-enforcing wrapper (PettingZoo's
module conventions: this package is such a module), and ``StrategyPolicy`` drives it with any
registered strategy. See docs/env.md.
"""

from __future__ import annotations

try:
    import gymnasium  # noqa: F401
    import pettingzoo  # noqa: F401
except ImportError as exc:  # pragma: no cover - depends on the installed extras
    raise ImportError(
        "bullet_search.env needs the optional extra: pip install 'bullet-search[env]'"
    ) from exc

from bullet_search.env.options import EnvOptions
from bullet_search.env.parallel import SearchParallelEnv, aec_env, env, parallel_env, raw_env
from bullet_search.env.policy import StrategyPolicy
from bullet_search.env.rewards import StepCounts

__all__ = [
    "EnvOptions",
    "SearchParallelEnv",
    "StepCounts",
    "StrategyPolicy",
    "aec_env",
    "env",
    "parallel_env",
    "raw_env",
]
