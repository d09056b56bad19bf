"""Small worlds and short episodes for the env tests."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from bullet_search.testing.conformance import conformance_world
from bullet_search.world.model import World
from bullet_search.world.writer import world_to_dict


def small_world(name: str = "envtest") -> World:
    """The conformance kit's 12 m x 8 m world (3 robots, k = 0.6: τ = 173)."""
    return conformance_world(name)


def write_world(world: World, folder: Path) -> Path:
    """The world as a YAML file the CLI loads (``--world PATH``)."""
    path = folder / f"{world.name}.yaml"
    path.write_text(yaml.safe_dump(world_to_dict(world), sort_keys=False))
    return path


def rollout(env: Any, policy: Any, seed: int | None = None) -> list[tuple]:
    """Run one episode; return (observations, rewards, terminations, truncations, infos)."""
    out = []
    obs, infos = env.reset(seed=seed)
    out.append((obs, {}, {}, {}, infos))
    while env.agents:
        obs, rew, term, trunc, infos = env.step(policy(obs))
        out.append((obs, rew, term, trunc, infos))
    return out
