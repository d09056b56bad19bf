"""Scale table: `python benchmarks/scale_table.py [--steps 100] [--backends grid,bullet]`.

Per-robot-step cost of the simulation loop for N = 2, 4, 8, 16, 32 robots on world1 and for
64 robots in a generated 96 m x 120 m world (``bullet-search worlds generate --seed 1 --size
96x120``, made once into a temporary folder). Every run is a fresh ``bullet-search run``
process with ``--steps S --no-plots`` (a fixed number of steps, so every N is timed over the
same early part of a search); the loop's own phase timers from result.json are divided by
N x S. Linear scaling = a flat column. Prints a markdown table (and ``--json FILE``).
world1's 2 m start area holds 16 robots: N > 16 run on world1 with its start area widened to
3 m (same centre, same obstacles; written to the temporary folder as ``world1-start3m``).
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

CHILD = (
    "import resource, sys\n"
    "from bullet_search.cli.main import main\n"
    "code = main(sys.argv[1:])\n"
    "print('maxrss_kb', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, file=sys.stderr)\n"
    "sys.exit(code)\n"
)
PHASES = ("decide", "drive", "sense", "update", "coordinate")


def timed_run(args: list[str]) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-c", CHILD, "run", *args, "--quiet", "--no-plots", "--out", tmp]
        ru0, t0 = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
        proc = subprocess.run(cmd, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (ru1.ru_utime + ru1.ru_stime) - (ru0.ru_utime + ru0.ru_stime)
        if proc.returncode != 0:
            return {"error": proc.stderr.strip()[-300:]}
        rss = [ln for ln in proc.stderr.splitlines() if ln.startswith("maxrss_kb")]
        res = json.loads((Path(tmp) / "result.json").read_text())
    return {
        "wall_s": round(wall, 2),
        "cpu_s": round(cpu, 2),
        "loop_s": res["timing"]["loop_s"],
        "phases_s": res["timing"]["phases_s"],
        "peak_mb": round(int(rss[-1].split()[1]) / 1024, 1),
    }


def world1_wide_start(folder: Path) -> Path:
    """world1 with a 3 m x 3 m start area at its centre (for teams of more than 16), without
    world1's start zone (a zone drawn for the 2 m area would let the wider one touch a box)."""
    from dataclasses import replace

    from bullet_search.world import load_world
    from bullet_search.world.generate import write_world_yaml
    from bullet_search.world.model import StartArea

    world = load_world("world1")
    wide = StartArea(center_m=world.start_area.center_m, size_m=(3.0, 3.0))
    path = folder / "world1-start3m.yaml"
    write_world_yaml(replace(world, name="world1-start3m", start_area=wide, start_zone=None), path)
    load_world(str(path))  # still valid
    return path


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=100, help="steps per run (default 100)")
    ap.add_argument("--big-steps", type=int, default=20, help="steps of the 64-robot run")
    ap.add_argument("--strategy", default="sos")
    ap.add_argument("--backends", default="grid,bullet")
    ap.add_argument("--robots", default="2,4,8,16,32")
    ap.add_argument("--no-big", action="store_true", help="skip the 64-robot 96 x 120 m run")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    backends = args.backends.split(",")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        wide = world1_wide_start(Path(tmp))
        cases = [
            ("world1" if int(n) <= 16 else str(wide), int(n), args.steps)
            for n in args.robots.split(",")
        ]
        if not args.no_big:
            big = Path(tmp) / "big96x120.yaml"
            gen = [sys.executable, "-c", CHILD, "worlds", "generate", "--seed", "1"]
            gen += ["--size", "96x120", "--out", str(big)]
            subprocess.run(gen, check=True, capture_output=True)
            cases.append((str(big), 64, args.big_steps))
        for world, n, steps in cases:
            for backend in backends:
                run_args = ["--world", world, "--robots", str(n), "--strategy", args.strategy]
                run_args += ["--backend", backend, "--steps", str(steps)]
                r = timed_run(run_args)
                r.update(world=Path(world).stem, robots=n, steps=steps, backend=backend)
                rows.append(r)
                print(json.dumps(r), flush=True)
    print(f"\nload average: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    head = "| world | backend | N | steps | wall s | CPU s | loop s | µs / robot-step | "
    head += " | ".join(PHASES) + " (µs / robot-step) | peak MiB |"
    print(head)
    print("|---|---|---|---|---|---|---|---|" + "---|" * len(PHASES) + "---|")
    for r in rows:
        if "error" in r:
            print(f"| {r['world']} | {r['backend']} | {r['robots']} | error: {r['error'][:80]} |")
            continue
        per = 1e6 / (r["robots"] * r["steps"])
        phases = " | ".join(f"{r['phases_s'][p] * per:.0f}" for p in PHASES)
        print(
            f"| {r['world']} | {r['backend']} | {r['robots']} | {r['steps']} | {r['wall_s']:.2f} "
            f"| {r['cpu_s']:.2f} | {r['loop_s']:.2f} | {r['loop_s'] * per:.0f} | {phases} "
            f"| {r['peak_mb']} |"
        )
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
