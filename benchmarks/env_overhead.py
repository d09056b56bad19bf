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
to other processes on a shared machine). Comparing two runs is only as exact as the machine is
quiet, so the last column also attributes the env loop's own CPU time from inside one run:
the env loop's CPU time minus that spent in the strategy's ``act`` calls and ``sim.step``,
relative to the latter (the same load weighs on both). Target: overhead <= 15 %.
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
) -> tuple[float, float, float, float, float]:
    """CLI wall s, env wall s, CLI CPU s, env CPU s of one seeded run's loop, and the env's own
    CPU time in that same loop relative to the simulator's (the in-run attribution)."""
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
        sim, sim_step = env.simulation, env.simulation.step
        inner = [0.0]  # CPU time in the simulator's own work: the strategy's act + sim.step

        def timed_step(external: dict) -> None:
            c = time.process_time()
            sim_step(external)
            inner[0] += time.process_time() - c

        sim.step = timed_step  # type: ignore[method-assign]
        t0, cpu0 = time.perf_counter(), time.process_time()
        while env.agents:
            c = time.process_time()
            actions = policy(obs)
            inner[0] += time.process_time() - c
            obs, *_ = env.step(actions)
        env_s, env_cpu = time.perf_counter() - t0, time.process_time() - cpu0
        if _comparable(env.result().to_dict()) != _comparable(cli.to_dict()):
            raise AssertionError("the env and the CLI disagree: not the same run")
    finally:
        env.close()
    return cli_s, env_s, cli_cpu, env_cpu, (env_cpu - inner[0]) / inner[0]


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
        "| CLI CPU s | env CPU s | overhead (CPU) | env's own CPU (in-run) | env ms/step |\n"
        + "|---" * 11
        + "|"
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
        cw, ew, cc, ec, own = (statistics.median(col) for col in zip(*rows, strict=True))
        wall = statistics.median(r[1] / r[0] - 1.0 for r in rows)
        cpu = statistics.median(r[3] / r[2] - 1.0 for r in rows)
        print(
            f"| {backend} | {scale} | {steps} | {cw:.3f} | {ew:.3f} | {100 * wall:+.1f} % "
            f"| {cc:.3f} | {ec:.3f} | {100 * cpu:+.1f} % | {100 * own:+.1f} % "
            f"| {1000 * ew / steps:.2f} |"
        )


if __name__ == "__main__":
    main()
