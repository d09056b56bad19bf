"""Strategy conformance kit (docs/design.md), modelled on PettingZoo's ``api_test``.

``check_strategy(name, backend)`` runs one registered strategy on a small world built in code,
stepping the ``Simulation`` that ``simulation.prepare`` checks and builds, as for ``run()``,
and raises ``ConformanceError`` (an AssertionError) naming the first broken rule, the step
and the robot:

1. Actions: every robot gets exactly one action per step, an ``Idle`` or a ``FollowPath``
   (nothing else); a FollowPath holds a non-empty, finite (k, 2) array of waypoints, every one
   inside the world rectangle [0, width] x [0, height].
2. Meetings: a robot standing in a meeting (frozen) is commanded ``Idle(interrupted=True)``,
   its step is counted as interrupted "meeting" time, and it does not move: displacement
   <= ``frozen_step_m`` per frozen step, except the first step of a frozen stretch on bullet,
   where the wheels brake from full speed, and <= ``brake_m`` over the whole stretch (a robot
   shoved by another fails one or the other).
3. Determinism: a second run of the same config through ``run()`` gives the identical result
   dict (``timing`` aside) and identical pose series.
4. docs/design.md invariants, every step: no robot leaves the world or enters an obstacle —
   grid: the robot's cell and the cells along its last move are free in ground truth
   (``snapshot.truth_occupied``); bullet: the body circle (radius ``robot_radius_m``) stays inside
   the world and clear of the exact obstacle polygons, within ``penetration_m`` (contact
   slop). Each robot's sensed cells after t steps <= A(t) (1 + ``sensed_rel``) +
   ``sensed_disks`` π r², A(t) = π r² + 2 γ r t (equation 3; A(τ) at the end). Team union <=
   the free cells; coverage credits partition the union. The run ends exactly at τ (or the
   step cap), with one recorded state per step. Bodies (bullet) do not overlap one another:
   every two centres at least 2 (``robot_radius_m`` - ``penetration_m``) apart.
5. Progress: no robot stands still (moves less than 5 % of γ cells and turns less than half
   the turn rate allows) for more than ``still_steps`` consecutive steps while it is commanded
   a FollowPath, interrupted or not (it has a goal and is not waiting: travel to a rendezvous
   point counts, standing at it is an ``Idle``). Nor does it stay on the spot, turning or not,
   for longer than a half turn at the turn rate plus ``still_steps``: a robot pinned against a
   wall turns to and fro without getting anywhere (seen on bullet, a follower that drove arcs
   into the wall it touched: one PRS robot for half of τ).
6. Losses: each robot's ``losses`` (docs/metrics.md) add up to A(τ) to 1e-6 cells, ``covered``
   is its coverage, ``covered`` + ``obstacle`` its explored cells, and every bucket that cannot
   be negative (all but ``shadow`` and ``slack``) is >= -1e-6.

Slack of the sensed bound, stated: grid 2.5 % + 0 disks — a disk of radius r cells is 2r + 1
cells wide, so a one-cell move can reveal 2r + 1 (not 2 r) cells: (2r+1)/(2r) = 1.025 at
r = 20; bullet the same 2.5 % plus half a disk, for the lidar polygon's rasterisation (cells
the rim touches) at the start. Measured on the conformance world: grid <= 1.008 A(t)
(early steps), bullet <= 0.99 A(t). Bullet motion slack, measured: braking into a meeting
moves a robot <= 15 mm, later frozen steps <= 0.4 mm on the conformance world; a robot that
braked from a sharp turn settles on its casters by up to 2.1 mm a step for a few steps (world1
and world2, 8 ARS robots, seed 3), 5 mm on the whole stretch; bodies touch obstacles within
1 mm. A robot pushed at even 0.1 m/s moves 10 mm a step.

A plug-in author calls ``check_strategy(name, backend)`` after ``register_strategy`` (see the
README); the project's ``tests/strategies/test_conformance.py`` parametrises over
``default_registry().names()`` (BUILTIN, entry points, ``BULLET_SEARCH_EXTRA_STRATEGIES``).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bullet_search.backends import make_backend
from bullet_search.backends.base import Backend
from bullet_search.config import RunConfig
from bullet_search.simulation.prepare import prepare
from bullet_search.simulation.run import collect_result, run
from bullet_search.strategies.registry import StrategyRegistry, default_registry
from bullet_search.testing.checks import TOLERANCES as TOLERANCES  # re-exported: the kit's API
from bullet_search.testing.checks import ConformanceError as ConformanceError
from bullet_search.testing.checks import StepChecker, check_losses, fail
from bullet_search.testing.checks import Tolerances as Tolerances
from bullet_search.world.model import Box, Cylinder, StartArea, Wall, World


@dataclass
class ConformanceReport:
    """What a passing run showed (for tests that want more than "no error")."""

    strategy: str
    backend: str
    tau: int
    steps: int
    meetings: int
    frozen_robot_steps: int
    follow_path_actions: int
    idle_actions: int
    max_sensed_ratio: float  # max over robots and steps of sensed / bound
    max_still_steps: int  # longest stretch a robot with a goal stood still
    max_on_spot_steps: int  # longest stretch a robot with a goal stayed on the spot, turning or not
    min_robot_gap_m: float  # closest two robot centres (inf for point bodies or one robot)
    result: dict[str, Any] = field(repr=False, default_factory=dict)


def conformance_world(name: str = "conformance") -> World:
    """12 m x 8 m, start area in the middle; a box, a yawed box, a cylinder and a wall.

    With 3 robots and k = 0.6, τ = 173 steps (equation 1).
    """
    return World(
        name=name,
        width_m=12.0,
        height_m=8.0,
        cell_m=0.05,
        start_area=StartArea((6.0, 4.0), (1.5, 1.5)),
        boxes=(Box((3.0, 5.8), (1.4, 0.8), 0.0), Box((8.8, 2.4), (1.0, 1.6), 0.5)),
        cylinders=(Cylinder((9.5, 6.0), 0.45),),
        walls=(Wall((2.0, 2.5), (4.5, 2.5), 0.1),),
    )


def conformance_config(
    name: str, backend: str, robots: int = 3, k: float = 0.6, seed: int = 0, **overrides: Any
) -> RunConfig:
    """The run the kit checks (defaults otherwise, e.g. ΔT = 10 steps)."""
    return RunConfig(
        world="conformance",
        strategy=name,
        robots=robots,
        k=k,
        seed=seed,
        backend=backend,
        **overrides,
    )


def _comparable(result_dict: dict[str, Any]) -> dict[str, Any]:
    out = dict(result_dict)
    out.pop("timing", None)
    return out


def check_strategy(
    name: str,
    backend: str,
    world: World | None = None,
    robots: int = 3,
    k: float = 0.6,
    seed: int = 0,
    steps: int | None = None,
    registry: StrategyRegistry | None = None,
    tolerances: Tolerances | None = None,
    backend_factory: Callable[[], Backend] | None = None,
    **config_overrides: Any,
) -> ConformanceReport:
    """Run strategy ``name`` on ``backend`` and check every rule above; return what was seen.

    ``world`` defaults to ``conformance_world()``; ``steps`` caps the run (None: run to τ).
    ``backend_factory`` builds the checked run's backend instead of ``make_backend(backend)``
    (``backend`` still names the tolerances and the config): the kit's own tests use it for
    backend doubles that break a rule on purpose. The determinism rerun goes through ``run()``.
    """
    world = world if world is not None else conformance_world()
    registry = registry or default_registry()
    config = conformance_config(name, backend, robots, k, seed, steps=steps, **config_overrides)
    tol = tolerances or TOLERANCES[backend]  # after the config: it names a bad backend
    be = backend_factory() if backend_factory is not None else make_backend(backend)
    try:
        sim = prepare(config, world, be, registry=registry)  # checked and built as run() does
        checker = StepChecker(sim.snapshot(), tol)  # observers see snapshots, not the Simulation
        try:
            sim.run(lambda t, total: checker.after_step(t, total, sim.snapshot()))
        except TypeError as exc:  # the loop refuses what is not an Action (simulation/loop.py)
            if "not an Action" not in str(exc):
                raise
            raise fail(
                "actions", sim.step_index, None, f"{exc}: neither Idle nor FollowPath"
            ) from exc
    finally:
        be.close()
    expected = sim.tau if steps is None else min(steps, sim.tau)
    if sim.step_index != expected or sim.steps_total != expected or checker.callbacks != expected:
        raise fail(
            "end",
            sim.step_index,
            None,
            f"ran {sim.step_index} steps "
            f"({checker.callbacks} callbacks), expected exactly {expected} (tau {sim.tau})",
        )
    first = collect_result(sim, world, 0.0, 0.0)
    if first.series.poses.shape[0] != expected + 1:
        raise fail("end", expected, None, "pose series does not hold one state per step")
    first_dict = first.to_dict()
    check_losses(first_dict, expected)
    try:
        json.dumps(first_dict, allow_nan=False)
    except (TypeError, ValueError) as exc:
        raise fail("result", expected, None, f"result.json is not strict JSON: {exc}") from exc
    again = run(config, world=world, registry=registry)
    if _comparable(again.to_dict()) != _comparable(first_dict):
        raise fail("determinism", expected, None, "a second run with the same seed differs")
    if not np.array_equal(again.series.poses, first.series.poses):
        raise fail("determinism", expected, None, "a second run's trajectories differ")
    return ConformanceReport(
        strategy=name,
        backend=backend,
        tau=sim.tau,
        steps=sim.step_index,
        meetings=len(first.meetings),
        frozen_robot_steps=checker.frozen_robot_steps,
        follow_path_actions=checker.follow,
        idle_actions=checker.idle,
        max_sensed_ratio=checker.max_ratio,
        max_still_steps=checker.max_still,
        max_on_spot_steps=checker.max_on_spot,
        min_robot_gap_m=checker.min_gap_m,
        result=first_dict,
    )
