"""An SOS robot's progress watch: re-plan, give up a target, give up a lane point (issue #15).

Where the paper is silent on a robot that makes no progress (docs/paper-map.md, "No progress"):

* the first step without progress (it moved less than a quarter of a step while following a
  path) re-plans at once -- its path may lead into cells sensed as an obstacle since, e.g. a thin
  wall; once per episode: it re-plans again only after it has moved;
* ``stuck_steps`` without getting two cells from where the episode began: the target is given up;
* a lane point the robot gets no nearer to (by two cells) for 4 x ``stuck_steps`` -- plus, on a
  detour, twice the steps the longest plan of that detour takes to drive -- is given up too.

The watch holds only its own state; what "re-plan" and "give up" mean is the agent's
(``on_replan``, ``on_stuck``), called in place, in this order.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from bullet_search.strategies.base import RobotView
from bullet_search.strategies.sos.coverer import SOSCoverer


class ProgressWatch:
    """The three rules of the module docstring, for one robot; counts ``no_progress_replans``
    and ``stuck`` (targets given up)."""

    def __init__(
        self,
        cell_m: float,
        step_m: float,
        stuck_steps: int,
        on_replan: Callable[[], None],
        on_stuck: Callable[[], None],
    ) -> None:
        self.cell_m = cell_m
        self.step_m = step_m
        self.stuck_steps = int(stuck_steps)
        self.on_replan = on_replan
        self.on_stuck = on_stuck
        self.no_progress_replans = 0
        self.stuck = 0
        self._replanned = False  # re-planned since the robot last made progress
        self._anchor = (np.zeros(2), 0)  # where and when the current episode began
        # lane point, its best gap, the step of that best, extra steps allowed (a detour)
        self._target: tuple[object, float, int, float] = (None, math.inf, 0, 0.0)

    def observe(
        self, view: RobotView, followed: bool, last_xy_m: np.ndarray, cov: SOSCoverer | None
    ) -> None:
        """This step's checks. ``followed``: the robot was given a path last step;
        ``last_xy_m``: where it stood then; ``cov``: the coverer whose lane points it works
        through (None outside the cover and margin phases)."""
        pos = view.xy_m
        anchor_pos, anchor_step = self._anchor
        if not followed or math.dist(pos, anchor_pos) > 2 * self.cell_m:
            self._anchor = (pos.copy(), view.step)
            self._replanned = False
            self.watch_target(view, cov)
            return
        stalled = math.dist(pos, last_xy_m) < 0.25 * self.step_m
        if not stalled:  # it moved: its next stall re-plans at once too (issue #15)
            self._replanned = False
        if stalled and not self._replanned:
            # the first step without progress: re-plan from here (the path may lead into cells
            # sensed as an obstacle since, e.g. a thin wall); give up only after stuck_steps
            self._replanned = True
            self.no_progress_replans += 1
            self.on_replan()
        elif view.step - anchor_step >= self.stuck_steps:
            self._anchor = (pos.copy(), view.step)
            self.stuck += 1
            self.on_stuck()
        self.watch_target(view, cov)

    def watch_target(self, view: RobotView, cov: SOSCoverer | None) -> None:
        """Give up a lane point the robot gets no nearer to for 4 x ``stuck_steps`` (plus, on a
        detour, twice the steps the longest plan of that detour takes to drive).

        A robot can move without progress: detours round a thin wall planned through a
        diagonal gap between its cells, alternating sides, kept a robot swinging 4 m to and fro
        above the wall for 1,500 steps (world3, N = 2, seed 3: ``own`` 66 % of A(tau)). A detour
        round the end of a long wall leads away from the point at first, so it gets its own
        length as allowance: without it (world1, N = 2, seed 0) a point was given up 0.3 m
        short of the wall's end, and the next point's detour sent the robot 7 m back the way it
        came (~270 steps re-sensing its own cells).
        """
        if cov is None or cov.zigzag.done:
            self._target = (None, math.inf, view.step, 0.0)
            return
        point = cov.zigzag.current_point
        assert point is not None
        # the coverer itself, not its id(): a freed coverer's id is reused by the next one, which
        # made runs differ from process to process (the watch carried over to a new region)
        key = (cov, cov.zigzag.key)
        gap = math.dist(view.xy_m, point)
        last_key, best, since, allowance = self._target
        same = isinstance(last_key, tuple) and last_key[0] is cov and last_key[1] == key[1]
        if not same:
            allowance = 0.0
        if cov.zigzag.detouring:
            allowance = max(allowance, 2.0 * cov.detours.remaining_m(view.xy_m) / self.step_m)
        if not same or gap < best - 2 * self.cell_m:
            self._target = (key, gap, view.step, allowance)
        elif view.step - since >= 4 * self.stuck_steps + allowance:
            self._target = (None, math.inf, view.step, 0.0)
            self.stuck += 1
            self.on_stuck()
        else:
            self._target = (last_key, best, since, allowance)
