"""CPU seconds of one strategy's decide step (``Agent.act``), before and after, alternating.

    python benchmarks/decide_cpu.py --baseline DIR [--backend grid] [--strategy sos] [--repeat 3]

The loop's ``timing.phases_s["decide"]`` is wall-clock time: on a shared machine it counts the
time other processes held the core. This script times every ``act`` call of the strategy's
agents with ``time.thread_time`` (CPU time of the simulating thread) in a fresh process per
run -- the baseline checkout (``PYTHONPATH=DIR``) and this one alternating -- and prints both
per run and the medians. The run is the design card (``--world world2``, 3 robots, full tau).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

from bytecode import ensure_bytecode  # benchmarks/ is on sys.path (a folder of scripts)

HERE = Path(__file__).resolve().parents[1]


def worker(world: str, strategy: str, backend: str) -> None:
    """One run in this process; prints a JSON line: act CPU s, run CPU s, decide wall s."""
    import time

    from bullet_search.config import RunConfig
    from bullet_search.simulation.run import run
    from bullet_search.strategies.base import Agent

    spent = [0.0]
    wrapped: set[type] = set()

    def wrap(cls: type) -> None:
        if cls in wrapped or "act" not in cls.__dict__:
            return
        wrapped.add(cls)
        inner = cls.__dict__["act"]

        def act(self: object, view: object) -> object:
            t0 = time.thread_time()
            try:
                return inner(self, view)
            finally:
                spent[0] += time.thread_time() - t0

        cls.act = act  # type: ignore[attr-defined]

    def subclasses(cls: type) -> list[type]:
        out = []
        for sub in cls.__subclasses__():
            out += [sub, *subclasses(sub)]
        return out

    from bullet_search.strategies.registry import default_registry

    default_registry().get(strategy)  # imports the strategy's modules (its Agent classes)
    for cls in subclasses(Agent):
        wrap(cls)
    t0 = time.process_time()
    result = run(RunConfig(world=world, strategy=strategy, backend=backend))
    cpu = time.process_time() - t0
    decide = float(result.timing["phases_s"]["decide"])
    print(json.dumps({"act_cpu_s": spent[0], "run_cpu_s": cpu, "decide_wall_s": decide}))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", type=Path)
    ap.add_argument("--world", default="world2")
    ap.add_argument("--strategy", default="sos")
    ap.add_argument("--backend", default="grid", choices=("grid", "bullet"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        worker(args.world, args.strategy, args.backend)
        return 0
    if args.baseline is None:
        ap.error("--baseline DIR is required")
    ensure_bytecode(args.baseline.resolve())
    ensure_bytecode(HERE)
    runs: dict[str, list[dict[str, float]]] = {"before": [], "after": []}
    for i in range(args.repeat):
        for name, code in (("before", args.baseline.resolve()), ("after", HERE)):
            cmd = [sys.executable, str(Path(__file__).resolve()), "--worker"]
            cmd += ["--world", args.world, "--strategy", args.strategy, "--backend", args.backend]
            env = {**os.environ, "PYTHONPATH": str(code)}
            out = subprocess.run(cmd, env=env, check=True, capture_output=True, text=True)
            rec = json.loads(out.stdout.strip().splitlines()[-1])
            runs[name].append(rec)
            print(f"{name} #{i + 1}: " + ", ".join(f"{k} {v:.2f}" for k, v in rec.items()))
    for name, recs in runs.items():
        med = {k: statistics.median(r[k] for r in recs) for k in recs[0]}
        print(f"median {name}: " + ", ".join(f"{k} {v:.2f}" for k, v in med.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
