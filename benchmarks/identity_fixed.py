"""Behaviour identity of two checkouts over a fixed set of *full* runs, both backends.

    python benchmarks/identity_fixed.py --baseline DIR [--cache FILE] [--quick]

Speed work outside the strategies (backends, maps, metrics, render, simulation) must not change
what a run does. Each checkout runs the set in one worker process (``PYTHONPATH`` = the
checkout, every run in turn, in-process) and per run the record is ``Result.to_dict()``
without ``timing`` and ``provenance``, plus sha256 digests of the per-step series (poses,
coverage, sensed cells, interrupted flags, union) and of the coverage-owner grid, so one robot
step that differs anywhere shows. ``--cache FILE`` keeps the baseline's records (the baseline
does not change while its checkout does not): later calls only run this checkout.

The set: grid backend, sos / ars / prs / frontier x world1-3 and open x N = 2 and 8, seed 0,
full τ; bullet sos and ars on world2 (3 robots, τ = 1421); bullet sos with 16 robots on world1
(``--quick``: the grid part only). Exit status 1 on any difference (the differing keys shown).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

from identity_check import comparable, diff_records  # same folder: run as a script

HERE = Path(__file__).resolve().parents[1]
STRATEGIES = ("sos", "ars", "prs", "frontier")
WORLDS = ("world1", "world2", "world3", "open")


def run_set(quick: bool) -> list[dict[str, Any]]:
    """The runs to compare, as RunConfig keyword arguments."""
    runs: list[dict[str, Any]] = [
        dict(world=world, strategy=strategy, robots=robots, seed=0, backend="grid")
        for strategy in STRATEGIES
        for world in WORLDS
        for robots in (2, 8)
    ]
    if not quick:
        runs.append(dict(world="world2", strategy="sos", backend="bullet"))
        runs.append(dict(world="world2", strategy="ars", backend="bullet"))
        runs.append(dict(world="world1", strategy="sos", robots=16, backend="bullet"))
    return runs


def worker(out: Path, quick: bool) -> None:
    """Run the set in this process (whatever ``bullet_search`` PYTHONPATH imports)."""
    from bullet_search.config import RunConfig
    from bullet_search.simulation.run import run

    records = []
    for kwargs in run_set(quick):
        result = run(RunConfig(**kwargs))
        records.append({"run": kwargs, "result": comparable(result)})
        print(json.dumps(kwargs), flush=True)
    out.write_text(json.dumps(records, sort_keys=True, default=str))


def _records(code: Path, quick: bool, out: Path) -> list[dict[str, Any]]:
    cmd = [sys.executable, str(Path(__file__).resolve()), "--worker", str(out)]
    cmd += ["--quick"] if quick else []
    env = {**os.environ, "PYTHONPATH": str(code)}
    print(f"running the set with PYTHONPATH={code}", flush=True)
    subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL, cwd=out.parent)
    records: list[dict[str, Any]] = json.loads(out.read_text())
    return records


def main() -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--baseline", type=Path, help="checkout to compare against (PYTHONPATH)")
    ap.add_argument("--cache", type=Path, help="baseline records: read if present, else written")
    ap.add_argument("--quick", action="store_true", help="the grid runs only")
    ap.add_argument("--worker", type=Path, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker is not None:
        worker(args.worker, args.quick)
        return 0
    if args.baseline is None and (args.cache is None or not args.cache.exists()):
        ap.error("--baseline DIR is required (or an existing --cache FILE)")
    with tempfile.TemporaryDirectory() as tmp:
        if args.cache is not None and args.cache.exists():
            before = json.loads(args.cache.read_text())
        else:
            before = _records(args.baseline.resolve(), args.quick, Path(tmp) / "before.json")
            if args.cache is not None:
                args.cache.write_text(json.dumps(before, sort_keys=True))
        after = _records(HERE, args.quick, Path(tmp) / "after.json")
    by_run = {json.dumps(r["run"], sort_keys=True): r["result"] for r in before}
    bad = 0
    for rec in after:
        key = json.dumps(rec["run"], sort_keys=True)
        label = " ".join(f"{k}={v}" for k, v in rec["run"].items())
        if key not in by_run:
            print(f"NOT IN BASELINE {label}")
            bad += 1
            continue
        diffs = diff_records(by_run[key], rec["result"])
        if diffs:
            bad += 1
            print(f"DIFFERENT {label}")
            for d in diffs[:10]:
                print(f"    {d}")
    print(f"{len(after) - bad} of {len(after)} runs identical")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
