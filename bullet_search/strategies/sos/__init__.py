"""Soft obstacle strategy (SOS), the paper's section III.

Each robot owns a rectangular exploration region whose area is what it can still sense in the
time left (eqs. 7 and 10); at a meeting the leader places fresh regions separated by margins
(eq. 9) away from the group's soft obstacles B = C U Z (eq. 5) and assigns them with the
Hungarian algorithm. Modules: ``formulas`` (eqs. 7, 9, 10), ``region`` (the region type and its
history entry, eq. 8), ``shapes`` (dimensions, the initial region), ``placement`` (the leader's
regions and fresh regions), ``margins`` (margin strips), ``seeds`` (what is left of a region),
``extent`` (the world's edges as known), ``planning`` (masks, soft-aware paths), ``travel``
(following them), ``coverer`` (the zigzag), ``knowledge`` (the interference region Z and its
counters), ``fresh`` (fresh regions without a meeting, roaming), ``params`` (the parameters),
``agent`` (one robot's phases) and ``strategy`` (the strategy object and the leader's plan).
"""

from __future__ import annotations

from bullet_search.strategies.sos.agent import SOSAgent
from bullet_search.strategies.sos.strategy import SOSPlusStrategy, SOSStrategy

__all__ = ["SOSAgent", "SOSPlusStrategy", "SOSStrategy"]
