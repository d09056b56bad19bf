"""Drive true: commanded (v, ω) is what the wheeled robot does (issue: within 2%, no tipping)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from .helpers import make_world, reset

SETTLE_STEPS = 3  # the first 0.3 s
RUN_STEPS = 30  # 3 s


def drive_constant(backend, v: float, omega: float, substeps: int):
    """Poses after every control step and the largest tilt, for a constant command."""
    reset(backend, make_world(), [(2.0, 3.0, 0.0)], physics_substeps=substeps)
    poses, tilt = [backend.poses()[0]], 0.0
    for _ in range(RUN_STEPS):
        backend.command_velocities(np.array([[v, omega]]))
        poses.append(backend.poses()[0])
        tilt = max(tilt, backend.robot_tilt_rad())
    return np.array(poses), tilt


def measured_rates(poses: np.ndarray, dt_s: float = 0.1):
    """Per control step speed (m/s) and turn rate (rad/s) after the settling time."""
    steps = np.diff(poses, axis=0)[SETTLE_STEPS:]
    speed = np.hypot(steps[:, 0], steps[:, 1]) / dt_s
    turn = np.diff(np.unwrap(poses[:, 2]))[SETTLE_STEPS:] / dt_s
    return speed, turn


@pytest.mark.parametrize("substeps", [6, 3])
def test_straight_run_is_true_and_does_not_drift(backend, substeps):
    poses, tilt = drive_constant(backend, 0.5, 0.0, substeps)
    speed, turn = measured_rates(poses)
    assert np.all(np.abs(speed - 0.5) <= 0.02 * 0.5)
    assert np.all(np.abs(turn) <= 0.01)
    assert abs(poses[-1, 1] - poses[0, 1]) < 0.005  # lateral drift under 5 mm over 1.5 m
    assert abs(poses[-1, 2]) < math.radians(0.5)
    assert poses[-1, 0] - poses[0, 0] == pytest.approx(0.5 * RUN_STEPS * 0.1, rel=0.03)
    assert tilt < math.radians(2.0)


@pytest.mark.parametrize("substeps", [6, 3])
def test_spin_in_place_turns_at_the_commanded_rate(backend, substeps):
    poses, tilt = drive_constant(backend, 0.0, 1.0, substeps)
    speed, turn = measured_rates(poses)
    assert np.all(np.abs(turn - 1.0) <= 0.02)
    assert np.all(speed < 0.01)  # the centre stays put
    assert np.hypot(*(poses[-1, :2] - poses[0, :2])) < 0.01
    assert tilt < math.radians(2.0)


@pytest.mark.parametrize("substeps", [6, 3])
def test_arc_has_the_commanded_speed_and_turn_rate(backend, substeps):
    poses, tilt = drive_constant(backend, 0.3, 0.5, substeps)
    speed, turn = measured_rates(poses)
    # the chord of a 0.05 rad arc step is shorter than the arc by a factor sinc(0.025)
    chord = math.sin(0.025) / 0.025
    assert np.all(np.abs(speed / chord - 0.3) <= 0.02 * 0.3)
    assert np.all(np.abs(turn - 0.5) <= 0.02 * 0.5)
    assert tilt < math.radians(2.0)


def test_stopping_brakes_the_wheels(backend):
    reset(backend, make_world(), [(2.0, 3.0, 0.0)])
    for _ in range(10):
        backend.drive([np.array([[6.0, 3.0]])])
    for _ in range(5):
        backend.drive([None])
    before = backend.poses()[0]
    for _ in range(5):
        backend.drive([np.zeros((0, 2))])
    after = backend.poses()[0]
    assert np.hypot(*(after[:2] - before[:2])) < 0.002
    assert np.abs(backend.velocities()[0]).max() < 0.01
