"""The SOS progress watch on its own (``strategies/sos/watch.py``): no agent, no map planning."""

from __future__ import annotations

import numpy as np

from bullet_search.maps.occupancy import OccupancyMap
from bullet_search.strategies.base import RobotView
from bullet_search.strategies.sos.watch import ProgressWatch

CELL = 0.05
OCC = OccupancyMap((40, 40), CELL)


def _view(step: int, xy: tuple[float, float]) -> RobotView:
    return RobotView(0, step, np.array([xy[0], xy[1], 0.0]), OCC)


def _watch(stuck_steps: int, clock: list[int]) -> tuple[ProgressWatch, list[tuple[str, int]]]:
    """A watch whose callbacks note what they were asked and at which step (``clock[0]``)."""
    calls: list[tuple[str, int]] = []
    watch = ProgressWatch(
        CELL,
        CELL,
        stuck_steps,
        on_replan=lambda: calls.append(("replan", clock[0])),
        on_stuck=lambda: calls.append(("stuck", clock[0])),
    )
    return watch, calls


def test_a_robot_standing_with_a_path_replans_once_then_gives_up_every_stuck_period():
    clock = [0]
    watch, calls = _watch(10, clock)
    xy = (1.0, 1.0)
    watch.observe(_view(0, xy), followed=False, last_xy_m=np.full(2, np.inf), cov=None)
    for step in range(1, 25):
        clock[0] = step
        watch.observe(_view(step, xy), followed=True, last_xy_m=np.array(xy), cov=None)
    # the first still step re-plans; then the target goes every stuck_steps (anchor at 0, 10, 20)
    assert calls == [("replan", 1), ("stuck", 10), ("stuck", 20)]
    assert (watch.no_progress_replans, watch.stuck) == (1, 2)


def test_moving_resets_the_episode_and_a_new_stall_replans_again():
    clock = [0]
    watch, calls = _watch(10, clock)
    watch.observe(_view(0, (1.0, 1.0)), followed=False, last_xy_m=np.full(2, np.inf), cov=None)
    track = [(1.0, 1.0), (1.0, 1.0), (1.2, 1.0), (1.2, 1.0)]  # still, moved 4 cells, still
    for step, xy in enumerate(track[1:], start=1):
        clock[0] = step
        watch.observe(_view(step, xy), followed=True, last_xy_m=np.array(track[step - 1]), cov=None)
    assert calls == [("replan", 1), ("replan", 3)]
    assert watch.stuck == 0


def test_a_robot_without_a_path_is_never_stuck():
    watch, calls = _watch(3, [0])
    for step in range(10):
        watch.observe(
            _view(step, (1.0, 1.0)), followed=False, last_xy_m=np.array([1.0, 1.0]), cov=None
        )
    assert calls == [] and watch.stuck == watch.no_progress_replans == 0
