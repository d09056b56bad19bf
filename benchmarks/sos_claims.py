"""SOS against ARS and frontier: the paper's central claim, measured (a Markdown table).

    python benchmarks/sos_claims.py [--worlds world1 world2 world3] [--robots 8] [--seeds 10]
                                    [--k 0.6] [--workers 2] [--strategies sos ars frontier]
                                    [--param KEY=VALUE ...] [--out FILE.md] [--json FILE.json]

Runs every (world, strategy, seed) on the grid backend for the full τ (N = 8, k = 0.6:
τ = 521 steps), two worker processes at a time, and prints per world and pooled over the
three worlds: coverage in % of A(τ) as mean ± std pooled over the robots of all runs (the
paper's protocol, docs/metrics.md; the std is "sustainability"), the mean per-run std, the union
in % of the free cells, meetings per run, and for SOS its soft-obstacle counters (paths that
crossed others' regions because trapped, unexcused steps inside them). Seeds change the start
poses (jittered, random headings) and SOS's seeds, so each seed is a different run.

The claim (paper section IV, docs/paper-map.md): SOS's mean coverage is above ARS's and its std
below ARS's. The last lines say whether that holds, per world and pooled. ``--param`` values
go to SOS only (JSON values: numbers, true/false, "strings").
"""

from __future__ import annotations

import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from bullet_search.config import RunConfig
from bullet_search.experiments.summary import PAPER_COVERAGE
from bullet_search.simulation.run import run
from bullet_search.strategies.registry import default_registry

PAPER = {s: PAPER_COVERAGE[(8, s)] for s in ("sos", "ars")}  # N = 8, 150 runs, docs/paper-map.md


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
    out = result.strategy_outputs
    return {
        "world": world,
        "strategy": strategy,
        "seed": seed,
        "tau": result.tau,
        "coverage": [r.coverage_pct for r in result.robots],
        "union_pct": result.team.union_pct_of_free,
        "meetings": len(result.meetings),
        "soft_crossings": out.get("soft_crossings"),
        "intrusion_steps": out.get("intrusion_steps"),
        "decide_s": result.timing["phases_s"]["decide"],
        "wall_s": result.timing["wall_s"],
    }


def summarise(runs: list[dict]) -> dict:
    cov = np.array([c for r in runs for c in r["coverage"]])
    crossings = [r["soft_crossings"] for r in runs if r["soft_crossings"] is not None]
    intrusions = [r["intrusion_steps"] for r in runs if r["intrusion_steps"] is not None]
    return {
        "runs": len(runs),
        "mean": float(cov.mean()),
        "std": float(cov.std()),
        "within_std": float(np.mean([np.std(r["coverage"]) for r in runs])),
        "min": float(cov.min()),
        "union": float(np.mean([r["union_pct"] for r in runs])),
        "meetings": float(np.mean([r["meetings"] for r in runs])),
        "crossings": float(np.mean(crossings)) if crossings else None,
        "intrusions": float(np.mean(intrusions)) if intrusions else None,
        "decide_s": float(np.mean([r["decide_s"] for r in runs])),
        "wall_s": float(np.mean([r["wall_s"] for r in runs])),
    }


def _opt(value: float | None, fmt: str) -> str:
    return "—" if value is None else format(value, fmt)


def table(summaries: dict[tuple[str, str], dict]) -> str:
    head = (
        "| world | strategy | runs | coverage % of A(τ), mean ± std (pooled) | mean per-run std "
        "| min | union % of free | meetings / run | SOS trapped crossings / run "
        "| SOS unexcused steps in others' regions / run | decide s / run | wall s / run "
        "| paper (N = 8) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n"
    )
    rows = []
    for (world, name), s in summaries.items():
        paper = PAPER.get(name)
        rows.append(
            f"| {world} | {name} | {s['runs']} | **{s['mean']:.2f} ± {s['std']:.2f}** "
            f"| {s['within_std']:.2f} | {s['min']:.1f} | {s['union']:.1f} | {s['meetings']:.1f} "
            f"| {_opt(s['crossings'], '.1f')} | {_opt(s['intrusions'], '.1f')} "
            f"| {s['decide_s']:.2f} | {s['wall_s']:.2f} "
            f"| {'—' if paper is None else f'{paper[0]:.3f} ± {paper[1]:.3f}'} |\n"
        )
    return head + "".join(rows)


def verdicts(summaries: dict[tuple[str, str], dict], worlds: list[str]) -> list[str]:
    lines = []
    for world in [*worlds, "all"]:
        sos, ars = summaries.get((world, "sos")), summaries.get((world, "ars"))
        if sos is None or ars is None:
            continue
        mean_ok = sos["mean"] > ars["mean"]
        std_ok = sos["std"] < ars["std"]
        lines.append(
            f"- {world}: SOS mean {sos['mean']:.2f} {'>' if mean_ok else '<='} ARS "
            f"{ars['mean']:.2f}; SOS std {sos['std']:.2f} {'<' if std_ok else '>='} ARS "
            f"{ars['std']:.2f} -> claim {'holds' if mean_ok and std_ok else 'does NOT hold'}"
        )
    return lines


def parse_params(items: list[str]) -> dict:
    out = {}
    for item in items:
        key, _, raw = item.partition("=")
        try:
            out[key] = json.loads(raw)
        except json.JSONDecodeError:
            out[key] = raw
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--worlds", nargs="+", default=["world1", "world2", "world3"])
    p.add_argument("--robots", type=int, default=8)
    p.add_argument("--strategies", nargs="+", default=["sos", "ars", "frontier"])
    p.add_argument("--k", type=float, default=0.6)
    p.add_argument("--seeds", type=int, default=10)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="an SOS strategy parameter (JSON value), repeatable",
    )
    p.add_argument("--out", default=None, help="also write the Markdown to this file")
    p.add_argument("--json", default=None, help="also write every run's numbers to this file")
    args = p.parse_args()
    known = default_registry().names()
    names = [s for s in args.strategies if s in known]
    missing = [s for s in args.strategies if s not in known]
    sos_params = parse_params(args.param)
    jobs = [
        (world, name, args.robots, seed, args.k, sos_params if name == "sos" else {})
        for world in args.worlds
        for name in names
        for seed in range(args.seeds)
    ]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        results = list(pool.map(measure, jobs))
    summaries = {}
    for world in [*args.worlds, "all"]:
        for name in names:
            runs = [
                r
                for r in results
                if r["strategy"] == name and (world == "all" or r["world"] == world)
            ]
            summaries[(world, name)] = summarise(runs)
    tau = results[0]["tau"] if results else None
    lines = [
        f"SOS claims: worlds {', '.join(args.worlds)}, N = {args.robots}, k = {args.k} "
        f"(τ = {tau} steps), grid backend, seeds 0-{args.seeds - 1}, {args.workers} worker "
        f"processes ({time.perf_counter() - t0:.0f} s wall)"
        + (f"; SOS parameters {sos_params}" if sos_params else "")
        + "\n",
        table(summaries),
        "\n".join(verdicts(summaries, args.worlds)) + "\n",
    ]
    if missing:
        lines.append(f"Not registered (not measured): {', '.join(missing)}\n")
    text = "\n".join(lines)
    print(text)
    if args.out:
        with open(args.out, "w", encoding="utf-8") as fh:
            fh.write(text)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(results, fh, indent=1)


if __name__ == "__main__":
    main()
