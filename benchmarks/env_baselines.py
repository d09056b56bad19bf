"""Learned and scripted searchers on held-out seeds: `python benchmarks/env_baselines.py`.

The baseline table of docs/env.md: world2, N = 3, grid backend, episodes of ``--steps``
control steps, each policy scored by the team coverage (mean over robots, % of A(τ), the
``coverage_mean_pct`` of result.json) on the held-out seeds ``--eval-seeds`` (no policy
trains on them: the policy-gradient example trains on seeds 0..episodes-1, PPO on the seed
streams of its env copies, drawn from seed 0).

- random: every robot samples its 9 actions uniformly (seeded action spaces);
- pg: ``examples/env_train_pg.py`` (REINFORCE, 3 parameters), trained ``--pg-episodes``
  episodes, then its stochastic policy as trained (seeded);
- ppo: ``examples/env_train_ppo.py`` (SB3 PPO through SuperSuit), ``--ppo-timesteps``
  robot-steps, deterministic actions;
- sos / ars / prs: the paper's strategies as policies (``StrategyPolicy``): the same episodes
  as ``bullet-search run --backend grid --steps S --seed X --strategy NAME``.

PPO needs the [rl] extra and torch; ``--skip-ppo`` leaves it out.
"""

from __future__ import annotations

import argparse
import importlib.util
import statistics
import time
from pathlib import Path
from typing import Any

import numpy as np

from bullet_search.env import StrategyPolicy, parallel_env

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def load_example(name: str) -> Any:
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def score_random(world: str, steps: int, seeds: list[int]) -> list[float]:
    out = []
    env = parallel_env(world=world, robots=3, backend="grid", steps=steps, infos="end")
    for seed in seeds:
        env.reset(seed=seed)
        for i, a in enumerate(env.possible_agents):
            env.action_space(a).seed(seed * 10 + i)
        while env.agents:
            env.step({a: env.action_space(a).sample() for a in env.agents})
        out.append(env.result().team.coverage_mean_pct)
    return out


def score_strategy(name: str, world: str, steps: int, seeds: list[int]) -> list[float]:
    out = []
    for seed in seeds:
        env = parallel_env(
            world=world, robots=3, backend="grid", steps=steps, strategy=name, infos="end"
        )
        policy = StrategyPolicy(env)
        obs, _ = env.reset(seed=seed)
        while env.agents:
            obs, *_ = env.step(policy(obs))
        out.append(env.result().team.coverage_mean_pct)
        env.close()
    return out


def score_pg(world: str, steps: int, episodes: int, seeds: list[int], tmp: Path) -> list[float]:
    pg = load_example("env_train_pg")
    _, theta = pg.main(
        ["--world", world, "--episodes", str(episodes), "--steps", str(steps)]
        + ["--png", str(tmp / "pg.png")]
    )
    env = parallel_env(world=world, robots=3, backend="grid", steps=steps, policy_name="pg")
    rng = np.random.default_rng(12345)
    out = []
    for seed in seeds:
        _, coverage = pg.run_episode(env, theta, rng, seed=seed)
        out.append(coverage)
    return out


def score_ppo(
    world: str, steps: int, timesteps: int, seeds: list[int]
) -> tuple[list[float], float]:
    ppo = load_example("env_train_ppo")
    result = ppo.main(
        ["--world", world, "--steps", str(steps), "--timesteps", str(timesteps)]
        + ["--eval-seeds", ",".join(str(s) for s in seeds)]
    )
    return result["ppo"], result["train_cpu_s"]


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--world", default="world2")
    p.add_argument("--steps", type=int, default=150)
    p.add_argument("--eval-seeds", default="1000-1009")
    p.add_argument("--pg-episodes", type=int, default=40)
    p.add_argument("--ppo-timesteps", type=int, default=30000)
    p.add_argument("--skip-ppo", action="store_true")
    p.add_argument("--tmp", type=Path, default=Path("."), help="where the PG curve goes")
    args = p.parse_args(argv)
    a, b = (int(x) for x in args.eval_seeds.split("-"))
    seeds = list(range(a, b + 1))

    rows: list[tuple[str, list[float], str]] = []
    t0 = time.process_time()
    rows.append(("random", score_random(args.world, args.steps, seeds), "uniform actions"))
    cpu = time.process_time()
    pg = score_pg(args.world, args.steps, args.pg_episodes, seeds, args.tmp)
    rows.append(("pg", pg, f"{args.pg_episodes} episodes, {time.process_time() - cpu:.0f} s CPU"))
    if not args.skip_ppo:
        scores, train_s = score_ppo(args.world, args.steps, args.ppo_timesteps, seeds)
        rows.append(("ppo", scores, f"{args.ppo_timesteps} robot-steps, {train_s:.0f} s CPU"))
    for name in ("prs", "ars", "sos"):
        rows.append((name, score_strategy(name, args.world, args.steps, seeds), "scripted"))
    print(
        f"{args.world}, N = 3, grid, {args.steps} steps, held-out seeds {args.eval_seeds}; "
        f"{time.process_time() - t0:.0f} s CPU in all"
    )
    print("| policy | team coverage, % of A(τ) (mean ± sd over seeds) | min-max | training |")
    print("|---|---|---|---|")
    for name, scores, note in rows:
        print(
            f"| {name} | {statistics.mean(scores):.2f} ± {statistics.stdev(scores):.2f} | "
            f"{min(scores):.2f}-{max(scores):.2f} | {note} |"
        )


if __name__ == "__main__":
    main()
