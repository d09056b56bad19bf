"""Shared fixtures for the world tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from bullet_search.world.loader import load_world
from bullet_search.world.model import World

HERE = Path(__file__).resolve().parent


@pytest.fixture
def minimal_world() -> World:
    """A small valid world: one box, one cylinder, one wall, a central start area."""
    return load_world(HERE / "minimal_valid.yaml")
