"""Small worlds and short episodes for the env tests."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from bullet_search.world.loader import world_to_dict
from bullet_search.world.model import Box, Cylinder, StartArea, Wall, World


def small_world(name: str = "envtest") -> World:
    """12 m x 8 m, start area in the middle, four obstacles (3 robots, k = 0.6: τ = 173)."""
    return World(
        name=name,
        width_m=12.0,
        height_m=8.0,
        cell_m=0.05,
        start_area=StartArea((6.0, 4.0), (1.5, 1.5)),
        boxes=(Box((3.0, 5.8), (1.4, 0.8), 0.0), Box((8.8, 2.4), (1.0, 1.6), 0.5)),
        cylinders=(Cylinder((9.5, 6.0), 0.45),),
        walls=(Wall((2.0, 2.5), (4.5, 2.5), 0.1),),
    )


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
