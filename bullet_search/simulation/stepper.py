"""``simulate(config)``: one run you step yourself (a notebook, a custom loop).

``simulate(config).result()`` is what ``run(config)`` returns: the same validation before any
work, the same tick (``simulation.loop``), the same ``Result`` (timing aside; tested), so a
stepped run and a run of the CLI give the same result.json::

    sim = simulate(RunConfig(backend="grid", steps=200))
    while not sim.done:
        snap = sim.step()          # a read-only StepSnapshot after the step
        print(snap.step, snap.coverage_cells)
    result = sim.result()          # the Result, as run(config) returns it

``step(n)`` advances n steps (fewer at the end), ``snapshot`` is the state as of now, ``result()``
runs what is left and returns the Result, then frees the backend (``close()`` frees it without
one; a ``with`` block closes it too). Iterating over the run steps it to the end.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from types import TracebackType

from bullet_search.config import RunConfig
from bullet_search.simulation.prepare import check_run
from bullet_search.simulation.result import Result
from bullet_search.simulation.snapshot import StepSnapshot
from bullet_search.strategies.registry import StrategyRegistry
from bullet_search.world.model import World


class SteppedRun:
    """A run advanced by ``step()``; see the module docstring."""

    def __init__(
        self,
        config: RunConfig,
        world: World | None = None,
        registry: StrategyRegistry | None = None,
    ) -> None:
        self._t_start = time.perf_counter()
        checked = check_run(config, world, registry)  # every check before any work
        self.world = checked.world
        self._sim = checked.build()
        self._backend = self._sim.backend
        self._loop_s = 0.0
        self._result: Result | None = None
        self._closed = False

    @property
    def config(self) -> RunConfig:
        return self._sim.config

    @property
    def step_index(self) -> int:
        """Control steps run so far."""
        return self._sim.step_index

    @property
    def steps_total(self) -> int:
        """Steps the run will take: τ, or the config's ``steps`` when smaller."""
        return self._sim.steps_total

    @property
    def done(self) -> bool:
        return self._sim.step_index >= self._sim.steps_total

    @property
    def snapshot(self) -> StepSnapshot:
        """The run as of now, read-only (``StepSnapshot``: poses, coverage, series, ...)."""
        return self._sim.snapshot()

    def step(self, n: int = 1) -> StepSnapshot:
        """Advance ``n`` control steps (fewer if the run ends first); the snapshot after them."""
        if self._closed:
            raise RuntimeError("this run is closed")
        if not isinstance(n, int) or isinstance(n, bool) or n < 1:
            raise ValueError(f"step(n): n must be an integer >= 1, got {n!r}")
        t0 = time.perf_counter()
        for _ in range(n):
            if self.done:
                break
            self._sim.step()
        self._loop_s += time.perf_counter() - t0
        return self._sim.snapshot()

    def __iter__(self) -> Iterator[StepSnapshot]:
        """One snapshot per step, to the end of the run."""
        while not self.done:
            yield self.step()

    def result(self) -> Result:
        """Run the steps that are left and return the run's ``Result`` (as ``run`` would)."""
        if self._result is None:
            from bullet_search.simulation.run import collect_result

            if self._closed:
                raise RuntimeError("this run was closed before it finished")
            while not self.done:
                self.step(self.steps_total)
            wall_s = time.perf_counter() - self._t_start
            self._result = collect_result(self._sim, self.world, wall_s, self._loop_s)
            self.close()
        return self._result

    def close(self) -> None:
        """Free the backend (PyBullet's client); the run cannot step afterwards."""
        if not self._closed:
            self._closed = True
            self._backend.close()

    def __enter__(self) -> SteppedRun:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        value: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def __repr__(self) -> str:
        c = self.config
        return (
            f"<SteppedRun {c.strategy} on {self.world.name} ({c.backend}), N = {c.robots}, "
            f"seed {c.seed}: step {self.step_index}/{self.steps_total}>"
        )


def simulate(
    config: RunConfig, world: World | None = None, registry: StrategyRegistry | None = None
) -> SteppedRun:
    """One run to step yourself: ``step()``, ``snapshot``, ``result()`` (module docstring).

    Checks everything ``run`` checks before it builds anything (InputError, one line).
    """
    return SteppedRun(config, world, registry)
