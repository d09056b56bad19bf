"""Robots touching robots on the bullet backend: a Markdown table, one row per run.

    python benchmarks/robot_contacts.py [--worlds world1,world2,world3]
        [--strategies sos,ars,prs,frontier] [--robots 8] [--seeds 0,1] [--steps S]

For every run (full τ unless ``--steps``): the robot-steps in which a robot's centre is within
two radii and 5 mm of another's (bodies touching or pressed together), the closest two centres
came at any step, the steps the avoidance filter changed a robot's command (``yielding`` in
% of A(τ), docs/metrics.md) and the team's coverage. docs/physics.md, "Robots keep apart",
quotes it: on fdc5d95, before the filter, the default 24 runs touched in 7,667 of 100,224
robot-steps (world2, 8 PRS robots, seed 0: 549 of 4,176, centres down to 0.167 m).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from bullet_search.config import RunConfig
from bullet_search.simulation.run import run

TOUCH_MARGIN_M = 0.005


def contacts(poses: np.ndarray, radius_m: float) -> tuple[int, float]:
    """(robot-steps within 2 r + 5 mm of another robot, closest centre distance) of a series.

    ``poses``: (T + 1, N, 3) x_m, y_m, yaw_rad.
    """
    xy = np.asarray(poses, dtype=float)[:, :, :2]
    n = xy.shape[1]
    if n < 2:
        return 0, float("inf")
    gap = np.hypot(*(xy[:, :, None, :] - xy[:, None, :, :]).transpose(3, 0, 1, 2))
    gap[:, np.arange(n), np.arange(n)] = np.inf
    touching = (gap < 2 * radius_m + TOUCH_MARGIN_M).any(axis=2)
    return int(touching.sum()), float(gap.min())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--worlds", default="world1,world2,world3")
    ap.add_argument("--strategies", default="sos,ars,prs,frontier")
    ap.add_argument("--robots", type=int, default=8)
    ap.add_argument("--seeds", default="0,1")
    ap.add_argument("--steps", type=int, default=None)
    args = ap.parse_args()
    print(
        "| world | strategy | N | seed | robot-steps | touching | closest centres m "
        "| yielding % of A(τ) | coverage % | wall s |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for world in args.worlds.split(","):
        for strategy in args.strategies.split(","):
            for seed in (int(s) for s in args.seeds.split(",")):
                config = RunConfig(
                    world=world,
                    strategy=strategy,
                    robots=args.robots,
                    seed=seed,
                    backend="bullet",
                    steps=args.steps,
                )
                t0 = time.perf_counter()
                result = run(config)
                wall_s = time.perf_counter() - t0
                touching, closest_m = contacts(result.series.poses, config.robot_radius_m)
                team = result.to_dict()["team"]
                yielding = team.get("losses_mean_pct", {}).get("yielding", 0.0)
                robot_steps = result.series.poses.shape[0] * args.robots
                print(
                    f"| {world} | {strategy} | {args.robots} | {seed} | {robot_steps} "
                    f"| {touching} | {closest_m:.3f} | {yielding:.2f} "
                    f"| {team['coverage_mean_pct']:.2f} | {wall_s:.1f} |",
                    flush=True,
                )


if __name__ == "__main__":
    main()
