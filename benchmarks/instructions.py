"""Instructions executed by whole `bullet-search run` processes, before and after (callgrind).

    python benchmarks/instructions.py --baseline DIR [--kernels-off] [-- RUN OPTIONS ...]

On a shared machine wall-clock and even CPU seconds swing by 2x between identical runs (other
processes share the cores and caches); the count of instructions a process executes does not.
Each configuration runs once per checkout under ``valgrind --tool=callgrind`` (no cache or
branch simulation; roughly 50x slower than native), the baseline with ``PYTHONPATH=DIR``, and
prints the totals (``Collected``) and their ratio. ``--kernels-off`` adds this checkout with
``BULLET_SEARCH_KERNELS=0`` (its pure-Python path). The default run is the grid design card:
``--world world2 --strategy sos --backend grid --no-plots``.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

from bytecode import ensure_bytecode  # benchmarks/ is on sys.path (a folder of scripts)

HERE = Path(__file__).resolve().parents[1]
DEFAULT = ["--world", "world2", "--strategy", "sos", "--backend", "grid", "--no-plots"]


def count(code: Path, run_args: list[str], extra_env: dict[str, str]) -> int:
    """Instructions of one run (its own process; --no-plots: no children)."""
    with tempfile.TemporaryDirectory() as tmp:
        cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={tmp}/cg.out"]
        cmd += [sys.executable, "-m", "bullet_search.cli.main", "run", *run_args]
        cmd += ["-q", "--out", str(Path(tmp) / "run")]
        env = {**os.environ, "PYTHONPATH": str(code), **extra_env}
        done = subprocess.run(cmd, env=env, cwd=tmp, capture_output=True, text=True, check=True)
    found = re.findall(r"Collected : (\d+)", done.stderr)
    if not found:
        raise SystemExit(f"no callgrind total in: {done.stderr[-500:]}")
    return int(found[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", type=Path, required=True)
    ap.add_argument("--kernels-off", action="store_true", help="also BULLET_SEARCH_KERNELS=0")
    ap.add_argument("run_args", nargs="*", help="options of `bullet-search run` (after --)")
    args = ap.parse_args()
    run_args = args.run_args or DEFAULT
    ensure_bytecode(args.baseline)
    ensure_bytecode(HERE)
    sides = [("before", args.baseline.resolve(), {}), ("after", HERE, {})]
    if args.kernels_off:
        sides.append(("after, kernels off", HERE, {"BULLET_SEARCH_KERNELS": "0"}))
    totals = {}
    for name, code, env in sides:
        totals[name] = count(code, run_args, env)
        print(f"{name}: {totals[name] / 1e9:.3f} G instructions", flush=True)
    base = totals["before"]
    print(f"run: {' '.join(run_args)}")
    for name, n in totals.items():
        print(f"| {name} | {n / 1e9:.3f} | {n / base:.3f} |")


if __name__ == "__main__":
    main()
