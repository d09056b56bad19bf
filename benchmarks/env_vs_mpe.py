"""Env steps per second versus PettingZoo MPE's simple_spread: `python benchmarks/env_vs_mpe.py`.

Issue 31, target 5: the PettingZoo env on the grid backend with random actions steps at least
as fast as ``mpe2``'s ``simple_spread_v4`` (the usual multi-agent yardstick), at N = 3 and
N = 8 robots/agents, both measured in the same run. One *step* is one ``parallel_env.step``
with an action for every agent (N agent-steps); episodes of ``--episode-steps`` steps are
reset when they end (the reset counted in the time, as a training loop pays it). Actions are
drawn from each action space (seeded) inside the timed part, for both: a training loop draws
them too. Time is CPU time (``time.process_time``) of this process: the
machine is shared, and CPU time moves less with the load than wall time. Sides alternate
within each round, ``--rounds`` rounds; the best round of each side counts (interference only
adds time). Ours is world2 (24 m x 30 m, 0.05 m cells), observation and infos options as
named in the table (``dict``: the default Dict observation; infos ``step``: the result.json
entries every step, ``end``: only at the episode's end).

Needs ``pip install mpe2==1.2.0`` (its ``simple_spread_v4``, discrete actions, N agents and N
landmarks; the issue named ``simple_spread``, which mpe2 1.2 ships as v4).
"""

from __future__ import annotations

import argparse
import platform
import time
from collections.abc import Callable
from typing import Any


def mpe_env(n: int, steps: int) -> Any:
    from mpe2 import simple_spread_v4

    return simple_spread_v4.parallel_env(N=n, max_cycles=steps, continuous_actions=False)


def our_env(n: int, steps: int, **options: Any) -> Any:
    from bullet_search.env import parallel_env

    return parallel_env(world="world2", robots=n, backend="grid", steps=steps, **options)


def steps_per_cpu_s(make: Callable[[], Any], total_steps: int, seed: int) -> float:
    """Parallel steps per CPU second over ``total_steps`` random steps (resets included)."""
    env = make()
    env.reset(seed=seed)
    for i, agent in enumerate(env.possible_agents):
        env.action_space(agent).seed(seed + i)
    episode = 0
    t0 = time.process_time()
    for _ in range(total_steps):
        if not env.agents:
            episode += 1
            env.reset(seed=seed + episode)
        env.step({a: env.action_space(a).sample() for a in env.agents})
    elapsed = time.process_time() - t0
    env.close()
    return total_steps / elapsed


def main(argv: list[str] | None = None) -> list[dict[str, Any]]:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--robots", type=int, nargs="+", default=[3, 8])
    p.add_argument("--steps", type=int, default=2000, help="timed steps per side and round")
    p.add_argument("--episode-steps", type=int, default=100)
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)

    variants: dict[str, Callable[[int], Any]] = {
        "mpe2 simple_spread_v4": lambda n: mpe_env(n, args.episode_steps),
        "ours: dict, infos step": lambda n: our_env(n, args.episode_steps),
        "ours: dict, infos end": lambda n: our_env(n, args.episode_steps, infos="end"),
        "ours: flat, infos end": lambda n: our_env(
            n, args.episode_steps, infos="end", observation="flat"
        ),
    }
    rows = []
    for n in args.robots:
        best: dict[str, float] = dict.fromkeys(variants, 0.0)
        for r in range(args.rounds):
            for name, make in variants.items():
                rate = steps_per_cpu_s(lambda make=make, n=n: make(n), args.steps, args.seed + r)
                best[name] = max(best[name], rate)
        mpe = best["mpe2 simple_spread_v4"]
        for name, rate in best.items():
            rows.append({"N": n, "env": name, "steps_per_cpu_s": rate, "vs_mpe": rate / mpe})
    print(f"python {platform.python_version()}, {args.steps} steps x {args.rounds} rounds")
    print("| N | env | steps / CPU s | ratio to MPE |")
    print("|---|---|---|---|")
    for row in rows:
        print(
            f"| {row['N']} | {row['env']} | {row['steps_per_cpu_s']:.0f} | {row['vs_mpe']:.2f}x |"
        )
    return rows


if __name__ == "__main__":
    main()
