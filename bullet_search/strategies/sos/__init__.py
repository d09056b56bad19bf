"""Soft obstacle strategy (SOS), the paper's section III.

Each robot owns a rectangular exploration region whose area is what it can still sense in the
time left (eqs. 7 and 10); at a meeting the leader places fresh regions separated by margins
(eq. 9) away from the group's soft obstacles B = C U Z (eq. 5) and assigns them with the
Hungarian algorithm. ``regions`` holds the pure geometry of all that, ``margins`` the margin
strips, ``planning`` the robot's masks and travel paths, ``agent`` one robot's phases (travel,
zigzag, seeds, margin, fresh region), ``strategy`` the strategy object and the leader's plan.
"""

from bullet_search.strategies.sos.agent import SOSAgent
from bullet_search.strategies.sos.strategy import SOSStrategy

__all__ = ["SOSAgent", "SOSStrategy"]
