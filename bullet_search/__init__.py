"""bullet-search: multi-robot search by solitary robots, in PyBullet and in the gridworld.

The public API (everything else is internal and may change)::

    from bullet_search import RunConfig, run, save_run

    result = run(RunConfig(world="world2", strategy="sos", backend="grid", steps=200))
    print(result.team.coverage_mean_pct)
    save_run(result, "runs/mine")  # config.json, result.json, series.csv, explored.npz, plots

- ``run(config) -> Result`` simulates one run; ``RunConfig`` holds every setting;
  ``save_run`` writes its run folder. ``simulate(config) -> SteppedRun`` is a run you step
  yourself (``step()``, a read-only ``StepSnapshot``, ``result()``); a ``Result`` gives
  ``robots_frame()`` / ``team_frame()`` (pandas) and displays itself in a notebook.
- ``load_world(name_or_path) -> World`` and ``list_worlds()`` for the shipped and your worlds.
- ``Strategy``, ``Agent``, ``RobotView``, ``FollowPath``, ``Idle`` to write a strategy, and
  ``register_strategy`` to make it runnable by name (``bullet_search.testing`` checks it).
- ``InputError``: bad input, with a one-line message.

Names are imported on first use, so ``import bullet_search`` stays cheap.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

from bullet_search._version import __version__

_EXPORTS = {
    "RunConfig": "bullet_search.config",
    "InputError": "bullet_search.errors",
    "run": "bullet_search.simulation.run",
    "simulate": "bullet_search.simulation.stepper",
    "SteppedRun": "bullet_search.simulation.stepper",
    "StepSnapshot": "bullet_search.simulation.snapshot",
    "Result": "bullet_search.simulation.result",
    "save_run": "bullet_search.render.runfolder",
    "World": "bullet_search.world.model",
    "load_world": "bullet_search.world.loader",
    "list_worlds": "bullet_search.world.loader",
    "Strategy": "bullet_search.strategies.base",
    "Agent": "bullet_search.strategies.base",
    "RobotView": "bullet_search.strategies.base",
    "FollowPath": "bullet_search.strategies.base",
    "Idle": "bullet_search.strategies.base",
    "register_strategy": "bullet_search.strategies.registry",
}

__all__ = [
    "Agent",
    "FollowPath",
    "Idle",
    "InputError",
    "Result",
    "RobotView",
    "RunConfig",
    "StepSnapshot",
    "SteppedRun",
    "Strategy",
    "World",
    "__version__",
    "list_worlds",
    "load_world",
    "register_strategy",
    "run",
    "save_run",
    "simulate",
]

if TYPE_CHECKING:
    from bullet_search.config import RunConfig
    from bullet_search.errors import InputError
    from bullet_search.render.runfolder import save_run
    from bullet_search.simulation.result import Result
    from bullet_search.simulation.run import run
    from bullet_search.simulation.snapshot import StepSnapshot
    from bullet_search.simulation.stepper import SteppedRun, simulate
    from bullet_search.strategies.base import Agent, FollowPath, Idle, RobotView, Strategy
    from bullet_search.strategies.registry import register_strategy
    from bullet_search.world.loader import list_worlds, load_world
    from bullet_search.world.model import World


def __getattr__(name: str) -> Any:
    """Import a public name from its module on first use (PEP 562)."""
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'bullet_search' has no attribute {name!r}")
    value = getattr(import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
