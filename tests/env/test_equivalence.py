"""The env and the CLI are one simulator: StrategyPolicy gives `bullet-search run`'s result.json."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from bullet_search.cli.main import main
from bullet_search.env import StrategyPolicy, parallel_env
from bullet_search.errors import InputError
from bullet_search.strategies.registry import default_registry

from .helpers import rollout, small_world, write_world


def cli_result(tmp: Path, world: str, strategy: str, backend: str, seed: int, steps: int | None):
    out = tmp / f"cli-{strategy}-{backend}"
    argv = ["run", "--strategy", strategy, "--backend", backend, "--world", world]
    argv += ["--seed", str(seed), "--out", str(out), "--quiet", "--no-plots"]
    if steps is not None:
        argv += ["--steps", str(steps)]
    assert main(argv) == 0
    return json.loads((out / "result.json").read_text())


def env_result(tmp: Path, world: str, strategy: str, backend: str, seed: int, steps: int | None):
    kw = {} if steps is None else {"steps": steps}
    env = parallel_env(world=world, backend=backend, seed=seed, strategy=strategy, **kw)
    try:
        policy = StrategyPolicy(env)
        rollout(env, policy)
        folder = env.write_run_folder(tmp / f"env-{strategy}-{backend}", plots=False)
    finally:
        env.close()
    assert json.loads((folder / "env.json").read_text())["env_options"]["strategy"] == strategy
    return json.loads((folder / "result.json").read_text())


def without_timing(result: dict) -> dict:
    out = dict(result)
    assert out.pop("timing")["loop_s"] >= 0
    return out


@pytest.mark.parametrize("backend", ["grid", "bullet"])
def test_wrapped_ars_is_the_cli_run(tmp_path: Path, backend: str) -> None:
    cli = cli_result(tmp_path, "world2", "ars", backend, seed=3, steps=150)
    env = env_result(tmp_path, "world2", "ars", backend, seed=3, steps=150)
    assert cli["steps_run"] == 150 and cli["strategy"] == "ars"
    assert len(cli["meetings"]) >= 1  # the start meeting: the coordination phase ran in both
    assert without_timing(env) == without_timing(cli)


@pytest.mark.parametrize("strategy", default_registry().names())
def test_every_strategy_to_tau_on_grid(tmp_path: Path, strategy: str) -> None:
    """Whole episodes (to τ), with the meetings and rendezvous of a small world."""
    world = str(write_world(small_world(), tmp_path))
    cli = cli_result(tmp_path, world, strategy, "grid", seed=1, steps=None)
    env = env_result(tmp_path, world, strategy, "grid", seed=1, steps=None)
    assert cli["steps_run"] == cli["tau"] == 173
    assert without_timing(env) == without_timing(cli)


def test_mixed_team_learned_robot_beside_strategy_robots() -> None:
    """A StrategyPolicy may drive some robots; the others take space actions."""
    env = parallel_env(world=small_world(), backend="grid", seed=2, strategy="ars", steps=30)
    policy = StrategyPolicy(env, agents=["robot_1", "robot_2"])
    obs, _ = env.reset()
    while env.agents:
        actions = policy(obs)
        assert set(actions) == {"robot_1", "robot_2"}
        actions["robot_0"] = 0  # east
        obs, *_ = env.step(actions)
    poses = env.simulation.pose_series
    assert poses[-1, 0, 0] > poses[0, 0, 0]  # robot_0 went east when it was not meeting


def test_strategy_policy_needs_the_strategy_in_the_env() -> None:
    env = parallel_env(world=small_world(), backend="grid", steps=5)
    with pytest.raises(InputError, match="strategy="):
        StrategyPolicy(env)
    env2 = parallel_env(world=small_world(), backend="grid", steps=5, strategy="ars")
    with pytest.raises(InputError, match="unknown agent"):
        StrategyPolicy(env2, agents=["robot_9"])


def test_wrapped_strategy_through_the_aec_env_is_the_same_run() -> None:
    from bullet_search.config import RunConfig
    from bullet_search.env import aec_env
    from bullet_search.simulation.run import run

    env = aec_env(world="world2", backend="grid", seed=4, steps=100, strategy="ars")
    policy = StrategyPolicy(env)
    env.reset()
    for agent in env.agent_iter():
        _, _, term, trunc, _ = env.last()
        env.step(None if term or trunc else policy.act(agent))
    got = env.unwrapped.result().to_dict()
    config = RunConfig(world="world2", strategy="ars", seed=4, backend="grid", steps=100)
    assert without_timing(got) == without_timing(run(config).to_dict())
