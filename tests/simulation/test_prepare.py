"""One way into a run (``simulation.prepare``): every entry point checks a run once, the same way.

``run()``, ``simulate()``, ``bullet-search run``, the PettingZoo env and the conformance kit all
check a run with ``check_run`` and build it with ``CheckedRun.build``; the tick is the five
phases of ``PHASES``, each timed once by ``Simulation.step``.
"""

from __future__ import annotations

import math
from pathlib import Path

import grimp
import pytest

import bullet_search.simulation.prepare as prepare_module
from bullet_search import InputError, RunConfig, run, simulate
from bullet_search.backends import make_backend
from bullet_search.backends.grid import GridBackend
from bullet_search.cli.main import main
from bullet_search.config import BACKENDS
from bullet_search.env import parallel_env
from bullet_search.metrics.budget import search_time, search_time_steps
from bullet_search.simulation.loop import PHASES
from bullet_search.simulation.prepare import check_run, prepare, time_budget_steps
from bullet_search.testing import check_strategy
from bullet_search.world.generate import write_world_yaml
from bullet_search.world.model import StartArea, World

CONFIG = RunConfig(world="tiny", strategy="frontier", backend="grid", robots=2, steps=6)


@pytest.fixture
def size_checks(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """Every call of ``check_run_size`` (the run-size and memory guard), by the τ it returned."""
    calls: list[int] = []
    real = prepare_module.check_run_size

    def counted(config: RunConfig, world: World) -> int:
        calls.append(real(config, world))
        return calls[-1]

    monkeypatch.setattr(prepare_module, "check_run_size", counted)
    return calls


def test_run_and_simulate_check_once(size_checks, tiny_world):
    run(CONFIG, world=tiny_world)
    assert len(size_checks) == 1
    simulate(CONFIG, world=tiny_world).result()
    assert len(size_checks) == 2


def test_the_cli_checks_once(size_checks, tiny_world, tmp_path, capsys):
    tiny_world_file = write_world_yaml(tiny_world, tmp_path / "tiny.yaml")
    argv = ["run", "--world", str(tiny_world_file), "--strategy", "frontier", "--backend", "grid"]
    out = tmp_path / "run"
    assert main([*argv, "--steps", "5", "--out", str(out), "--no-plots", "-q"]) == 0
    assert capsys.readouterr().out.strip() == str(out)
    assert len(size_checks) == 1 and (out / "result.json").is_file()


def test_the_env_checks_once_and_its_episodes_reuse_the_check(size_checks, tiny_world):
    env = parallel_env(world=tiny_world, robots=2, strategy="frontier", max_cycles=3)
    try:
        assert size_checks == [env.tau]
        for seed in (0, 1):
            env.reset(seed=seed)
            while env.agents:
                env.step({})
        assert len(size_checks) == 1
    finally:
        env.close()


def test_the_kit_runs_through_prepare(size_checks):
    report = check_strategy("frontier", "grid", steps=4)
    assert report.steps == 4
    assert size_checks == [report.tau, report.tau]  # the checked run and the determinism rerun


def _big_world() -> World:
    """60 m x 60 m at 5 cm: 1200 x 1200 cells, a start area for 1000 robots (44 x 44 places)."""
    return World(
        name="big",
        width_m=60.0,
        height_m=60.0,
        cell_m=0.05,
        start_area=StartArea((30, 30), (20, 20)),
    )


def test_the_env_refuses_an_oversized_run_by_runs_memory_guard():
    world = _big_world()
    # τ = 0.6 (1200² / (2 · 20 · 1000) − 20 π / 2) = 2.75 -> 2 steps; maps 1000 x 1200² x 3 bytes
    expected = (
        "the run is too large: 1000 robots x 1200 x 1200 cells x 2 steps needs about 4.0 GiB "
        "(at most 4 GiB); use fewer robots, a coarser world or --steps"
    )
    config = RunConfig(world="big", backend="grid", robots=1000)
    with pytest.raises(InputError) as by_run:
        run(config, world=world)
    with pytest.raises(InputError) as by_env:
        parallel_env(world=world, robots=1000, strategy="frontier")
    assert str(by_run.value) == str(by_env.value) == expected


class CountingGrid(GridBackend):
    """The grid backend, counting what the tick asks of it."""

    def __init__(self) -> None:
        super().__init__()
        self.resets = self.drives = 0
        self.closed = False

    def reset(self, *args, **kwargs):
        self.resets += 1
        return super().reset(*args, **kwargs)

    def drive(self, paths):
        self.drives += 1
        return super().drive(paths)

    def close(self) -> None:
        self.closed = True
        super().close()


def test_the_kit_steps_the_backend_it_is_given():
    made: list[CountingGrid] = []

    def factory() -> CountingGrid:
        made.append(CountingGrid())
        return made[-1]

    report = check_strategy("frontier", "grid", steps=7, backend_factory=factory)
    (backend,) = made
    assert (backend.resets, backend.drives, backend.closed) == (1, 7, True)
    assert report.steps == 7


def test_the_kit_refuses_a_bad_run_before_its_backend_is_used():
    made: list[CountingGrid] = []

    def factory() -> CountingGrid:
        made.append(CountingGrid())
        return made[-1]

    with pytest.raises(InputError, match="the start area of conformance holds at most 9 robots"):
        check_strategy("frontier", "grid", robots=10, backend_factory=factory)
    (backend,) = made
    assert (backend.resets, backend.drives, backend.closed) == (0, 0, True)


def test_prepare_builds_on_the_given_backend_and_leaves_it_open(tiny_world):
    backend = make_backend("grid")
    sim = prepare(CONFIG, tiny_world, backend)
    assert sim.backend is backend and sim.tau == check_run(CONFIG, tiny_world).tau
    sim.run()
    assert sim.step_index == 6
    backend.close()


def test_a_step_is_the_five_phases_in_order_each_timed(tiny_world, monkeypatch):
    sim = prepare(CONFIG, tiny_world)
    try:
        seen: list[str] = []
        real = sim._timed

        def recording(phase, call, *args, **kwargs):
            seen.append(phase)
            return real(phase, call, *args, **kwargs)

        before = dict(sim.phase_s)
        monkeypatch.setattr(sim, "_timed", recording)
        sim.step()
        assert seen == list(PHASES) and tuple(sim.phase_s) == PHASES
        assert all(sim.phase_s[p] > before[p] for p in PHASES)
        assert sim.step_index == 1
    finally:
        sim.backend.close()


@pytest.mark.parametrize("n", range(2, 11))
def test_tau_is_one_formula(n):
    """Table II's τ: the checked budget and the metric are the same number (480 x 600, r = 20)."""
    config = RunConfig(world="world2", backend="grid", robots=n)
    tau = search_time(480, 600, 20.0, 1.0, n, 0.6)
    assert time_budget_steps(config, 480, 600) == search_time_steps(480, 600, 20.0, 1.0, n, 0.6)
    assert time_budget_steps(config, 480, 600) == math.floor(tau)


def test_the_backend_names_are_one_list():
    with pytest.raises(InputError) as by_config:
        RunConfig(backend="gird")
    with pytest.raises(InputError) as by_registry:
        make_backend("gird")
    names = ", ".join(BACKENDS)
    assert str(by_config.value) == str(by_registry.value)
    assert (
        str(by_config.value)
        == f"unknown backend 'gird' (did you mean 'grid'?); choose from {names}"
    )


@pytest.mark.parametrize(
    ("lower", "upper"),
    [
        ("bullet_search.render.plotworker", "bullet_search.render.runfolder"),
        ("bullet_search.experiments.store_check", "bullet_search.experiments.store"),
    ],
)
def test_no_import_circle(lower, upper):
    graph = grimp.build_graph("bullet_search", exclude_type_checking_imports=False)
    assert graph.find_shortest_chain(importer=upper, imported=lower) is not None
    assert graph.find_shortest_chain(importer=lower, imported=upper) is None


def test_the_run_folder_is_written_with_result_json_last(tiny_world, tmp_path: Path):
    from bullet_search.render.runfolder import JsonFile, write_run_folder
    from bullet_search.world import rasterize_obstacles

    result = run(CONFIG, world=tiny_world)
    order: list[str] = []

    class Spy(JsonFile):
        def __call__(self, folder: Path) -> None:
            order.extend(sorted(p.name for p in folder.iterdir()))
            super().__call__(folder)

    from bullet_search.simulation.outputs import write_run_data

    out = write_run_data(
        result, tmp_path / "run", rasterize_obstacles(tiny_world), 0.05, Spy("env.json", {})
    )
    assert order == ["config.json", "explored.npz", "series.csv"]
    names = sorted(p.name for p in out.iterdir())
    assert names == [
        ".bullet-search",
        "config.json",
        "env.json",
        "explored.npz",
        "result.json",
        "series.csv",
    ]
    again = write_run_folder(result, tmp_path / "two", rasterize_obstacles(tiny_world), 0.05, False)
    assert again == tmp_path / "two" and (again / "result.json").is_file()


@pytest.mark.parametrize("strategy", ["frontier", "ars", "prs", "sos"])
def test_the_strategys_parameters_are_parsed_once_per_run(strategy, tiny_world, monkeypatch):
    """``check_run`` parses them; the Simulation it builds takes that object, not a re-parse."""
    from bullet_search.strategies.registry import default_registry

    cls = default_registry().get(strategy)
    real = cls.parse_params.__func__  # a classmethod
    parsed: list[object] = []

    def counted(klass, raw):  # type: ignore[no-untyped-def]
        parsed.append(real(klass, raw))
        return parsed[-1]

    monkeypatch.setattr(cls, "parse_params", classmethod(counted))
    sim = prepare(CONFIG.replace(strategy=strategy, steps=2), world=tiny_world)
    try:
        assert len(parsed) == 1 and sim.ctx.params is parsed[0]
    finally:
        sim.backend.close()
