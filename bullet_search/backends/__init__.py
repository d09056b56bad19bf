"""Backends: the only code that differs between the physics world and the gridworld."""

from __future__ import annotations

from bullet_search.backends.base import Backend, BackendParams, Footprint


def make_backend(name: str, gui: bool = False) -> Backend:
    """A fresh backend by name ("bullet" or "grid"); pybullet is imported only for "bullet"."""
    if name == "grid":
        from bullet_search.backends.grid import GridBackend

        return GridBackend()
    if name == "bullet":
        from bullet_search.backends.bullet import BulletBackend

        return BulletBackend(gui=gui) if gui else BulletBackend()
    raise ValueError(f"unknown backend {name!r}")


__all__ = ["Backend", "BackendParams", "Footprint", "make_backend"]
