"""Fixtures for the experiment tests: the cluster marker and the test-only strategy hook."""

from __future__ import annotations

import pytest
from sweep_helpers import EXTRA, subprocess_env


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers", "cluster: starts a real Dask scheduler and workers (runs in CI, ~15 s)"
    )


@pytest.fixture
def explode(monkeypatch: pytest.MonkeyPatch) -> None:
    """Register the test-only ``explode`` (fails unless SWEEP_TEST_EXPLODE=0) and ``crash``."""
    monkeypatch.setenv("BULLET_SEARCH_EXTRA_STRATEGIES", EXTRA)
    monkeypatch.setenv("PYTHONPATH", subprocess_env()["PYTHONPATH"])
    monkeypatch.setenv("SWEEP_TEST_EXPLODE", "1")
