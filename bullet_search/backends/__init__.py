"""Backends: the only code that differs between the physics world and the gridworld.

Backends are chosen by name through ``BACKENDS`` (like the strategies' registry); each
declares what it can do (``BackendCapabilities``). pybullet is imported only for "bullet".
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

from bullet_search.backends.base import (
    BACKEND_OPTIONS,
    Backend,
    BackendCapabilities,
    BackendParams,
    Camera,
    Footprint,
)
from bullet_search.config import BACKENDS, did_you_mean
from bullet_search.errors import InputError


def backend_class(name: str) -> Any:
    """The backend class registered as ``name`` (imported on first use)."""
    if name not in BACKENDS:
        raise InputError(
            f"unknown backend '{name}'{did_you_mean(name, tuple(BACKENDS))}; "
            f"choose from {', '.join(BACKENDS)}"
        )
    module, _, attr = BACKENDS[name].partition(":")
    return getattr(import_module(module), attr)


def make_backend(name: str, gui: bool = False) -> Backend:
    """A fresh backend by name ("bullet" or "grid"); pybullet is imported only for "bullet"."""
    cls = backend_class(name)
    backend: Backend = cls(gui=True) if gui and name == "bullet" else cls()  # grid: no window
    return backend


def has_camera(name: str) -> bool:
    """Whether backend ``name`` declares a camera (decides a video's layout before a run)."""
    return bool(backend_class(name).has_camera)


def reads_option(name: str, option: str) -> bool:
    """Whether backend ``name`` reads the backend-specific RunConfig field ``option``."""
    return option in backend_class(name).config_options


def sensing_slack_cells(name: str) -> float:
    """How far (cells) beyond the sensing range backend ``name`` may mark cells as sensed."""
    return float(backend_class(name).sensing_slack_cells)


def check_gui(name: str) -> None:
    """Raise InputError unless backend ``name`` can open its own window here (--gui)."""
    if name != "bullet":
        raise InputError("--gui needs the bullet backend")
    from bullet_search.backends.bullet.display import check_gui_display

    check_gui_display()


__all__ = [
    "BACKENDS",
    "BACKEND_OPTIONS",
    "Backend",
    "BackendCapabilities",
    "BackendParams",
    "Camera",
    "Footprint",
    "backend_class",
    "check_gui",
    "has_camera",
    "make_backend",
    "reads_option",
    "sensing_slack_cells",
]
