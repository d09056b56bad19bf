"""Fixtures for the PyBullet backend tests."""

from __future__ import annotations

from collections.abc import Iterator

import pytest


@pytest.fixture
def backend() -> Iterator[object]:
    """A BulletBackend that is closed after the test."""
    from bullet_search.backends.bullet import BulletBackend

    b = BulletBackend()
    yield b
    b.close()
