"""Which way round an obstacle an SOS robot travels: Distance Bug's sides, kept per goal.

``TravelSides.shortest`` runs Distance Bug (``navigation/soft_bug.py: soft_aware_path``, B =
C U Z crossed only when trapped) with its own choice of side and, when that path is long, with
each fixed side, and takes the shortest; on a re-plan for the same goal it keeps the side it
gave before unless another is clearly shorter (``KEEP_SIDE_FACTOR``, ``KEEP_SIDE_SLACK_M``).
``sos/travel.py``'s ``Navigator`` holds one per robot.
"""

from __future__ import annotations

import math

import numpy as np

from bullet_search.navigation.distance_bug import BugResult, Side, distance_bug_path
from bullet_search.navigation.soft_bug import release_components, soft_aware_path

TRAVEL_SIDES: tuple[Side, ...] = ("auto", "left", "right")  # Distance Bug runs per travel plan
KEEP_SIDE_FACTOR = 1.25  # a re-plan keeps the goal's side unless another is this much shorter
KEEP_SIDE_SLACK_M = 2.0  # ... and by this many metres more
NEAR_STRAIGHT_FACTOR = 1.5  # the first side's path this close to the straight line: taken
NEAR_STRAIGHT_M = 2.0


class TravelSides:
    """The side each travel goal was given (module docstring)."""

    def __init__(self, cell_m: float, limit_steps: int) -> None:
        self.cell_m = cell_m
        self.limit_steps = limit_steps  # ``travel_bug_steps``: cell moves before trapped
        self.last: tuple[np.ndarray, Side] | None = None  # the goal and the side it was given

    def shortest(
        self, start: np.ndarray, goal: np.ndarray, clear: np.ndarray, soft: np.ndarray
    ) -> BugResult | None:
        """Distance Bug with each following rule of ``TRAVEL_SIDES``; the shortest that
        reaches the goal without crossing B (else the shortest that crosses it), and on a
        re-plan for the same goal the side it had unless another is clearly shorter.

        Distance Bug's own choice of side (``"auto"``: a short lookahead at each hit) can send
        a robot the long way round a wall, and a re-plan from a few metres on can choose the
        other way: on world3, N = 2, seed 3 a robot on its way to a remnant 10 m off turned
        back at 8 m, drove 9 m back towards a path round the world and turned again, 360
        steps re-sensing its own cells. The paper says how the robot travels (Distance Bug
        round obstacles and B) but not which side it follows.
        """
        results: dict[Side, BugResult] = {}
        limit = self.limit_steps
        kept_side: Side | None = None
        if self.last is not None and np.array_equal(self.last[0], goal):
            kept_side = self.last[1]
        first = soft_aware_path(
            start, goal, clear, soft, self.cell_m, limit, outside_blocked=True, side="auto"
        )
        if not first.reached:
            return None
        results["auto"] = first
        straight = float(np.hypot(*(goal - start)))
        if not first.crossed_soft and first.length_m > (
            NEAR_STRAIGHT_FACTOR * straight + NEAR_STRAIGHT_M
        ):
            # a long way round: each fixed side too, avoiding B, traced only as far as it could
            # be kept (every cell move is at least a cell long), so its cost stays bounded.
            # A trace is also given up once it is longer than it could be and still be taken
            # (same choice, less work): the goal's kept side up to cap_m (kept within
            # KEEP_SIDE_FACTOR x best + slack, best <= first), any other only while shorter
            # than the auto path (ties go to auto). World3, N = 8, seed 0: the fixed-side
            # traces were half of SOS's travel CPU.
            cap_m = KEEP_SIDE_FACTOR * first.length_m + KEEP_SIDE_SLACK_M
            blocked = clear | release_components(soft, [start, goal], self.cell_m)
            for side in TRAVEL_SIDES[1:]:
                result = distance_bug_path(
                    start,
                    goal,
                    blocked,
                    self.cell_m,
                    min(limit, math.ceil(cap_m / self.cell_m)),
                    side=side,
                    outside_blocked=True,
                    max_length_m=cap_m if side == kept_side else first.length_m,
                )
                if result.reached:
                    results[side] = result
        if not results:
            return None

        def rank(side: Side) -> tuple[bool, float]:
            return (results[side].crossed_soft, results[side].length_m)

        best = min(results, key=rank)
        if kept_side is not None:
            kept = kept_side
            if (
                kept in results
                and results[kept].crossed_soft == results[best].crossed_soft
                and results[kept].length_m
                <= KEEP_SIDE_FACTOR * results[best].length_m + KEEP_SIDE_SLACK_M
            ):
                best = kept
        self.last = (goal.copy(), best)
        return results[best]
