"""Where an SOS robot's A(τ) goes, phase by phase: a Markdown table per world and N.

    python benchmarks/sos_phase_losses.py [--worlds world1,open] [--robots 8,2]
        [--seeds 0-4] [--backend grid]

Each step, every robot's change in each loss bucket (``LossLedger``, docs/metrics.md) is
booked to what the robot was doing when the step began: ``travel`` (its region farther than
2 r: the coverer not yet near), ``lanes`` (on the zigzag, on a lane run), ``detour`` (on the
zigzag, going round an obstacle), ``margin``, ``remnants``, ``roam``, ``meeting`` (frozen),
``start`` (the first sensing) and ``other``. Rows: the share of robot-steps in that phase and
its buckets in points of A(τ), the mean over the robots of all runs (so a row's buckets sum
to the points of A(τ) that phase took). ``benchmarks/results-coverage.md`` quotes it.
"""

from __future__ import annotations

import argparse
import collections

import numpy as np

from bullet_search.backends import make_backend
from bullet_search.config import RunConfig
from bullet_search.metrics.losses import BUCKETS
from bullet_search.simulation.loop import Simulation
from bullet_search.strategies.registry import default_registry
from bullet_search.world.loader import load_world
from bullet_search.world.resolve import resolve_config

SHOWN = ("covered", "obstacle", "others", "own", "outside", "shadow", "slow", "meeting", "slack")


def phase_of(agent: object, frozen: bool) -> str:
    """What the robot is doing as the step begins (module docstring)."""
    if frozen:
        return "meeting"
    phase = getattr(agent, "phase", "other")
    cov = getattr(agent, "margin_coverer" if phase == "margin" else "coverer", None)
    if phase in ("cover", "margin") and cov is not None:
        if not cov.near:
            return "travel"
        if phase == "margin":
            return "margin"
        return "detour" if cov.zigzag.detouring else "lanes"
    return phase if phase in ("remnants", "roam", "start") else "other"


def split_run(config: RunConfig) -> tuple[dict[str, np.ndarray], collections.Counter, float]:
    """Per phase the summed bucket changes (cells), the robot-steps, and the run's N A(τ)."""
    config = resolve_config(config)
    backend = make_backend(config.backend)
    try:
        sim = Simulation(config, load_world(config.world), backend, default_registry())
        n = config.robots
        books: dict[str, np.ndarray] = collections.defaultdict(lambda: np.zeros(len(BUCKETS)))
        steps: collections.Counter = collections.Counter()
        before = sim.ledger.buckets.copy()
        for i in range(n):  # the first sensing, booked at set-up
            books["start"] += before[i]
        while sim.step_index < sim.steps_total:
            t = sim.step_index
            doing = [phase_of(sim.agents[i], sim.robots[i].frozen(t)) for i in range(n)]
            sim.step()
            after = sim.ledger.buckets
            for i, what in enumerate(doing):
                books[what] += after[i] - before[i]
                steps[what] += 1
            before = after.copy()
        # what finish() adds at the end (A(τ) truncation, steps not run) goes to "other"
        final = np.array(
            [[r[b] for b in BUCKETS] for r in sim.ledger.finish(sim.tau, sim.area_max)]
        )
        books["other"] += (final - before).sum(axis=0)
        return books, steps, float(sim.area_max * n)
    finally:
        backend.close()


def seeds_arg(text: str) -> list[int]:
    if "-" in text:
        lo, hi = (int(v) for v in text.split("-"))
        return list(range(lo, hi + 1))
    return [int(v) for v in text.split(",")]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--worlds", default="world1,open")
    ap.add_argument("--robots", default="8,2")
    ap.add_argument("--seeds", default="0-4", help="e.g. 0-4 or 0,3,5")
    ap.add_argument("--backend", default="grid", choices=("grid", "bullet"))
    args = ap.parse_args()
    for world in args.worlds.split(","):
        for n in (int(v) for v in args.robots.split(",")):
            books: dict[str, np.ndarray] = collections.defaultdict(lambda: np.zeros(len(BUCKETS)))
            steps: collections.Counter = collections.Counter()
            area = 0.0
            seeds = seeds_arg(args.seeds)
            for seed in seeds:
                cfg = RunConfig(
                    world=world, strategy="sos", robots=n, seed=seed, backend=args.backend
                )
                b, s, a = split_run(cfg)
                for k, v in b.items():
                    books[k] += v
                steps.update(s)
                area += a
            total_steps = sum(steps.values())
            print(f"\n{world}, N = {n}, {args.backend}, seeds {args.seeds} (points of A(τ))\n")
            print("| phase | steps % | " + " | ".join(SHOWN) + " | all |")
            print("|---|---|" + "---|" * (len(SHOWN) + 1))
            for phase, v in sorted(books.items(), key=lambda kv: -steps[kv[0]]):
                pts = 100.0 * v / area
                cells = " | ".join(f"{pts[BUCKETS.index(b)]:.2f}" for b in SHOWN)
                share = 100.0 * steps[phase] / total_steps if total_steps else 0.0
                print(f"| {phase} | {share:.1f} | {cells} | {pts.sum():.2f} |")


if __name__ == "__main__":
    main()
