"""Env stepping versus the CLI loop: `python benchmarks/env_overhead.py [--backend grid bullet]`.

The same run twice: ``Simulation.run``, built exactly as ``simulation.run.run`` (what
``bullet-search run`` calls) builds it, and ``bullet_search.env.parallel_env(...,
strategy=S)`` driven by ``StrategyPolicy`` (the loop ``obs = env.step(policy(obs))``, timed
from after ``reset`` to the end). Both give the identical result.json (timing aside; checked
for every repeat), so the difference is the env's own work: converting actions, building
every robot's observation (map crop, meetings, neighbours), rewards and infos each step.
Runs alternate CLI/env to share the machine's load; each seed runs ``--rounds`` times per
side and its fastest run counts (interference only ever adds time); the table gives medians
over ``--repeats`` seeds of wall time and of CPU time (``time.process_time``, less sensitive
to other processes on a shared machine). Target: overhead <= 15 %.
"""

from __future__ import annotations

import argparse
import itertools
import statistics
import time

from bullet_search.backends import make_backend
from bullet_search.config import RunConfig
from bullet_search.env import StrategyPolicy, parallel_env
from bullet_search.simulation.loop import Simulation
from bullet_search.simulation.run import collect_result
from bullet_search.strategies.registry import default_registry
from bullet_search.world import load_world


def _comparable(d: dict) -> dict:
    return {k: v for k, v in d.items() if k != "timing"}


def measure(
    backend: str, world: str, strategy: str, robots: int, steps: int, seed: int, **env_kw
) -> tuple[float, float, float, float]:
    """(CLI wall s, env wall s, CLI CPU s, env CPU s) of the loop of one seeded run."""
    w = load_world(world)
    config = RunConfig(
        world=world, strategy=strategy, robots=robots, seed=seed, backend=backend, steps=steps
    )
    backend_obj = make_backend(backend)
    try:  # what simulation.run.run does, with the loop's CPU time measured too
        sim = Simulation(config, w, backend_obj, default_registry())
        t0, cpu0 = time.perf_counter(), time.process_time()
        sim.run()
        cli_s, cli_cpu = time.perf_counter() - t0, time.process_time() - cpu0
    finally:
        backend_obj.close()
    cli = collect_result(sim, w, cli_s, cli_s)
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
        t0, cpu0 = time.perf_counter(), time.process_time()
        while env.agents:
            obs, *_ = env.step(policy(obs))
        env_s, env_cpu = time.perf_counter() - t0, time.process_time() - cpu0
        if _comparable(env.result().to_dict()) != _comparable(cli.to_dict()):
            raise AssertionError("the env and the CLI disagree: not the same run")
    finally:
        env.close()
    return cli_s, env_s, cli_cpu, env_cpu


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--backend", nargs="+", default=["grid", "bullet"])
    p.add_argument("--world", default="world2")
    p.add_argument("--strategy", default="ars")
    p.add_argument("--robots", type=int, default=3)
    p.add_argument("--steps", type=int, default=None, help="default: grid 1000, bullet 400")
    p.add_argument("--repeats", type=int, default=5, help="seeds (the table: their medians)")
    p.add_argument(
        "--rounds", type=int, default=3, help="runs per seed and side (the fastest counts)"
    )
    p.add_argument(
        "--crop-scale", type=int, nargs="+", default=[4, 1], help="env crop_scale values to time"
    )
    args = p.parse_args()
    print(
        "| backend | crop_scale | steps | CLI loop s | env loop s | overhead (wall) "
        "| CLI CPU s | env CPU s | overhead (CPU) | env ms/step |\n" + "|---" * 10 + "|"
    )
    for backend, scale in itertools.product(args.backend, args.crop_scale):
        steps = args.steps or (1000 if backend == "grid" else 400)
        rows = []
        for seed in range(args.repeats):
            rounds = [
                measure(
                    backend, args.world, args.strategy, args.robots, steps, seed, crop_scale=scale
                )
                for _ in range(args.rounds)
            ]
            rows.append(tuple(min(col) for col in zip(*rounds, strict=True)))
        cw, ew, cc, ec = (statistics.median(col) for col in zip(*rows, strict=True))
        wall = statistics.median(e / c - 1.0 for c, e, _, _ in rows)
        cpu = statistics.median(e / c - 1.0 for _, _, c, e in rows)
        print(
            f"| {backend} | {scale} | {steps} | {cw:.3f} | {ew:.3f} | {100 * wall:+.1f} % "
            f"| {cc:.3f} | {ec:.3f} | {100 * cpu:+.1f} % | {1000 * ew / steps:.2f} |"
        )


if __name__ == "__main__":
    main()
