"""A ``World`` as a dict in the world-file schema (worlds/README.md), for writing files.

``world_to_dict`` is the inverse of ``loader.world_from_dict``: reading its output back gives
the same world (``tests/world/test_world_generate.py``). ``worlds generate`` writes its worlds
through it.
"""

from __future__ import annotations

import math
from typing import Any

from bullet_search.world.model import World


def _pair_out(pair: tuple[float, float]) -> list[float]:
    return [float(pair[0]), float(pair[1])]


def world_to_dict(world: World) -> dict[str, Any]:
    """The world as a dict in the file schema; ``world_from_dict`` reads it back unchanged."""
    out: dict[str, Any] = {}
    for key, value in _world_dict(world).items():
        out[key] = value
        if key == "start_area" and world.start_zone is not None:  # beside it, as worlds/*.yaml
            zone = world.start_zone
            out["start_zone"] = {
                "center_m": _pair_out(zone.center_m),
                "size_m": _pair_out(zone.size_m),
            }
    return out


def _world_dict(world: World) -> dict[str, Any]:
    return {
        "name": world.name,
        "description": world.description,
        "size_m": [float(world.width_m), float(world.height_m)],
        "cell_m": float(world.cell_m),
        "boundary_wall": {"thickness_m": float(world.boundary_wall_thickness_m)},
        "obstacle_height_m": float(world.obstacle_height_m),
        "start_area": {
            "center_m": _pair_out(world.start_area.center_m),
            "size_m": _pair_out(world.start_area.size_m),
        },
        "boxes": [
            {
                "center_m": _pair_out(b.center_m),
                "size_m": _pair_out(b.size_m),
                "yaw_deg": round(math.degrees(b.yaw_rad), 9),
            }
            for b in world.boxes
        ],
        "cylinders": [
            {"center_m": _pair_out(c.center_m), "radius_m": float(c.radius_m)}
            for c in world.cylinders
        ],
        "walls": [
            {
                "from_m": _pair_out(w.start_m),
                "to_m": _pair_out(w.end_m),
                "thickness_m": float(w.thickness_m),
            }
            for w in world.walls
        ],
    }
