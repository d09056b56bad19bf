"""ARS versus uncoordinated frontier exploration: coverage over seeds (a Markdown table).

    python benchmarks/ars_vs_frontier.py [--world world2] [--robots 4] [--k 0.6] [--seeds 10]

Runs both strategies on the grid backend for the full τ, for each seed, in two start modes:

- ``fixed``: the world's own start lattice (``world.start.start_poses`` is deterministic and
  neither strategy draws random numbers, so every seed gives the same run — the table says so);
- ``jittered``: per seed, the start area's centre is moved by a draw from that seed's generator
  (x by U(-4, 4) m, y by U(-0.5, 1.0) m; world2's start stays by the south wall), so that the
  "mean ± std pooled over robots" of docs/metrics.md pools genuinely different runs.

Coverage is % of A(τ), mean ± std pooled over all robots of all runs (the paper's protocol).
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

import numpy as np

from bullet_search.config import RunConfig
from bullet_search.simulation.run import run
from bullet_search.world.loader import load_world
from bullet_search.world.model import World
from bullet_search.world.raster import rasterize_obstacles
from bullet_search.world.start import start_poses

STRATEGIES = ("frontier", "ars")
JITTER_X_M = (-4.0, 4.0)
JITTER_Y_M = (-0.5, 1.0)


def jittered_world(world: World, seed: int, robots: int) -> World:
    """The world with its start area moved by the seed's draw (start cells checked free)."""
    rng = np.random.default_rng(seed)
    dx = float(rng.uniform(*JITTER_X_M))
    dy = float(rng.uniform(*JITTER_Y_M))
    cx, cy = world.start_area.center_m
    moved = replace(world, start_area=replace(world.start_area, center_m=(cx + dx, cy + dy)))
    occupied = rasterize_obstacles(moved)
    for x, y, _ in start_poses(moved, robots):
        row, col = int(y / world.cell_m), int(x / world.cell_m)
        if not (0 <= row < world.rows and 0 <= col < world.cols) or occupied[row, col]:
            raise ValueError(f"seed {seed}: jittered start ({x:.2f}, {y:.2f}) is not free")
    return moved


def measure(world: World, config: RunConfig) -> dict:
    """One run's numbers for the table."""
    result = run(config, world=world)
    members = [m["members"] for m in result.meetings]
    return {
        "coverage": [r.coverage_pct for r in result.robots],
        "interrupted": [r.interrupted_pct for r in result.robots],
        "union_pct": result.team.union_pct_of_free,
        "meetings": len(members),
        "split": len(result.strategy_outputs.get("sectors", [])),
        "tau": result.tau,
        "signature": tuple(result.robots[i].coverage_cells for i in range(len(result.robots))),
    }


def summarise(runs: list[dict]) -> dict:
    cov = np.array([c for r in runs for c in r["coverage"]])
    return {
        "runs": len(runs),
        "distinct": len({r["signature"] for r in runs}),
        "mean": float(cov.mean()),
        "std": float(cov.std()),
        "min": float(cov.min()),
        "max": float(cov.max()),
        "union": float(np.mean([r["union_pct"] for r in runs])),
        "meetings": float(np.mean([r["meetings"] for r in runs])),
        "with_sector": float(np.mean([r["split"] for r in runs])),
        "interrupted": float(np.mean([i for r in runs for i in r["interrupted"]])),
    }


def table(rows: list[tuple[str, str, dict]], robots: int) -> str:
    head = (
        "| start | strategy | runs (distinct) | coverage % of A(τ), mean ± std | min – max "
        "| union % of free | meetings / run | robots with a sector | interrupted % |\n"
        "|---|---|---|---|---|---|---|---|---|\n"
    )
    body = "".join(
        f"| {mode} | {name} | {s['runs']} ({s['distinct']}) | **{s['mean']:.2f} ± {s['std']:.2f}**"
        f" | {s['min']:.1f} – {s['max']:.1f} | {s['union']:.2f} | {s['meetings']:.1f} "
        f"| {s['with_sector']:.1f} / {robots} | {s['interrupted']:.2f} |\n"
        for mode, name, s in rows
    )
    return head + body


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--world", default="world2")
    p.add_argument("--robots", type=int, default=4)
    p.add_argument("--k", type=float, default=0.6)
    p.add_argument("--seeds", type=int, default=10)
    p.add_argument("--modes", default="fixed,jittered", help="comma list: fixed, jittered")
    p.add_argument("--out", default=None, help="also write the Markdown table to this file")
    args = p.parse_args()
    base = load_world(args.world)
    t0 = time.perf_counter()
    rows = []
    for mode in args.modes.split(","):
        for name in STRATEGIES:
            runs = []
            for seed in range(args.seeds):
                world = base if mode == "fixed" else jittered_world(base, seed, args.robots)
                config = RunConfig(
                    world=args.world,
                    strategy=name,
                    robots=args.robots,
                    seed=seed,
                    k=args.k,
                    backend="grid",
                )
                runs.append(measure(world, config))
            rows.append((mode, name, summarise(runs)))
    tau = runs[-1]["tau"]
    text = (
        f"ARS vs frontier on {args.world}, N = {args.robots}, k = {args.k} (τ = {tau} steps), "
        f"grid backend, seeds 0-{args.seeds - 1}; pooled over robots of all runs "
        f"({time.perf_counter() - t0:.0f} s)\n\n" + table(rows, args.robots)
    )
    print(text)
    if args.out:
        with open(args.out, "w", encoding="utf-8") as fh:
            fh.write(text)


if __name__ == "__main__":
    main()
