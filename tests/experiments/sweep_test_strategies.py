"""Test-only strategies, loaded through ``BULLET_SEARCH_EXTRA_STRATEGIES`` (registry hook).

``explode`` is the frontier strategy that raises while setting up its robots whenever the
environment variable ``SWEEP_TEST_EXPLODE`` is "1" (the default), so a test can make runs fail
and later, with ``SWEEP_TEST_EXPLODE=0``, succeed on ``--retry-failed``.
"""

from __future__ import annotations

import os

from bullet_search.strategies.base import Agent
from bullet_search.strategies.frontier import FrontierStrategy

EXPLODE_MESSAGE = "injected failure for the sweep tests"


class ExplodingStrategy(FrontierStrategy):
    name = "explode"
    description = "frontier, but raises while making its agents (tests only)"

    def make_agent(self, robot_id: int) -> Agent:
        if os.environ.get("SWEEP_TEST_EXPLODE", "1") == "1":
            raise RuntimeError(EXPLODE_MESSAGE)
        return super().make_agent(robot_id)


class CrashingStrategy(FrontierStrategy):
    """Kills its worker process outright (``os._exit``), as a segfault or OOM kill would."""

    name = "crash"
    description = "kills the process running it (tests only)"

    def make_agent(self, robot_id: int) -> Agent:
        os._exit(3)
