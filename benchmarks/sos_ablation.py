"""The SOS ablation: the paper's SOS against each named variant, one at a time, and ARS.

    python benchmarks/sos_ablation.py run [--robots 8] [--seeds 0-9] [--worlds world1 ...]
                                          [--variants paper map keep ...] [--runs FILE.jsonl]
    python benchmarks/sos_ablation.py table [--runs FILE.jsonl ...] [--out FILE.md]

``run`` runs every (seed, world, variant) on the grid backend for the full tau, one process
(the machine is shared), and appends one JSON line per run to ``--runs`` (skipping runs already
there, so an interrupted batch resumes). ``table`` prints, per N and variant, coverage in % of
A(tau) as mean +- std pooled over the robots of all runs (the paper's protocol; the std is its
"sustainability"), per world and pooled, and the SOS counters per run (fresh regions, margins,
trapped crossings, regions kept / reassigned, roaming starts) with the robots' travel share.
Variants (``strategies/sos/sos_params.py``): ``paper`` (the defaults), ``map``
(``world_extent=map``), ``keep`` (``reassign=keep``), ``dijkstra`` (``travel=dijkstra``),
``reach`` (``fresh_reach_share=0.5``), ``shared`` (``margin_layout=shared``), ``sizing``
(``sizing=mean``: recorded as ``sizing=travel`` before issue #15 made each region's own way the
default), ``eq7`` (``sizing=eq7``), ``plus`` (the ``sos-plus`` bundle), and ``ars`` (ARS
defaults). The ``paper`` rows of the committed ``.jsonl`` files predate issue #15 (they are
today's ``eq7`` without the lanes fitted to sensed walls).
"""

from __future__ import annotations

import argparse
import json
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

from bullet_search.config import RunConfig
from bullet_search.simulation.run import run

VARIANTS: dict[str, tuple[str, dict]] = {
    "paper": ("sos", {}),
    "map": ("sos", {"world_extent": "map"}),
    "keep": ("sos", {"reassign": "keep"}),
    "dijkstra": ("sos", {"travel": "dijkstra"}),
    "reach": ("sos", {"fresh_reach_share": 0.5}),
    "shared": ("sos", {"margin_layout": "shared"}),
    "sizing": ("sos", {"sizing": "mean"}),
    "eq7": ("sos", {"sizing": "eq7"}),
    "plus": ("sos-plus", {}),
    "ars": ("ars", {}),
}
COUNTS = (
    "fresh_regions",
    "margins",
    "trapped_crossings",
    "regions_kept",
    "regions_reassigned",
    "roam_starts",
)


def measure(world: str, variant: str, robots: int, seed: int) -> dict:
    strategy, params = VARIANTS[variant]
    config = RunConfig(
        world=world,
        strategy=strategy,
        robots=robots,
        seed=seed,
        backend="grid",
        strategy_params=params,
    )
    t0 = time.perf_counter()
    result = run(config)
    out = result.strategy_outputs or {}
    counts = out.get("counts", {})
    return {
        "world": world,
        "variant": variant,
        "robots": robots,
        "seed": seed,
        "tau": result.tau,
        "coverage": [r.coverage_pct for r in result.robots],
        "meetings": len(result.meetings),
        "counts": {
            k: counts.get(k)
            for k in (*COUNTS, "travel_steps", "idle_steps", "stuck", "no_progress_replans")
        },
        "phase_steps": out.get("phase_steps"),
        "wall_s": round(time.perf_counter() - t0, 2),
    }


def _seeds(text: str) -> list[int]:
    if "-" in text:
        a, b = text.split("-")
        return list(range(int(a), int(b) + 1))
    return [int(s) for s in text.split(",")]


def cmd_run(args: argparse.Namespace) -> None:
    path = Path(args.runs)
    done = set()
    if path.exists():
        for line in path.read_text().splitlines():
            d = json.loads(line)
            done.add((d["world"], d["variant"], d["robots"], d["seed"]))
    with path.open("a") as fh:
        for seed in _seeds(args.seeds):
            for world in args.worlds:
                for variant in args.variants:
                    key = (world, variant, args.robots, seed)
                    if key in done:
                        continue
                    row = measure(world, variant, args.robots, seed)
                    fh.write(json.dumps(row) + "\n")
                    fh.flush()
                    print(
                        f"{world} {variant} N={args.robots} seed={seed}: "
                        f"{np.mean(row['coverage']):.1f} ({row['wall_s']} s)",
                        flush=True,
                    )


def _cell(values: list[float]) -> str:
    return f"{np.mean(values):.1f} ± {np.std(values):.1f}" if values else "-"


def table(rows: list[dict]) -> str:
    by: dict[tuple[int, str], list[dict]] = defaultdict(list)
    for d in rows:
        by[(d["robots"], d["variant"])].append(d)
    worlds = sorted({d["world"] for d in rows})
    lines = []
    for n in sorted({d["robots"] for d in rows}):
        lines += [
            f"### N = {n}",
            "",
            "| variant | runs | " + " | ".join(worlds) + " | pooled | "
            "fresh | margins | trapped | kept | reassigned | roam | travel % | meetings |",
            "|---|---|" + "---|" * (len(worlds) + 1) + "---|---|---|---|---|---|---|---|",
        ]
        for variant in VARIANTS:
            runs = by.get((n, variant))
            if not runs:
                continue
            per_world = [
                _cell([c for d in runs if d["world"] == w for c in d["coverage"]]) for w in worlds
            ]
            pooled = _cell([c for d in runs for c in d["coverage"]])
            counts = []
            for k in COUNTS:
                vals = [d["counts"][k] for d in runs if d["counts"].get(k) is not None]
                counts.append(f"{np.mean(vals):.2f}" if vals else "-")
            travel = [
                d["counts"]["travel_steps"] / (d["tau"] * d["robots"])
                for d in runs
                if d["counts"].get("travel_steps") is not None
            ]
            share = f"{100 * np.mean(travel):.0f}" if travel else "-"
            meetings = f"{np.mean([d['meetings'] for d in runs]):.1f}"
            seeds = len({d["seed"] for d in runs})
            lines.append(
                f"| {variant} | {len(runs)} ({seeds} seeds) | "
                + " | ".join(per_world)
                + f" | {pooled} | "
                + " | ".join(counts)
                + f" | {share} | {meetings} |"
            )
        lines.append("")
    return "\n".join(lines)


def verdicts(rows: list[dict], variant: str = "paper") -> str:
    """Per N and world: does ``variant`` beat ARS in mean and in std (the paper's claim)?"""
    lines = []
    for n in sorted({d["robots"] for d in rows}):
        for world in [*sorted({d["world"] for d in rows}), "pooled"]:

            def cov(v: str, n: int = n, world: str = world) -> list[float]:
                return [
                    c
                    for d in rows
                    if d["robots"] == n and d["variant"] == v and world in ("pooled", d["world"])
                    for c in d["coverage"]
                ]

            s, a = cov(variant), cov("ars")
            if not s or not a:
                continue
            mean_ok, std_ok = np.mean(s) > np.mean(a), np.std(s) < np.std(a)
            lines.append(
                f"- N = {n}, {world}: {variant} {np.mean(s):.1f} ± {np.std(s):.1f} vs ARS "
                f"{np.mean(a):.1f} ± {np.std(a):.1f}: mean {'higher' if mean_ok else 'LOWER'}, "
                f"std {'smaller' if std_ok else 'LARGER'}"
            )
    return "\n".join(lines)


def cmd_table(args: argparse.Namespace) -> None:
    rows = [json.loads(line) for p in args.runs for line in Path(p).read_text().splitlines()]
    text = table(rows) + "\n" + verdicts(rows) + "\n\n" + verdicts(rows, "plus")
    if args.out:
        Path(args.out).write_text(text + "\n")
    print(text)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--robots", type=int, default=8)
    r.add_argument("--seeds", default="0-9")
    r.add_argument("--worlds", nargs="+", default=["world1", "world2", "world3"])
    r.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    r.add_argument("--runs", default="benchmarks/sos_ablation_runs.jsonl")
    t = sub.add_parser("table")
    t.add_argument("--runs", nargs="+", default=["benchmarks/sos_ablation_runs.jsonl"])
    t.add_argument("--out", default=None)
    args = parser.parse_args()
    (cmd_run if args.cmd == "run" else cmd_table)(args)


if __name__ == "__main__":
    main()
