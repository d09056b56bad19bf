"""The paper preset's wall time: `python benchmarks/paper_preset.py [--backend grid] [--seeds 2]`.

Runs ``bullet-search sweep --preset paper`` on a sample and extrapolates to the whole protocol
(912 runs: world1-3 x sos, ars, prs x N = 8, 10 x 50 seeds = 900 statistics runs, plus 12
one-shot runs on world1 for N = 2, 3, 4, 7), in two timed parts, each a fresh sweep into a
temporary database with ``--jobs`` workers (default 2):

  * the one-shot part (``--robots 2,3,4,7``, 12 runs), timed whole;
  * the statistics part on the first ``--seeds`` seeds (``--robots 8,10``: 18 runs per seed),
    scaled by 50 / seeds.

``--baseline DIR`` times another checkout too (PYTHONPATH=DIR), alternating part by part, for a
before/after comparison in one session. Prints one JSON line per part and a summary.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bytecode import ensure_bytecode  # benchmarks/ is on sys.path (a folder of scripts)

REPO = Path(__file__).resolve().parent.parent
SEEDS_IN_PROTOCOL = 50


def sweep(pythonpath: Path, backend: str, robots: str, seeds: int, jobs: int) -> dict:
    env = dict(os.environ, PYTHONPATH=str(pythonpath))
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "bullet_search.cli.main", "sweep", "--preset", "paper"]
        cmd += ["--backend", backend, "--robots", robots, "--seeds", str(seeds)]
        cmd += ["--jobs", str(jobs), "--db", str(Path(tmp) / "sweep.db"), "--quiet"]
        ru0, t0 = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
        proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
        wall = time.perf_counter() - t0
        ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        return {"error": (proc.stderr or proc.stdout).strip()[-300:]}
    cpu = (ru1.ru_utime + ru1.ru_stime) - (ru0.ru_utime + ru0.ru_stime)
    return {"wall_s": round(wall, 1), "cpu_s": round(cpu, 1), "load": os.getloadavg()[0]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--backend", default="grid", choices=("grid", "bullet"))
    ap.add_argument("--seeds", type=int, default=2, help="seeds of the statistics sample")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--baseline", type=Path, default=None)
    args = ap.parse_args()
    checkouts = [("after", REPO)]
    if args.baseline is not None:
        checkouts.insert(0, ("before", args.baseline.resolve()))
    for _, path in checkouts:
        ensure_bytecode(path)
    parts = {}
    for part, robots, seeds in (("one-shot", "2,3,4,7", 1), ("statistics", "8,10", args.seeds)):
        for label, path in checkouts:
            r = sweep(path, args.backend, robots, seeds, args.jobs)
            parts[(label, part)] = r
            print(json.dumps({"checkout": label, "part": part, "seeds": seeds, **r}), flush=True)
    scale = SEEDS_IN_PROTOCOL / args.seeds
    print(f"\n{args.backend} backend, {args.jobs} workers, statistics sample {args.seeds} seeds")
    print(
        "| checkout | one-shot (12 runs) s | statistics sample s | whole protocol, min "
        "| CPU, whole protocol, min |"
    )
    print("|---|---|---|---|---|")
    for label, _ in checkouts:
        one, stats = parts[(label, "one-shot")], parts[(label, "statistics")]
        if "error" in one or "error" in stats:
            print(f"| {label} | error: {one.get('error') or stats.get('error')} |")
            continue
        total = (one["wall_s"] + stats["wall_s"] * scale) / 60
        cpu = (one["cpu_s"] + stats["cpu_s"] * scale) / 60
        print(
            f"| {label} | {one['wall_s']:.0f} | {stats['wall_s']:.0f} | {total:.1f} | {cpu:.1f} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
