"""Exact properties of one small grid run: progress callbacks, snapshots, timings, series.

Written against the mutation sample's survivors (docs/testing.md): each assertion is a fact a
correct loop must satisfy, checked on a seeded 2-robot ARS run on the tiny in-code world.
"""

from __future__ import annotations

import numpy as np

from bullet_search.config import RunConfig
from bullet_search.simulation.run import run
from bullet_search.simulation.snapshot import StepSnapshot
from tests.conftest import make_tiny_world

STEPS = 30


def _run_observed():
    calls: list[tuple[int, int]] = []
    snaps: list[StepSnapshot] = []
    config = RunConfig(world="tiny", strategy="ars", backend="grid", robots=2, seed=3, steps=STEPS)
    result = run(
        config,
        world=make_tiny_world(),
        on_step=lambda t, n: calls.append((t, n)),
        observer=snaps.append,
    )
    return result, calls, snaps


def test_progress_and_snapshots_follow_the_steps():
    result, calls, snaps = _run_observed()
    assert result.steps_run == STEPS
    assert calls == [(t, STEPS) for t in range(1, STEPS + 1)]
    assert [s.step for s in snaps] == list(range(STEPS + 1))  # after setup, then every step
    assert snaps[0].actions == {}
    assert all(set(s.actions) == {0, 1} for s in snaps[1:])  # the actions of the step just run
    for s in snaps:
        assert s.pose_series.shape == (s.step + 1, 2, 3)
        assert s.interrupted_series.dtype == bool
        np.testing.assert_array_equal(s.pose_series[-1], s.poses)
    np.testing.assert_array_equal(snaps[-1].pose_series, result.series.poses)


def test_interruptions_are_recorded_at_the_step_they_happen():
    result, _, snaps = _run_observed()
    inter = result.series.interrupted
    assert inter.dtype == bool and inter.shape == (STEPS + 1, 2)
    assert not inter[0].any()  # row 0 is the state after setup
    assert inter.any(), "the two robots start together, so ARS meets and interrupts them"
    for before, after in zip(snaps, snaps[1:], strict=False):
        counted = [
            sum(after.breakdown[i].values()) - sum(before.breakdown[i].values()) for i in (0, 1)
        ]
        np.testing.assert_array_equal(inter[after.step], np.array(counted) > 0)
    for i, robot in enumerate(result.robots):
        assert int(inter[:, i].sum()) == robot.interrupted_steps


def test_timings_are_consistent():
    result, _, _ = _run_observed()
    timing = result.timing
    assert 0 <= timing["setup_s"] <= timing["wall_s"]
    assert 0 < timing["loop_s"] <= timing["wall_s"]
    assert timing["setup_s"] + timing["loop_s"] <= timing["wall_s"] + 2e-4  # rounding to 4 digits
    assert all(v >= 0 for v in timing["phases_s"].values())
    assert sum(timing["phases_s"].values()) <= timing["loop_s"] + 1e-3
    assert timing["wall_s"] == round(timing["wall_s"], 4) and timing["wall_s"] > 0
    assert timing["steps_per_s"] > 0
    assert (
        abs(timing["steps_per_s"] - STEPS / timing["loop_s"]) <= 0.01 * timing["steps_per_s"] + 0.01
    )
