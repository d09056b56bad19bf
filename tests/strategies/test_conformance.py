"""Every registered strategy passes the conformance kit on both backends (docs/design.md).

The kit itself is checked too: strategies broken on purpose must be caught, each by its rule.
"""

from __future__ import annotations

import itertools
from dataclasses import replace

import numpy as np
import pytest

from bullet_search.strategies.base import Agent, FollowPath, Idle, RobotView, Strategy
from bullet_search.strategies.registry import StrategyRegistry, default_registry
from bullet_search.testing import ConformanceError, check_strategy, conformance_world
from bullet_search.world.model import Box

BACKENDS = ["grid", "bullet"]


@pytest.mark.parametrize(
    ("name", "backend"), list(itertools.product(default_registry().names(), BACKENDS))
)
def test_registered_strategy_conforms(name: str, backend: str) -> None:
    if backend == "bullet":
        pytest.importorskip("pybullet")
    report = check_strategy(name, backend)
    assert report.steps == report.tau == 173  # 12 m x 8 m, 3 robots, k = 0.6 (equation 1)
    assert report.follow_path_actions > 0  # the robots did drive
    assert report.max_sensed_ratio <= 1.0
    if default_registry().get(name).coordinates:
        # the robots start 0.45 m apart, within range r = 1 m: they meet at step 1
        assert report.meetings >= 1
        assert report.frozen_robot_steps >= 3 * 10  # 3 members x ΔT = 10 steps


# --- the kit catches what it claims to catch ------------------------------------------------


class _Agent(Agent):
    def __init__(self, robot_id, ctx, rng, behaviour):
        super().__init__(robot_id, ctx, rng)
        self.behaviour = behaviour

    def act(self, view: RobotView):
        return self.behaviour(self, view)


def _strategy(name: str, behaviour, coordinates: bool = False) -> type[Strategy]:
    class _S(Strategy):
        def make_agent(self, robot_id: int) -> Agent:
            return _Agent(robot_id, self.ctx, self.rng, behaviour)

    _S.name = name
    _S.coordinates = coordinates
    return _S


def _registry(cls: type[Strategy]) -> StrategyRegistry:
    reg = StrategyRegistry()
    reg.register(cls)
    return reg


def _east(agent, view):
    return FollowPath(np.array([[view.xy_m[0] + 1.0, view.xy_m[1]]]))


def test_kit_accepts_a_trivial_conforming_strategy():
    report = check_strategy("east", "grid", steps=30, registry=_registry(_strategy("east", _east)))
    assert report.steps == 30 and report.follow_path_actions == 90 and report.meetings == 0


def test_kit_rejects_a_waypoint_outside_the_world():
    def out(agent, view):
        return FollowPath(np.array([[-0.5, view.xy_m[1]]]))

    with pytest.raises(ConformanceError, match=r"\[actions\] step 0 robot 0: waypoint"):
        check_strategy("out", "grid", steps=5, registry=_registry(_strategy("out", out)))


def test_kit_rejects_an_action_of_another_type():
    with pytest.raises(ConformanceError, match=r"\[actions\].*neither Idle nor FollowPath"):
        check_strategy(
            "bad", "grid", steps=5, registry=_registry(_strategy("bad", lambda a, v: (1.0, 2.0)))
        )


def test_kit_rejects_an_empty_path():
    def empty(agent, view):
        return FollowPath(np.zeros((0, 2)))

    with pytest.raises(ConformanceError, match=r"\[actions\].*non-empty"):
        check_strategy("empty", "grid", steps=5, registry=_registry(_strategy("empty", empty)))


def test_kit_rejects_state_shared_between_runs():
    counter = {"agents": 0}  # state outliving a run: the second run behaves differently

    def drifting(agent, view):
        if view.step == 0 and agent.robot_id == 0:
            counter["agents"] += 1
        return Idle() if counter["agents"] > 1 else _east(agent, view)

    with pytest.raises(ConformanceError, match=r"\[determinism\]"):
        check_strategy("drift", "grid", steps=20, registry=_registry(_strategy("drift", drifting)))


def test_kit_rejects_meeting_time_counted_outside_a_meeting():
    def fake_meeting(agent, view):
        return Idle(interrupted=True, reason="meeting")

    with pytest.raises(ConformanceError, match=r"\[meeting\] step 0 robot 0"):
        check_strategy("fake", "grid", steps=5, registry=_registry(_strategy("fake", fake_meeting)))


def test_kit_rejects_a_body_in_an_obstacle():
    # A box under the start lattice's centre (robots at 6 +- 0.225, 4 +- 0.225 for 3 robots):
    # ground truth says a robot stands in it from step 0.
    world = conformance_world()
    world = replace(world, boxes=(*world.boxes, Box((6.0, 4.0), (1.0, 1.0), 0.0)))
    with pytest.raises(ConformanceError, match=r"\[world\] step 0"):
        check_strategy(
            "east", "grid", world=world, steps=5, registry=_registry(_strategy("east", _east))
        )


def test_kit_rejects_a_robot_pushing_into_a_wall():
    """Grid: a robot whose path runs into the world's west wall stands there (the old rule)."""

    def west(agent, view):
        return FollowPath(np.array([[0.01, view.xy_m[1]], [0.02, view.xy_m[1]]]))

    world = replace(conformance_world(), walls=(), boxes=(), cylinders=())
    with pytest.raises(ConformanceError, match=r"\[progress\].*stood still"):
        check_strategy(
            "west", "grid", world=world, steps=173, registry=_registry(_strategy("west", west))
        )


def test_kit_rejects_a_robot_that_turns_to_and_fro_on_the_spot():
    """Bullet: targets left and right of the robot in turn keep it turning in place, never
    still by the turn rule; staying on the spot longer than a half turn plus ``still_steps``
    is caught all the same (a robot pinned against a wall turned so)."""
    pytest.importorskip("pybullet")

    def dither(agent, view):
        x, y, yaw = view.pose
        sign = 1.0 if view.step % 2 == 0 else -1.0
        left = np.array([-np.sin(yaw), np.cos(yaw)]) * sign
        return FollowPath(np.array([[x + left[0], y + left[1]]]))

    report_limit = 21  # ceil(pi / (2 rad/s x 0.1 s)) + 5
    with pytest.raises(ConformanceError, match=rf"\[progress\].*on the spot {report_limit + 1}"):
        check_strategy(
            "dither", "bullet", steps=60, registry=_registry(_strategy("dither", dither))
        )


# --- backend doubles: the rules a strategy cannot break by itself ---------------------------


def _shoving_grid():
    """A grid backend that shoves every robot without a path 2 cm east each step -- a robot
    standing in a meeting is pushed, as a robot driving into it would push it on bullet."""
    from bullet_search.backends.grid import GridBackend

    class Shoving(GridBackend):
        def drive(self, paths):
            super().drive(paths)
            for i, path in enumerate(paths):
                if path is None:
                    self._poses[i, 0] += 0.02

    return Shoving()


def test_kit_rejects_a_frozen_robot_that_is_shoved():
    # SOS robots meet at step 1 (0.45 m apart, r = 1 m) and stand still for ΔT = 10 steps
    with pytest.raises(ConformanceError, match=r"\[meeting\] step \d+ robot \d: moved 0\.0200"):
        check_strategy("sos", "grid", steps=20, backend_factory=_shoving_grid)


def test_kit_accepts_the_grid_backend_through_a_factory():
    from bullet_search.backends.grid import GridBackend

    report = check_strategy("sos", "grid", steps=20, backend_factory=GridBackend)
    assert report.frozen_robot_steps >= 3 * 10  # the meeting at step 1, every robot frozen
    assert report.min_robot_gap_m == float("inf")  # grid robots are points: not checked


def test_kit_rejects_bodies_that_overlap():
    """Bullet: a backend that lets robot 1 pass into robot 0 (reported 0.2 m east of it from
    the third step on, where two radii are 0.3 m) fails the bodies rule."""
    pytest.importorskip("pybullet")
    from bullet_search.backends.bullet.backend import BulletBackend

    class Passing(BulletBackend):
        calls = 0

        def drive(self, paths):
            super().drive(paths)
            self.calls += 1

        def poses(self):
            out = super().poses()
            if self.calls >= 3:
                out[1, :2] = out[0, :2] + (0.2, 0.0)
            return out

    with pytest.raises(ConformanceError, match=r"\[world\] step 3 robot 0: body overlaps robot 1"):
        check_strategy(
            "east",
            "bullet",
            steps=10,
            registry=_registry(_strategy("east", _east)),
            backend_factory=Passing,
        )


def test_bullet_bodies_stay_apart_in_a_meeting_crowd():
    """The bodies rule holds with room to spare where 8 PRS robots meet and leave together."""
    pytest.importorskip("pybullet")
    report = check_strategy("prs", "bullet", robots=8, steps=120)
    assert report.meetings >= 1
    # the limit is two radii (0.3 m) less the slack of both (10 mm each); the filter keeps 2r + 3 cm
    assert report.min_robot_gap_m >= 0.3  # not even touching


def test_bad_kit_arguments_are_one_line_input_errors() -> None:
    """A plug-in author's typo: a misspelt backend was a KeyError from the tolerance table."""
    from bullet_search.errors import InputError

    with pytest.raises(InputError, match="unknown backend 'gird' \\(did you mean 'grid'\\?\\)"):
        check_strategy("sos", "gird")
    with pytest.raises(InputError, match="unknown strategy 'sso'"):
        check_strategy("sso", "grid")
