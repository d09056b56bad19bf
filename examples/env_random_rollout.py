"""A random policy over the PettingZoo env: one episode, its rewards, and a run folder.

    python examples/env_random_rollout.py --backend grid --steps 200 --out runs/random

Every robot samples its action space (8 headings + stay) each step; the episode is the same
tick loop as ``bullet-search run`` (maps, meetings, coverage), and ``--out`` writes it as a
normal run folder (result.json, series.csv, plots). Needs ``pip install 'bullet-search[env]'``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from bullet_search.env import parallel_env


def main(argv: list[str] | None = None) -> dict[str, float]:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--world", default="world2")
    p.add_argument("--backend", default="grid", choices=["grid", "bullet"])
    p.add_argument("--robots", type=int, default=3)
    p.add_argument("--steps", type=int, default=200)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, default=None, help="write the episode's run folder here")
    args = p.parse_args(argv)

    env = parallel_env(
        world=args.world,
        robots=args.robots,
        backend=args.backend,
        seed=args.seed,
        steps=args.steps,
        policy_name="random",
    )
    try:
        observations, infos = env.reset()
        for i, agent in enumerate(env.possible_agents):
            env.action_space(agent).seed(args.seed + i)  # reproducible random actions
        returns = dict.fromkeys(env.possible_agents, 0.0)
        while env.agents:
            actions = {agent: env.action_space(agent).sample() for agent in env.agents}
            observations, rewards, terminations, truncations, infos = env.step(actions)
            for agent, reward in rewards.items():
                returns[agent] += reward
        result = env.result()
        for agent in env.possible_agents:
            print(
                f"{agent}: return {returns[agent]:.0f} new cells, "
                f"coverage {infos[agent]['coverage_pct']:.2f} % of A(tau)"
            )
        team = result.team
        print(
            f"team: coverage {team.coverage_mean_pct:.2f} ± {team.coverage_std_pct:.2f} %,"
            f" {len(result.meetings)} meetings, {result.steps_run} steps"
        )
        if args.out is not None:
            print(f"run folder: {env.write_run_folder(args.out)}")
    finally:
        env.close()
    return returns


if __name__ == "__main__":
    main()
