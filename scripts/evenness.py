"""Per-robot coverage, its within-run std and the loss buckets of seeded grid runs
(docs/paper-map.md, "PRS: where the paper is silent"; docs/metrics.md for the buckets)::

    python scripts/evenness.py --strategy prs --robots 2 --seeds 0-9 > prs-n2.jsonl

One JSON line per run: world, N, seed, every robot's coverage and loss buckets (% of A(τ)),
the within-run std (population) and the largest ``idle`` bucket; then one summary line per
world and N: the mean within-run std, the pooled mean ± std over all robots (as the issue's
tables) and the largest idle bucket of any robot.
"""

from __future__ import annotations

import argparse
import json
import statistics
from typing import Any

from bullet_search.config import RunConfig
from bullet_search.simulation.run import run
from bullet_search.world.resolve import resolve_config


def seed_list(text: str) -> list[int]:
    """'0-9' or '0,3,5' -> seeds."""
    if "-" in text:
        lo, hi = text.split("-")
        return list(range(int(lo), int(hi) + 1))
    return [int(s) for s in text.split(",")]


def one_run(strategy: str, world: str, robots: int, seed: int) -> dict[str, Any]:
    config = RunConfig(world=world, strategy=strategy, robots=robots, backend="grid", seed=seed)
    result = run(resolve_config(config))
    coverage = [float(r.coverage_pct) for r in result.robots]
    losses = [{k: round(float(v), 2) for k, v in r.losses.pct.items()} for r in result.robots]
    counts = (result.strategy_outputs or {}).get("counts", {})
    return {
        "strategy": strategy,
        "world": world,
        "robots": robots,
        "seed": seed,
        "coverage_pct": [round(c, 2) for c in coverage],
        "std_pct": round(statistics.pstdev(coverage), 3),
        "idle_max_pct": max(p["idle"] for p in losses),
        "losses_pct": losses,
        "counts": counts,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--strategy", default="prs")
    ap.add_argument("--worlds", default="world1,world2,world3")
    ap.add_argument("--robots", default="2", help="comma-separated team sizes")
    ap.add_argument("--seeds", default="0-9", help="'0-9' or '0,3,5'")
    args = ap.parse_args()
    for n in [int(x) for x in args.robots.split(",")]:
        for world in args.worlds.split(","):
            rows = []
            for seed in seed_list(args.seeds):
                row = one_run(args.strategy, world, n, seed)
                rows.append(row)
                print(json.dumps(row), flush=True)
            pooled = [c for r in rows for c in r["coverage_pct"]]
            summary = {
                "summary": True,
                "strategy": args.strategy,
                "world": world,
                "robots": n,
                "runs": len(rows),
                "mean_within_run_std_pct": round(statistics.mean(r["std_pct"] for r in rows), 3),
                "pooled_mean_pct": round(statistics.mean(pooled), 3),
                "pooled_std_pct": round(statistics.pstdev(pooled), 3),
                "idle_max_pct": max(r["idle_max_pct"] for r in rows),
            }
            print(json.dumps(summary), flush=True)


if __name__ == "__main__":
    main()
