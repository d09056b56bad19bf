"""Soft obstacle strategy (SOS), the paper's section III.

Each robot owns a rectangular exploration region whose area is what it can still sense in the
time left (eqs. 7 and 10); at a meeting the leader places fresh regions separated by margins
(eq. 9) away from the group's soft obstacles B = C U Z (eq. 5) and assigns them with the
Hungarian algorithm. Its modules:

- the paper's formulas and types: ``formulas`` (eqs. 7, 9, 10), ``region`` (the region type and
  its history entry, eq. 8), ``shapes`` (dimensions, the initial region), ``sos_params`` (the
  parameters);
- placing regions: ``placement`` (the leader's regions and fresh regions), ``candidates``
  (candidate regions around an anchor, scored and picked), ``margins`` (margin strips),
  ``extent`` (the world's edges as known);
- what a robot knows and plans on: ``knowledge`` (the interference region Z and its counters),
  ``planning`` (masks, soft-aware paths);
- driving: ``travel`` (following paths to a goal), ``travel_sides`` (which way round an
  obstacle), ``dijkstra_travel`` (the variant ``travel="dijkstra"``), ``coverer`` (the zigzag),
  ``drive`` (a region's zigzag or a margin strip's, step by step), ``watch`` (the progress
  watch: re-plan, give up a target);
- after a region: ``seeds`` (what is left of it), ``remnants`` (which remnant seeds to visit),
  ``succession`` (remnants, a fresh region or roaming), ``fresh`` (fresh regions without a
  meeting, roaming);
- the whole: ``phases`` (the ``Phase`` enum a robot moves through), ``robot_setup`` (what
  each part of one robot is built from), ``agent`` (one robot's phases, by a handler table)
  and ``strategy`` (the strategy object and the leader's plan).
"""

from __future__ import annotations

from bullet_search.strategies.sos.agent import SOSAgent
from bullet_search.strategies.sos.strategy import SOSPlusStrategy, SOSStrategy

__all__ = ["SOSAgent", "SOSPlusStrategy", "SOSStrategy"]
