"""Stable-Baselines3 PPO on the PettingZoo env through SuperSuit: a baseline to compare with.

    python examples/env_train_ppo.py --timesteps 30000 --eval-seeds 1000-1009

One policy shared by all robots (parameter sharing, as SuperSuit's Markov vector env does it:
every robot is one sub-environment), on the flat Box observation (``observation="flat"``: a
16 x 16 pixel crop of 4 x 4 cells — a 3.2 m view — the pose, time and meeting entries, all in
[0, 255]) scaled to [0, 1] by SuperSuit's ``normalize_obs_v0``. The reward is the robot's
new coverage cells (docs/env.md) divided by 100 (``reward_fn``, so PPO's value targets stay
near 1). ``--envs`` copies of the env run side by side (``concat_vec_envs_v1``); each copy
draws its own episode seeds (``bullet_search.env.seeding``). After training the policy
(deterministic) is scored on held-out seeds: team coverage in % of A(τ), as
``bullet-search run`` reports it.

Needs the optional extra ``pip install 'bullet-search[rl]'`` (SuperSuit, Stable-Baselines3)
and PyTorch: install a CPU build of torch first (from PyTorch's CPU wheel index), or
installing Stable-Baselines3 pulls a CUDA build of several GB.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

import numpy as np

from bullet_search.env import StepCounts, parallel_env

ENV_OPTIONS: dict[str, Any] = {
    "observation": "flat",
    "crop_cells": 16,
    "crop_scale": 4,
    "infos": "end",  # the per-step result.json entries are not needed for training
}


def scaled_reward(counts: StepCounts) -> np.ndarray:
    """New coverage cells / 100 (a step gains 0-60 cells on world2)."""
    return counts.coverage_cells / 100.0


def make_env(world: str, robots: int, steps: int, seed: int, **extra: Any) -> Any:
    """The wrapped parallel env the policy acts in (training and evaluation alike)."""
    import supersuit as ss

    env = parallel_env(
        world=world,
        robots=robots,
        backend="grid",
        steps=steps,
        seed=seed,
        policy_name="ppo",
        reward_fn=scaled_reward,
        **ENV_OPTIONS,
        **extra,
    )
    return ss.normalize_obs_v0(env)


def parse_seeds(text: str) -> list[int]:
    """'1000-1009' or '3,5,8'."""
    if "-" in text:
        a, b = text.split("-", 1)
        return list(range(int(a), int(b) + 1))
    return [int(s) for s in text.split(",")]


def train(args: argparse.Namespace) -> Any:
    import supersuit as ss
    from stable_baselines3 import PPO
    from stable_baselines3.common.utils import set_random_seed
    from stable_baselines3.common.vec_env import VecMonitor

    set_random_seed(args.seed)  # torch, numpy, random (PPO's seed= would call a missing
    # ConcatVecEnv.seed; the env copies are seeded from the env's seed: env.seeding)

    env = make_env(args.world, args.robots, args.steps, args.seed)
    vec = ss.pettingzoo_env_to_vec_env_v1(env)
    vec = ss.concat_vec_envs_v1(vec, args.envs, num_cpus=0, base_class="stable_baselines3")
    vec = VecMonitor(vec)
    model = PPO(
        "MlpPolicy",
        vec,
        n_steps=args.n_steps,
        batch_size=args.batch_size,
        n_epochs=args.epochs,
        learning_rate=args.lr,
        gamma=args.gamma,
        ent_coef=0.01,
        policy_kwargs={"net_arch": [64, 64]},
        device="cpu",
        verbose=0,
    )
    model.learn(total_timesteps=args.timesteps)
    vec.close()
    return model


def evaluate(policy: Any, world: str, robots: int, steps: int, seeds: list[int]) -> list[float]:
    """Team coverage (% of A(τ)) of ``policy(obs) -> actions`` on each seed."""
    out = []
    env = make_env(world, robots, steps, seeds[0])
    try:
        for seed in seeds:
            obs, _ = env.reset(seed=seed)
            while env.agents:
                obs, *_ = env.step(policy(obs))
            out.append(float(env.unwrapped.result().team.coverage_mean_pct))
    finally:
        env.close()
    return out


def ppo_policy(model: Any) -> Any:
    """The trained model as ``obs dict -> action dict`` (deterministic)."""

    def act(obs: dict[str, np.ndarray]) -> dict[str, int]:
        agents = list(obs)
        actions, _ = model.predict(np.stack([obs[a] for a in agents]), deterministic=True)
        return {a: int(x) for a, x in zip(agents, actions, strict=True)}

    return act


def main(argv: list[str] | None = None) -> dict[str, Any]:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--world", default="world2")
    p.add_argument("--robots", type=int, default=3)
    p.add_argument("--steps", type=int, default=150, help="episode length (control steps)")
    p.add_argument("--timesteps", type=int, default=30000, help="robot-steps of training")
    p.add_argument("--envs", type=int, default=4, help="env copies side by side")
    p.add_argument("--n-steps", type=int, default=256, help="PPO rollout per sub-env")
    p.add_argument("--batch-size", type=int, default=256)
    p.add_argument("--epochs", type=int, default=5)
    p.add_argument("--lr", type=float, default=3e-4)
    p.add_argument("--gamma", type=float, default=0.95)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--eval-seeds", default="1000-1009", help="held-out seeds, e.g. 1000-1009")
    p.add_argument("--save", type=Path, default=None, help="save the model (.zip) here")
    args = p.parse_args(argv)
    seeds = parse_seeds(args.eval_seeds)

    import torch

    torch.set_num_threads(1)  # small networks: threads cost more than they give
    t0 = time.process_time()
    model = train(args)
    train_cpu_s = time.process_time() - t0
    if args.save is not None:
        model.save(args.save)
    scores = evaluate(ppo_policy(model), args.world, args.robots, args.steps, seeds)

    rng = np.random.default_rng(args.seed)

    def uniform(obs: dict[str, np.ndarray]) -> dict[str, int]:
        return {a: int(rng.integers(0, 9)) for a in obs}

    random_scores = evaluate(uniform, args.world, args.robots, args.steps, seeds)
    print(
        f"PPO, {args.timesteps} robot-steps ({train_cpu_s:.0f} s CPU): team coverage "
        f"{np.mean(scores):.2f} ± {np.std(scores):.2f} % of A(tau) on {len(seeds)} held-out "
        f"seeds; random {np.mean(random_scores):.2f} ± {np.std(random_scores):.2f} %"
    )
    return {"ppo": scores, "random": random_scores, "train_cpu_s": train_cpu_s}


if __name__ == "__main__":
    main()
