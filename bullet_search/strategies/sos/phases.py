"""An SOS robot's phases (``agent.SOSAgent``, paper Algorithm 3) and how many one step chains.

``Phase`` names them; its values are what snapshots, result.json's ``robots[].phase`` and the
``phase_steps`` counters write. The agent's handler table maps each phase but ``START`` (taken
before the table, once) to the method that acts in it.
"""

from __future__ import annotations

from enum import StrEnum


class Phase(StrEnum):
    """Where an SOS robot is in Algorithm 3 (the agent's module docstring)."""

    START = "start"  # no region yet: the initial one is taken at the first step
    BEGIN = "begin"  # a region was assigned: its zigzag starts at the corner nearest the robot
    COVER = "cover"  # the zigzag over X_i (travelling to it while farther than r)
    REMNANTS = "remnants"  # visiting the seeds still unexplored and accessible
    MARGIN = "margin"  # sweeping the margin's pieces before the fresh region
    ROAM = "roam"  # frontier goals (no fresh region fits)
    DONE = "done"  # nothing accessible is left: stand still


WORKING = frozenset({Phase.BEGIN, Phase.COVER, Phase.REMNANTS})  # still on the current region

PHASE_CALLS_PER_ACT = 8
"""Phase handlers one ``SOSAgent.act`` calls at most; past them the robot idles for the step.

A handler that returns no action has changed the phase, and the next phase's handler is called
in the same step: begin -> cover always; cover and remnants, at a region's end, -> remnants (a
seed round), margin, begin (a fresh region) or roam; margin, its pieces done, -> begin. Roam and
done always act. The chain is finite because a fresh region is planned at most once per step
(``Succession``: "again" otherwise, and roaming) and remnant rounds are at most ``seed_rounds``
per region; its longest form, entered in the margin phase, is margin, begin, cover, r1 seed
rounds, margin, begin, cover, r2 seed rounds, roam: 7 + r1 + r2 calls, 11 with the default
``seed_rounds`` = 2. Eight calls complete every chain with at most one empty seed round in the
step; a longer one idles this step and goes on from the phase it reached at the next (the phase
is kept). Measured (grid, sos and sos-plus, world1-3 and open, N = 2 and 8, seeds 0-1, full
tau: 132 360 acts): 99.6 % call one handler, the longest chain was 5 calls, the bound never hit.
"""
