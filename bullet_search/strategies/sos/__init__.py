"""Soft obstacle strategy (SOS), the paper's section III.

Each robot owns a rectangular exploration region whose area is what it can still sense in the
time left (eqs. 7 and 10); at a meeting the leader places fresh regions separated by margins
(eq. 9) away from the group's soft obstacles B = C U Z (eq. 5) and assigns them with the
Hungarian algorithm. Modules: ``regions`` (the pure geometry and formulas), ``margins`` (margin
strips), ``extent`` (the world's edges as known), ``planning`` (masks, soft-aware shortest
paths), ``travel`` (following them), ``coverer`` (the zigzag), ``knowledge`` (the interference
region Z and its counters), ``fresh`` (fresh regions without a meeting, roaming), ``agent`` (one
robot's phases) and ``strategy`` (the strategy object and the leader's plan).

``SOSStrategy`` and ``SOSAgent`` are imported lazily: ``navigation.zigzag`` imports
``sos.regions``, and the agent imports the zigzag.
"""

from __future__ import annotations

from typing import Any

__all__ = ["SOSAgent", "SOSStrategy"]


def __getattr__(name: str) -> Any:
    if name == "SOSStrategy":
        from bullet_search.strategies.sos.strategy import SOSStrategy

        return SOSStrategy
    if name == "SOSAgent":
        from bullet_search.strategies.sos.agent import SOSAgent

        return SOSAgent
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
