"""``run(config) -> Result``: the entry point that the CLI, sweeps and tests all call.

The run is checked and built by ``simulation.prepare``; ``bullet-search run`` checks it first
(``check_run``), then its run folder and video, and hands ``run`` the checked run.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable

from bullet_search.backends.base import Backend, WindowBackend
from bullet_search.config import RunConfig
from bullet_search.simulation.loop import Simulation
from bullet_search.simulation.prepare import CheckedRun, check_run
from bullet_search.simulation.provenance import provenance
from bullet_search.simulation.result import Result, Series, robot_metrics, team_metrics
from bullet_search.simulation.snapshot import StepSnapshot
from bullet_search.strategies.registry import StrategyRegistry
from bullet_search.world.model import World


def run(
    config: RunConfig | CheckedRun,
    world: World | None = None,
    on_step: Callable[[int, int], None] | None = None,
    registry: StrategyRegistry | None = None,
    gui: bool = False,
    observer: Callable[[StepSnapshot], None] | None = None,
    backend: Backend | None = None,
) -> Result:
    """Simulate one run and return its result: ``simulation.prepare`` checks and builds it.

    Without ``world``, ``config.world`` is resolved and pinned first (``resolve_config``: the
    result's config holds the world's absolute path or shipped name and its sha256). ``world``
    overrides ``config.world`` (tests build tiny worlds in code). ``config`` may be a run
    already checked (``check_run``: the CLI checks its run folder and video in between), which
    carries its world and registry. ``backend`` replaces a new one of ``config.backend`` (the
    caller closes it); ``on_step(t, T)`` reports progress; ``observer(snapshot)`` is called
    after setup and after every step with a read-only ``StepSnapshot`` (the video recorder;
    with ``gui`` its ``make_window`` gives the backend's live window, ``render.live``).
    """
    if not isinstance(config, CheckedRun):
        checked = check_run(config, world, registry)
    elif world is None and registry is None:
        checked = config
    else:
        raise ValueError("a CheckedRun carries its own world and registry")
    t_start = time.perf_counter()
    sim = checked.build(backend, gui)
    window = sim.backend.make_window if gui and isinstance(sim.backend, WindowBackend) else None
    try:

        def snapshot() -> StepSnapshot:
            snap = sim.snapshot()
            return snap if window is None else dataclasses.replace(snap, make_window=window)

        if observer is not None:
            observer(snapshot())

        def _on_step(t: int, total: int) -> None:
            if observer is not None:
                observer(snapshot())
            if on_step is not None:
                on_step(t, total)

        t_loop = time.perf_counter()
        sim.run(_on_step)
        loop_s = time.perf_counter() - t_loop
    finally:
        if backend is None:  # built here: closed here
            sim.backend.close()
    wall_s = checked.checks_s + time.perf_counter() - t_start
    return collect_result(sim, checked.world, wall_s, loop_s)


def collect_result(sim: Simulation, world: World, wall_s: float, loop_s: float) -> Result:
    """Turn a finished simulation into a Result (metrics: docs/design.md, "Metrics")."""
    config = sim.config
    losses = sim.ledger.finish(sim.tau, sim.area_max)
    robots = [
        robot_metrics(
            r.robot_id,
            int(sim.tracker.coverage_cells[r.robot_id]),
            int(sim.tracker.sensed_cells[r.robot_id]),
            r.interrupted_steps,
            r.distance_m,
            sim.area_max,
            sim.tau,
            sim.breakdown[r.robot_id],
            explored=int(sim.tracker.explored_cells[r.robot_id]),
            losses=losses[r.robot_id],
        )
        for r in sim.robots
    ]
    team = team_metrics(robots, sim.tracker.union_cells, sim.free_cells, sim.area_max)
    series = Series(
        sim.coverage_series,
        sim.sensed_series,
        sim.pose_series,
        sim.interrupted_series,
        sim.union_series,
    )
    steps = sim.steps_total
    phase = {k: round(v, 4) for k, v in sim.phase_s.items()}
    timing = {
        "wall_s": round(wall_s, 4),
        "setup_s": round(sim.setup_s, 4),
        "loop_s": round(loop_s, 4),
        "phases_s": phase,
        "steps_per_s": round(steps / loop_s, 2) if loop_s > 0 else None,
        "real_time_factor": round(steps * config.dt_s / loop_s, 2) if loop_s > 0 else None,
    }  # versions, revision and platform: result.json's "provenance"
    meetings = sim.coordinator.meetings_dicts() if sim.coordinator is not None else []
    outputs = sim.strategy.outputs(sim.agents)
    return Result(
        config=config.to_dict(),
        world=world.name,
        backend=config.backend,
        strategy=config.strategy,
        tau=sim.tau,
        steps_run=steps,
        area_max_cells=sim.area_max,
        free_cells=sim.free_cells,
        robots=robots,
        team=team,
        meetings=meetings,
        strategy_outputs=outputs,
        timing=timing,
        series=series,
        coverage_owner=sim.tracker.first_by.copy(),
        extras={"provenance": provenance()},
    )
