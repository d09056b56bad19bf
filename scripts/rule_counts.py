"""Print the ARS / PRS rule counters of seeded grid runs (docs/paper-map.md, "ARS and PRS
rules in real runs")::

    python scripts/rule_counts.py --robots 8 --seeds 0 1 2 3 4 > counts.jsonl

One JSON line per run: strategy, world, seed, ``strategy_outputs["counts"]``, PRS's
``a_steps`` and ``interval_steps``, and the team's coverage mean and std (% of A(τ));
then one summary line per strategy and world (means per run).
"""

from __future__ import annotations

import argparse
import json
import statistics
from collections import defaultdict
from typing import Any

from bullet_search.config import RunConfig
from bullet_search.simulation.run import run


def one_run(strategy: str, world: str, seed: int, robots: int) -> dict[str, Any]:
    result = run(
        RunConfig(world=world, strategy=strategy, robots=robots, backend="grid", seed=seed)
    )
    d = result.to_dict()
    out = d["strategy_outputs"]
    return {
        "strategy": strategy,
        "world": world,
        "seed": seed,
        "counts": out["counts"],
        "a_steps": out.get("a_steps"),
        "interval_steps": out.get("interval_steps"),
        "coverage_mean_pct": d["team"]["coverage_mean_pct"],
        "coverage_std_pct": d["team"]["coverage_std_pct"],
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--strategies", nargs="+", default=["ars", "prs"])
    ap.add_argument("--worlds", nargs="+", default=["world1", "world2", "world3"])
    ap.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2, 3, 4])
    ap.add_argument("--robots", type=int, default=8)
    args = ap.parse_args()
    rows: dict[tuple[str, str], list[dict[str, Any]]] = defaultdict(list)
    for strategy in args.strategies:
        for world in args.worlds:
            for seed in args.seeds:
                row = one_run(strategy, world, seed, args.robots)
                rows[(strategy, world)].append(row)
                print(json.dumps(row), flush=True)
    for (strategy, world), rs in sorted(rows.items()):
        means = {k: statistics.mean(r["counts"][k] for r in rs) for k in rs[0]["counts"]}
        cov = statistics.mean(r["coverage_mean_pct"] for r in rs)
        print(json.dumps({"summary": [strategy, world], "coverage_mean_pct": cov, **means}))


if __name__ == "__main__":
    main()
