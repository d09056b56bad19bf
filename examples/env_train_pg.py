"""A tiny policy-gradient searcher trained on the PettingZoo env, numpy only; plots its curve.

    python examples/env_train_pg.py --episodes 40 --steps 150 --png pg_learning_curve.png

The policy is a softmax over the 9 actions (8 headings + stay), linear in 3 features per
action, shared by all robots: for heading k, the fraction of *unknown* cells of the robot's
map crop along the ray in that direction just beyond its sensing range (where new coverage
lies), whether the ray is *blocked* by an occupied cell close by, and a *stay* indicator.
Three parameters, all zero at the start (a uniform random policy). Training is REINFORCE with
a per-step baseline: after each episode, θ += lr · mean over robots and steps of
(G_t − b_t) ∇ log π(a_t | s_t), G_t the discounted return of the robot's own rewards (its
new coverage cells). The PNG shows team coverage (% of A(τ)) per episode. Robots standing
in a meeting are not learning from those steps (their actions are ignored by the simulator).
Needs ``pip install 'bullet-search[env]'``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from bullet_search.env import parallel_env
from bullet_search.maps.cells import OCCUPIED, UNKNOWN

N_HEADINGS = 8
CROP = 64  # crop pixels (scale 1: cells), the env's default


def ray_pixels(near: range) -> list[tuple[np.ndarray, np.ndarray]]:
    """(rows, cols) of the crop pixels along each heading, at the distances in ``near``."""
    centre = CROP // 2
    out = []
    for k in range(N_HEADINGS):
        angle = 2.0 * np.pi * k / N_HEADINGS
        d = np.array(list(near), dtype=float)
        rows = np.clip(np.round(centre + d * np.sin(angle)).astype(int), 0, CROP - 1)
        cols = np.clip(np.round(centre + d * np.cos(angle)).astype(int), 0, CROP - 1)
        out.append((rows, cols))
    return out


FAR = ray_pixels(range(22, 31))  # just beyond the sensing range r = 20 cells
CLOSE = ray_pixels(range(1, 6))  # the next few cells of the way


def features(obs: dict) -> np.ndarray:
    """(9, 3): per action [unknown fraction ahead, blocked, stay]."""
    crop = obs["map"][0]
    phi = np.zeros((N_HEADINGS + 1, 3))
    for k in range(N_HEADINGS):
        phi[k, 0] = np.mean(crop[FAR[k]] == UNKNOWN)
        phi[k, 1] = float(np.any(crop[CLOSE[k]] == OCCUPIED))
    phi[N_HEADINGS, 2] = 1.0
    return phi


def softmax(z: np.ndarray) -> np.ndarray:
    e = np.exp(z - z.max())
    return e / e.sum()


def run_episode(env, theta: np.ndarray, rng: np.random.Generator, seed: int):
    """One episode; per robot the list of (grad log π, reward); and the team coverage."""
    obs, _ = env.reset(seed=seed)
    traces: dict[str, list[tuple[np.ndarray, float]]] = {a: [] for a in env.possible_agents}
    while env.agents:
        actions, grads = {}, {}
        for agent in env.agents:
            phi = features(obs[agent])
            p = softmax(phi @ theta)
            a = int(rng.choice(len(p), p=p))
            actions[agent] = a
            if obs[agent]["meeting_steps_left"][0] == 0:  # the action will be carried out
                grads[agent] = phi[a] - p @ phi
        obs, rewards, *_ = env.step(actions)
        for agent, g in grads.items():
            traces[agent].append((g, rewards[agent]))
    return traces, env.result().team.coverage_mean_pct


def reinforce_step(traces, theta, baseline, lr: float, gamma: float) -> np.ndarray:
    """θ + lr · mean (G_t − b_t) ∇ log π; updates the per-step baseline in place."""
    grad = np.zeros_like(theta)
    count = 0
    for trace in traces.values():
        g_t, returns = 0.0, []
        for _, r in reversed(trace):
            g_t = r + gamma * g_t
            returns.append(g_t)
        returns.reverse()
        for t, ((g, _), ret) in enumerate(zip(trace, returns, strict=True)):
            if t >= len(baseline):
                baseline.append(ret)
            grad += (ret - baseline[t]) * g
            baseline[t] += 0.1 * (ret - baseline[t])
            count += 1
    return theta + lr * grad / max(count, 1)


def main(argv: list[str] | None = None) -> tuple[list[float], np.ndarray]:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--world", default="world2")
    p.add_argument("--robots", type=int, default=3)
    p.add_argument("--episodes", type=int, default=40)
    p.add_argument("--steps", type=int, default=150)
    p.add_argument("--lr", type=float, default=0.05)
    p.add_argument("--gamma", type=float, default=0.9)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--png", type=Path, default=Path("pg_learning_curve.png"))
    args = p.parse_args(argv)

    env = parallel_env(
        world=args.world, robots=args.robots, backend="grid", steps=args.steps, policy_name="pg"
    )
    rng = np.random.default_rng(args.seed)
    theta = np.zeros(3)
    baseline: list[float] = []
    curve = []
    try:
        for episode in range(args.episodes):
            traces, coverage = run_episode(env, theta, rng, seed=args.seed + episode)
            theta = reinforce_step(traces, theta, baseline, args.lr, args.gamma)
            curve.append(coverage)
            print(f"episode {episode:3d}: team coverage {coverage:6.2f} %  theta {theta.round(2)}")
    finally:
        env.close()
    plot_curve(curve, args.png)
    print(f"learning curve: {args.png}")
    return curve, theta


def plot_curve(curve: list[float], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.5))
    x = np.arange(len(curve))
    ax.plot(x, curve, ".", alpha=0.5, label="episode")
    if len(curve) >= 5:
        smooth = np.convolve(curve, np.ones(5) / 5, mode="valid")
        ax.plot(x[4:], smooth, "-", label="mean of 5")
    ax.set_xlabel("episode")
    ax.set_ylabel("team coverage (% of A(τ))")
    ax.set_title("REINFORCE, linear softmax policy (3 parameters)")
    ax.legend()
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)


if __name__ == "__main__":
    main()
