"""Helpers for the PyBullet backend tests: tiny worlds built in code, run parameters."""

from __future__ import annotations

import numpy as np

from bullet_search.backends.base import BackendParams
from bullet_search.world.model import Box, Cylinder, StartArea, Wall, World


def make_params(**overrides: object) -> BackendParams:
    """The run defaults: 0.1 s control step, 0.5 m/s, 2 rad/s, r = 1 m, 6 substeps, 144 beams."""
    values: dict[str, object] = dict(
        dt_s=0.1,
        max_speed_mps=0.5,
        max_turn_rps=2.0,
        sensing_range_m=1.0,
        robot_radius_m=0.15,
        physics_substeps=6,
        lidar_beams=144,
    )
    values.update(overrides)
    return BackendParams(**values)  # type: ignore[arg-type]


def make_world(
    width_m: float = 8.0,
    height_m: float = 6.0,
    boxes: tuple[Box, ...] = (),
    cylinders: tuple[Cylinder, ...] = (),
    walls: tuple[Wall, ...] = (),
) -> World:
    """A small world with 5 cm cells; the start area is irrelevant to the backend."""
    return World(
        name="test",
        width_m=width_m,
        height_m=height_m,
        cell_m=0.05,
        start_area=StartArea((1.0, 1.0), (1.0, 1.0)),
        boxes=boxes,
        cylinders=cylinders,
        walls=walls,
    )


def reset(backend: object, world: World, starts: list[tuple[float, float, float]], **kw: object):
    """Reset ``backend`` on ``world`` with robots at ``starts`` and ``make_params(**kw)``."""
    truth = np.zeros(world.shape, dtype=bool)
    backend.reset(world, truth, np.array(starts, dtype=float), make_params(**kw))  # type: ignore[attr-defined]
    return backend
