"""Env stepping versus the CLI loop: `python benchmarks/env_overhead.py [--backend grid bullet]`.

The same run twice: ``simulation.run.run`` (what ``bullet-search run`` calls; its ``loop_s``
times ``Simulation.run``) and ``bullet_search.env.parallel_env(..., strategy=S)`` driven by
``StrategyPolicy`` (the loop ``obs = env.step(policy(obs))`` timed from after ``reset`` to the
end). Both produce the identical result.json (timing aside; checked here for every repeat), so
the difference is the env's own work: converting actions, building every robot's observation
(map crop, meetings, neighbours) and infos each step. Runs alternate CLI/env to share the
machine's load; the table gives medians over ``--repeats``. Target: overhead <= 15 %.
"""

from __future__ import annotations

import argparse
import statistics
import time

from bullet_search.config import RunConfig
from bullet_search.env import StrategyPolicy, parallel_env
from bullet_search.simulation.run import run
from bullet_search.world import load_world


def _comparable(d: dict) -> dict:
    return {k: v for k, v in d.items() if k != "timing"}


def measure(
    backend: str, world: str, strategy: str, robots: int, steps: int, seed: int, **env_kw
) -> tuple[float, float]:
    """(CLI loop seconds, env loop seconds) of one seeded run of ``steps`` steps."""
    w = load_world(world)
    config = RunConfig(
        world=world, strategy=strategy, robots=robots, seed=seed, backend=backend, steps=steps
    )
    cli = run(config, world=w)
    env = parallel_env(
        world=world,
        robots=robots,
        backend=backend,
        seed=seed,
        steps=steps,
        strategy=strategy,
        **env_kw,
    )
    try:
        policy = StrategyPolicy(env)
        obs, _ = env.reset()
        t0 = time.perf_counter()
        while env.agents:
            obs, *_ = env.step(policy(obs))
        env_s = time.perf_counter() - t0
        if _comparable(env.result().to_dict()) != _comparable(cli.to_dict()):
            raise AssertionError("the env and the CLI disagree: not the same run")
    finally:
        env.close()
    return cli.timing["loop_s"], env_s


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--backend", nargs="+", default=["grid", "bullet"])
    p.add_argument("--world", default="world2")
    p.add_argument("--strategy", default="ars")
    p.add_argument("--robots", type=int, default=3)
    p.add_argument("--steps", type=int, default=None, help="default: grid 1000, bullet 400")
    p.add_argument("--repeats", type=int, default=5)
    args = p.parse_args()
    print(
        "| backend | steps | CLI loop s (median) | env loop s (median) | overhead | "
        "env ms/step |\n|---|---|---|---|---|---|"
    )
    for backend in args.backend:
        steps = args.steps or (1000 if backend == "grid" else 400)
        cli_s, env_s = [], []
        for seed in range(args.repeats):
            c, e = measure(backend, args.world, args.strategy, args.robots, steps, seed)
            cli_s.append(c)
            env_s.append(e)
        ratios = [e / c - 1.0 for c, e in zip(cli_s, env_s, strict=True)]
        mc, me = statistics.median(cli_s), statistics.median(env_s)
        print(
            f"| {backend} | {steps} | {mc:.3f} | {me:.3f} | "
            f"{100 * statistics.median(ratios):+.1f} % | {1000 * me / steps:.2f} |"
        )


if __name__ == "__main__":
    main()
