"""Shared fixtures: tiny worlds built in code, so tests need no world files and run fast."""

from __future__ import annotations

import pytest

from bullet_search.world.model import Box, Cylinder, StartArea, World


def make_tiny_world(name: str = "tiny") -> World:
    """8 m x 6 m with a yawed box and a cylinder; start area in the lower-left."""
    return World(
        name=name,
        width_m=8.0,
        height_m=6.0,
        cell_m=0.05,
        start_area=StartArea((1.5, 1.5), (1.5, 1.5)),
        boxes=(Box((4.0, 3.0), (1.0, 2.0), 0.3),),
        cylinders=(Cylinder((6.5, 4.5), 0.4),),
    )


@pytest.fixture
def tiny_world() -> World:
    return make_tiny_world()
