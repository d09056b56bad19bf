"""Worlds: validated geometry loaded from YAML, rasterised onto the grid (worlds/README.md)."""

from bullet_search.world.loader import list_worlds, load_world
from bullet_search.world.model import World
from bullet_search.world.raster import rasterize_obstacles
from bullet_search.world.start import start_poses

__all__ = ["World", "list_worlds", "load_world", "rasterize_obstacles", "start_poses"]
