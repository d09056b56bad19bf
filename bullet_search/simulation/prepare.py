"""``prepare(config) -> Simulation``: every check of a run, once, then the run built.

The one way into a run: ``run()``, ``simulate()``, ``bullet-search run``, the PettingZoo env
and the conformance kit all come through here. :func:`check_run` makes the checks, before
any work: the strategy and its parameters (parsed once), the world (resolved and pinned, or
the one given), the start area for N robots, τ and the run's memory (:func:`check_run_size`).
``CheckedRun.build`` then makes the backend (unless one is given) and the ``Simulation``.
A caller with checks of its own (the CLI's run folder and video) makes them between the two.
"""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Any

from bullet_search.backends import make_backend
from bullet_search.backends.base import Backend
from bullet_search.config import RunConfig
from bullet_search.errors import InputError
from bullet_search.metrics.budget import search_time
from bullet_search.simulation.loop import Simulation
from bullet_search.strategies.registry import StrategyRegistry, default_registry
from bullet_search.validation import MAX_RUN_BYTES, MAX_STEPS, MAX_TAU_STEPS
from bullet_search.world.loader import load_world
from bullet_search.world.model import World
from bullet_search.world.resolve import resolve_config
from bullet_search.world.start import start_poses


@dataclasses.dataclass(frozen=True)
class CheckedRun:
    """A run that passed every check (:func:`check_run`): what ``build`` needs, nothing else."""

    config: RunConfig
    world: World
    registry: StrategyRegistry
    params: Any
    """The strategy's parameters, parsed (``Strategy.parse_params``)."""
    tau: int
    checks_s: float
    """Seconds the checks took (part of the result's ``wall_s``)."""

    def with_seed(self, seed: int) -> CheckedRun:
        """The same run with another seed (the seed enters no check: the env's episodes)."""
        return dataclasses.replace(self, config=self.config.replace(seed=seed))

    def build(self, backend: Backend | None = None, gui: bool = False) -> Simulation:
        """The run's ``Simulation`` on ``backend`` (default: a new one of ``config.backend``,
        with its window when ``gui``); a backend made here is closed if the build fails."""
        made = backend is None
        backend = make_backend(self.config.backend, gui=gui) if backend is None else backend
        try:
            return Simulation(self.config, self.world, backend, self.registry, self.params)
        except BaseException:
            if made:
                backend.close()
            raise


def check_run(
    config: RunConfig, world: World | None = None, registry: StrategyRegistry | None = None
) -> CheckedRun:
    """Every check of a run before any work (module docstring); InputError, one line, else.

    Without ``world``, ``config.world`` is resolved and pinned (``resolve_config``: the
    result's config holds the world's absolute path or shipped name and its sha256) and
    loaded. ``world`` overrides ``config.world`` (tests build tiny worlds in code).
    """
    started_s = time.perf_counter()
    registry = registry or default_registry()
    params = registry.get(config.strategy).parse_params(config.strategy_params)  # first
    if world is None:
        config = resolve_config(config)
        world = load_world(config.world)
    elif not _names_world(config.world, world):  # label the result with the world it ran in
        config = config.replace(world=world.name, world_sha256=None)
    start_poses(world, config.robots)  # too many robots for the start area
    tau = check_run_size(config, world)  # an empty or oversized run
    return CheckedRun(config, world, registry, params, tau, time.perf_counter() - started_s)


def prepare(
    config: RunConfig,
    world: World | None = None,
    backend: Backend | None = None,
    *,
    registry: StrategyRegistry | None = None,
    gui: bool = False,
) -> Simulation:
    """Check the run (:func:`check_run`) and build its ``Simulation`` (``CheckedRun.build``)."""
    return check_run(config, world, registry).build(backend, gui)


def _names_world(name: str, world: World) -> bool:
    """Whether ``name`` (a shipped world or a file) is ``world`` itself."""
    try:
        return load_world(name) == world
    except InputError:
        return False


def time_budget_steps(config: Any, cols: int, rows: int) -> int:
    """τ of a run (``metrics.budget.search_time``, Table II), whole steps; InputError if it is
    empty or beyond the limits."""
    r, gamma, n, k = config.sensing_range_cells, config.motion_scale, config.robots, config.k
    tau = search_time(cols, rows, r, gamma, n, k)
    if not math.isfinite(tau) or tau > MAX_TAU_STEPS:
        raise InputError(
            f"the time budget is out of range: tau = {tau:.3g} steps for a {cols} x {rows} "
            f"cell world, range {r:g} cells, motion_scale {gamma:g}, {n} robots, k = {k:g}"
        )
    if tau >= MAX_STEPS + 1 and config.steps is None:
        raise InputError(
            f"the time budget is too long: tau = {tau:.3g} steps (at most {MAX_STEPS}); "
            f"lower --k or give --steps"
        )
    steps = int(math.floor(tau))
    if steps < 1:
        raise InputError(
            f"the time budget is empty: tau = {max(steps, 0)} steps for {n} robots, k = {k}"
        )
    return steps


def check_run_size(config: Any, world: Any) -> int:
    """Check that a run of ``config`` in ``world`` fits the limits before it allocates; → τ."""
    cols, rows = int(world.cols), int(world.rows)
    tau = time_budget_steps(config, cols, rows)
    steps = tau if config.steps is None else min(config.steps, tau)
    n = config.robots
    # per-robot sensed map (bool) + occupancy map (~2 bytes) + series (~41 bytes per robot-step)
    estimate = n * cols * rows * 3 + (steps + 1) * (n * 41 + 8)
    if estimate > MAX_RUN_BYTES:
        raise InputError(
            f"the run is too large: {n} robots x {cols} x {rows} cells x {steps} steps needs "
            f"about {estimate / 2**30:.1f} GiB (at most {MAX_RUN_BYTES / 2**30:.0f} GiB); "
            f"use fewer robots, a coarser world or --steps"
        )
    return tau
