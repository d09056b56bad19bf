"""Alternating before/after timing of whole `bullet-search run` processes.

    python benchmarks/before_after.py --baseline DIR [--repeat 3] [--only WORD ...]

Each configuration runs ``--repeat`` times per checkout, before and after alternating
(PYTHONPATH=DIR, then this checkout), each a fresh process under ``/usr/bin/time``-like
accounting (``os.wait4``: the child's user + system CPU seconds, its own and its reaped
children's, and the largest max RSS among them). ``--only`` keeps the runs whose name contains
one of the words. Prints a
markdown table of medians: wall s, CPU s, peak MiB, with the load average at start and end.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bytecode import ensure_bytecode  # benchmarks/ is on sys.path (a folder of scripts)

HERE = Path(__file__).resolve().parents[1]
RUNS = {
    "sos bullet (design card, plots)": ["--strategy", "sos"],
    "frontier bullet (plots)": ["--strategy", "frontier"],
    "frontier bullet --steps 1 (fixed cost, plots)": ["--strategy", "frontier", "--steps", "1"],
    "sos bullet 16 robots (plots)": ["--strategy", "sos", "--robots", "16"],
    "sos grid --no-plots": ["--strategy", "sos", "--backend", "grid", "--no-plots"],
    "sos grid 8 robots --no-plots": [
        *("--strategy", "sos", "--backend", "grid", "--robots", "8", "--no-plots"),
    ],
    "frontier grid --no-plots": ["--strategy", "frontier", "--backend", "grid", "--no-plots"],
    "ars bullet (plots)": ["--strategy", "ars"],
    "ars grid --no-plots": ["--strategy", "ars", "--backend", "grid", "--no-plots"],
    "prs grid --no-plots": ["--strategy", "prs", "--backend", "grid", "--no-plots"],
    "frontier grid --steps 1 --no-plots": [
        *("--strategy", "frontier", "--backend", "grid", "--steps", "1", "--no-plots"),
    ],
}


def one(code: Path, args: list[str]) -> tuple[float, float, float]:
    """(wall s, CPU s, peak MiB) of one run with PYTHONPATH=code."""
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "bullet_search.cli.main", "run", "--world", "world2"]
        cmd += [*args, "-q", "--out", str(Path(tmp) / "run")]
        env = {**os.environ, "PYTHONPATH": str(code)}
        t0 = time.perf_counter()
        proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, cwd=tmp)
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - t0
        if status != 0:
            raise SystemExit(f"failed ({status}): {' '.join(cmd)}")
    return wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--baseline", type=Path, required=True)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--only", nargs="*", default=None, help="run names containing a word")
    args = ap.parse_args()
    ensure_bytecode(args.baseline)
    ensure_bytecode(HERE)
    load0 = os.getloadavg()
    rows = []
    for name, run_args in RUNS.items():
        if args.only and not any(word in name for word in args.only):
            continue
        got: dict[str, list[tuple[float, float, float]]] = {"before": [], "after": []}
        for _ in range(args.repeat):
            got["before"].append(one(args.baseline, run_args))
            got["after"].append(one(HERE, run_args))
        med = {k: [statistics.median(x[j] for x in v) for j in range(3)] for k, v in got.items()}
        rows.append((name, med["before"], med["after"]))
        print(name, med, file=sys.stderr)
    load1 = os.getloadavg()
    print(f"load average {load0[0]:.2f} at start, {load1[0]:.2f} at end; medians of {args.repeat}")
    print()
    print(
        "| run | before wall s | after wall s | before CPU s | after CPU s | CPU after/before "
        "| before MiB | after MiB |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for name, b, a in rows:
        print(
            f"| {name} | {b[0]:.2f} | {a[0]:.2f} | {b[1]:.2f} | {a[1]:.2f} | {a[1] / b[1]:.2f} "
            f"| {b[2]:.1f} | {a[2]:.1f} |"
        )


if __name__ == "__main__":
    main()
