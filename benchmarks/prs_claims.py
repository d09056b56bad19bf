"""PRS against ARS and frontier: coverage, sustainability and interruptibility (a Markdown table).

    python benchmarks/prs_claims.py [--world world2] [--robots 2 8] [--seeds 10] [--workers 2]
                                    [--strategies prs ars frontier] [--out FILE.md]

Runs every (strategy, N, seed) on the grid backend for the full τ (k = 0.6 by default), two
worker processes at a time, and prints a Markdown table: coverage in % of A(τ) as mean ± std
pooled over the robots of all runs (the paper's protocol, docs/metrics.md), the mean of the
per-run std (sustainability within a team), and the interrupted share of τ split into its
causes (meetings, driving back to a rendezvous, waiting there). "+ outbound" adds, for PRS, the
steps spent driving out again from a rendezvous point before sensing anything new (reported
by the strategy, not counted as interrupted by default). The paper's numbers are beside them:
N = 2 is its one-shot experiment, N = 8 its 150-run statistics; it says interruptibility took
about 49 % of the search time for PRS with N = 2. Seeds change the start poses (the run's
generator draws them), so each seed is a different run.
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from bullet_search.config import RunConfig
from bullet_search.experiments.summary import PAPER_COVERAGE
from bullet_search.simulation.run import run
from bullet_search.strategies.registry import default_registry

PAPER = PAPER_COVERAGE  # (N, strategy) -> (mean, std) % of A(τ), docs/paper-map.md
CAUSES = ("meeting", "rendezvous_travel", "rendezvous_wait")


def measure(job: tuple[str, str, int, int, float, dict]) -> dict:
    """One run's numbers (runs in a worker process)."""
    world, strategy, robots, seed, k, params = job
    config = RunConfig(
        world=world,
        strategy=strategy,
        robots=robots,
        seed=seed,
        k=k,
        backend="grid",
        strategy_params=params,
    )
    result = run(config)
    tau = result.tau
    outbound = result.strategy_outputs.get("outbound_steps", {})
    causes = {
        c: [100.0 * (r.interrupted_breakdown_steps or {}).get(c, 0) / tau for r in result.robots]
        for c in CAUSES
    }
    return {
        "strategy": strategy,
        "robots": robots,
        "seed": seed,
        "tau": tau,
        "coverage": [r.coverage_pct for r in result.robots],
        "interrupted": [r.interrupted_pct for r in result.robots],
        "outbound": [100.0 * outbound.get(str(r.id), 0) / tau for r in result.robots],
        "causes": causes,
        "rendezvous": len(result.strategy_outputs.get("rendezvous", [])),
        "meetings": len(result.meetings),
        "wall_s": result.timing["wall_s"],
    }


def summarise(runs: list[dict]) -> dict:
    cov = np.array([c for r in runs for c in r["coverage"]])
    inter = np.array([c for r in runs for c in r["interrupted"]])
    out = np.array([c for r in runs for c in r["outbound"]])
    return {
        "runs": len(runs),
        "tau": runs[0]["tau"],
        "mean": float(cov.mean()),
        "std": float(cov.std()),
        "within_std": float(np.mean([np.std(r["coverage"]) for r in runs])),
        "interrupted": float(inter.mean()),
        "with_outbound": float((inter + out).mean()),
        "causes": {c: float(np.mean([v for r in runs for v in r["causes"][c]])) for c in CAUSES},
        "rendezvous": float(np.mean([r["rendezvous"] for r in runs])),
        "with_rv": [r for r in runs if r["rendezvous"] > 0],
        "meetings": float(np.mean([r["meetings"] for r in runs])),
    }


def table(summaries: dict[tuple[int, str], dict]) -> str:
    head = (
        "| N | τ | strategy | runs | coverage % of A(τ), mean ± std (pooled) | mean per-run std "
        "| interrupted % of τ | meeting / travel / wait | + outbound | rendezvous / run "
        "| meetings / run | runs with a rendezvous: n, coverage, interrupted % | paper coverage |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n"
    )
    rows = []
    for (n, name), s in summaries.items():
        paper = PAPER.get((n, name))
        c = s["causes"]
        rv_runs = s["with_rv"]
        if rv_runs:
            rv_cov = np.array([v for r in rv_runs for v in r["coverage"]])
            rv_int = np.mean([v for r in rv_runs for v in r["interrupted"]])
            rv_text = f"{len(rv_runs)}, {rv_cov.mean():.2f} ± {rv_cov.std():.2f}, {rv_int:.1f}"
        else:
            rv_text = "0"
        rows.append(
            f"| {n} | {s['tau']} | {name} | {s['runs']} | **{s['mean']:.2f} ± {s['std']:.2f}** "
            f"| {s['within_std']:.2f} | **{s['interrupted']:.1f}** "
            f"| {c['meeting']:.1f} / {c['rendezvous_travel']:.1f} / {c['rendezvous_wait']:.1f} "
            f"| {s['with_outbound']:.1f} | {s['rendezvous']:.1f} | {s['meetings']:.1f} "
            f"| {rv_text} | {'—' if paper is None else f'{paper[0]:.3f} ± {paper[1]:.3f}'} |\n"
        )
    return head + "".join(rows)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--world", default="world2")
    p.add_argument("--robots", type=int, nargs="+", default=[2, 8])
    p.add_argument("--strategies", nargs="+", default=["prs", "ars", "frontier"])
    p.add_argument("--k", type=float, default=0.6)
    p.add_argument("--seeds", type=int, default=10)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="a PRS strategy parameter (int, float or true/false), repeatable",
    )
    p.add_argument("--out", default=None, help="also write the Markdown to this file")
    args = p.parse_args()
    known = default_registry().names()
    names = [s for s in args.strategies if s in known]
    missing = [s for s in args.strategies if s not in known]
    prs_params: dict = {}
    for item in args.param:
        key, _, raw = item.partition("=")
        low = raw.lower()
        prs_params[key] = (
            (low == "true")
            if low in ("true", "false")
            else (float(raw) if "." in raw else int(raw))
        )
    jobs = [
        (args.world, name, n, seed, args.k, prs_params if name == "prs" else {})
        for n in args.robots
        for name in names
        for seed in range(args.seeds)
    ]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        results = list(pool.map(measure, jobs))
    summaries = {}
    for n in args.robots:
        for name in names:
            runs = [r for r in results if r["robots"] == n and r["strategy"] == name]
            summaries[(n, name)] = summarise(runs)
    lines = [
        f"PRS claims on {args.world}, grid backend, k = {args.k}, full τ, seeds "
        f"0-{args.seeds - 1}, {args.workers} worker processes "
        f"({time.perf_counter() - t0:.0f} s wall)"
        + (f"; PRS parameters {prs_params}" if prs_params else "")
        + "\n",
        table(summaries),
    ]
    if missing:
        lines.append(f"\nNot registered (not measured): {', '.join(missing)}\n")
    text = "\n".join(lines)
    print(text)
    if args.out:
        with open(args.out, "w", encoding="utf-8") as fh:
            fh.write(text)


if __name__ == "__main__":
    main()
