"""Benchmark harness: `python benchmarks/run_benchmarks.py [--quick] [--baseline DIR]`.

Times, each in a fresh process as a user would run it:
  * the default run (`bullet-search run --world world2 --strategy S`, 3 robots) on both backends,
    for every built-in strategy that is registered, split by phase (from result.json timing);
  * runs with N = 2, 4, 8, 16 robots (τ from the paper's formula) on both backends;
  * a bare loop of the same scene (physics + one batched ray call + rasterisation, no strategy)
    for N = 2, 4, 8, 16 (benchmarks/bare_loop.py);
and writes benchmarks/results.md and benchmarks/results.json. Peak memory is the child's
maximum resident set size.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
# the child: the CLI itself, then its own peak resident set size (kB) on the last stderr line
CHILD = (
    "import resource, sys\n"
    "from bullet_search.cli.main import main\n"
    "code = main(sys.argv[1:])\n"
    "print('maxrss_kb', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, file=sys.stderr)\n"
    "sys.exit(code)\n"
)


def timed_run(args: list[str], pythonpath: Path | None = None, plots: bool = False) -> dict:
    """Run `bullet-search run ARGS --quiet [--no-plots]` in a child; wall and CPU time, RSS,
    phases. ``pythonpath``: run another checkout (e.g. the code before a change)."""
    env = None if pythonpath is None else dict(os.environ, PYTHONPATH=str(pythonpath))
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-c", CHILD, "run", *args, "--quiet", "--out", tmp]
        cmd += [] if plots else ["--no-plots"]
        ru0, t0 = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
        proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
        wall = time.perf_counter() - t0
        ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (ru1.ru_utime + ru1.ru_stime) - (ru0.ru_utime + ru0.ru_stime)
        if proc.returncode != 0:
            return {"args": args, "error": proc.stderr.strip()[-300:]}
        rss_kb = int(proc.stderr.strip().splitlines()[-1].split()[-1])
        res = json.loads((Path(tmp) / "result.json").read_text())
    t = res["timing"]
    return {
        "args": args,
        "wall_s": round(wall, 3),
        "cpu_s": round(cpu, 3),
        "loop_s": t["loop_s"],
        "phases_s": t["phases_s"],
        "tau": res["tau"],
        "robots": res["n_robots"],
        "coverage_mean_pct": res["team"]["coverage_mean_pct"],
        "peak_rss_mb": round(rss_kb / 1024, 1),
    }


def registered_strategies() -> list[str]:
    from bullet_search.strategies.registry import default_registry

    names = default_registry().names()
    return [s for s in ("sos", "ars", "prs", "frontier") if s in names]


def outside_share(r: dict) -> float | None:
    """Share of the loop spent outside PyBullet (decide + update + coordinate)."""
    p = r.get("phases_s")
    if not p:
        return None
    total = sum(p.values())
    return (p["decide"] + p["update"] + p["coordinate"]) / total if total else None


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer configurations (smoke test)")
    ap.add_argument("--out", type=Path, default=HERE / "results.md")
    ap.add_argument(
        "--baseline",
        type=Path,
        default=None,
        help="also time another checkout (PYTHONPATH=DIR, e.g. the code before a change) on the "
        "default runs, alternating with this one, and add a before/after table",
    )
    args = ap.parse_args()
    sys.path.insert(0, str(HERE))  # benchmarks/ is a folder of scripts, not a package
    from bare_loop import bare_loop  # noqa: E402
    from bytecode import ensure_bytecode  # noqa: E402

    ensure_bytecode(HERE.parent)
    if args.baseline is not None:
        ensure_bytecode(args.baseline.resolve())

    strategies = registered_strategies()
    counts = [2, 4] if args.quick else [2, 4, 8, 16]
    default_runs = []
    for strat in strategies[:1] if args.quick else strategies:
        for backend in ("bullet", "grid"):
            r = timed_run(["--world", "world2", "--strategy", strat, "--backend", backend])
            r.update(strategy=strat, backend=backend)
            default_runs.append(r)
            print(json.dumps(r), flush=True)
    scaling = []
    strat = strategies[0]
    for n in counts:
        for backend in ("bullet", "grid"):
            r = timed_run(
                ["--world", "world2", "--strategy", strat, "--backend", backend, "--robots", str(n)]
            )
            r.update(strategy=strat, backend=backend)
            scaling.append(r)
            print(json.dumps(r), flush=True)
    bare = []
    for n in counts:
        from bullet_search.metrics.budget import search_time_steps

        steps = search_time_steps(480, 600, 20, 1, n, 0.6)
        b = bare_loop("world2", n, steps)
        b.update(robots=n, steps=steps)
        bare.append(b)
        print(json.dumps(b), flush=True)
    before_after = []
    if args.baseline is not None:
        for strat in strategies[:1] if args.quick else strategies:
            for backend, plots in (("bullet", True), ("grid", False)):
                run_args = ["--world", "world2", "--strategy", strat, "--backend", backend]
                pair = {"strategy": strat, "backend": backend, "plots": plots}
                pair["before"] = timed_run(run_args, args.baseline.resolve(), plots)
                pair["after"] = timed_run(run_args, HERE.parent, plots)
                before_after.append(pair)
                print(json.dumps(pair), flush=True)
    report = {
        "load_average": os.getloadavg(),
        "before_after": before_after,
        "machine": {
            "python": platform.python_version(),
            "cpus": os.cpu_count(),
            "platform": platform.platform(),
        },
        "default_runs": default_runs,
        "scaling": scaling,
        "bare_loop": bare,
    }
    args.out.with_suffix(".json").write_text(json.dumps(report, indent=2) + "\n")
    args.out.write_text(render_md(report) + kept_notes(args.out))
    print(f"wrote {args.out}")
    return 0


NOTES_MARKER = "<!-- notes: kept when this file is regenerated -->"


def kept_notes(path: Path) -> str:
    """The hand-written part of an existing results file (from NOTES_MARKER on), or ''."""
    if not path.exists():
        return ""
    text = path.read_text()
    at = text.find(NOTES_MARKER)
    return "" if at < 0 else "\n" + text[at:]


def render_md(rep: dict) -> str:
    lines = [
        "# Benchmark results",
        "",
        f"Machine: {rep['machine']['cpus']} CPUs, Python {rep['machine']['python']}, "
        f"{rep['machine']['platform']}. Command: `python benchmarks/run_benchmarks.py`.",
        "",
        "Each run is a fresh `bullet-search run ... --quiet --no-plots` process (whole-process "
        "wall time, import and setup included). Phases are the loop's own timers: decide "
        "(strategies and planning), drive (backend motion: physics substeps on bullet), sense "
        "(rays + rasterisation on bullet, disk masks on grid), update (maps + ground truth), "
        "coordinate (meetings).",
        "",
        "## Default run (world2, 3 robots, τ = 1421)",
        "",
        "| strategy | backend | wall s | loop s | decide | drive | sense | update | coordinate "
        "| outside PyBullet | peak MB | coverage % |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]

    def row(r: dict) -> str:
        if "error" in r:
            return f"| {r.get('strategy')} | {r.get('backend')} | error: {r['error'][:80]} |"
        p = r["phases_s"]
        share = outside_share(r)
        share_txt = (
            f"{100 * share:.0f} %" if share is not None and r["backend"] == "bullet" else "-"
        )
        return (
            f"| {r['strategy']} | {r['backend']} | {r['wall_s']:.2f} | {r['loop_s']:.2f} | "
            f"{p['decide']:.2f} | {p['drive']:.2f} | {p['sense']:.2f} | {p['update']:.2f} | "
            f"{p['coordinate']:.2f} | {share_txt} | {r['peak_rss_mb']} | "
            f"{r['coverage_mean_pct']:.1f} |"
        )

    lines += [row(r) for r in rep["default_runs"]]
    if rep.get("before_after"):
        lines += [
            "",
            "## Before / after (alternating in one session; bullet with plots, grid without)",
            "",
            f"Load average at the end: {' '.join(f'{x:.2f}' for x in rep['load_average'])}.",
            "",
            "| strategy | backend | before wall s | after wall s | before CPU s | after CPU s "
            "| CPU after/before | before MiB | after MiB |",
            "|---|---|---|---|---|---|---|---|---|",
        ]
        for p in rep["before_after"]:
            b, a = p["before"], p["after"]
            if "error" in b or "error" in a:
                lines.append(f"| {p['strategy']} | {p['backend']} | error |")
                continue
            lines.append(
                f"| {p['strategy']} | {p['backend']} | {b['wall_s']:.2f} | {a['wall_s']:.2f} "
                f"| {b['cpu_s']:.2f} | {a['cpu_s']:.2f} | {a['cpu_s'] / b['cpu_s']:.2f} "
                f"| {b['peak_rss_mb']} | {a['peak_rss_mb']} |"
            )
    lines += [
        "",
        "## Robots (world2, τ from the paper's formula)",
        "",
        "| strategy | backend | N | τ | wall s | loop s | decide | drive | sense | update "
        "| coordinate | outside PyBullet | peak MB | coverage % |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rep["scaling"]:
        if "error" in r:
            lines.append(row(r))
            continue
        p = r["phases_s"]
        share = outside_share(r)
        share_txt = (
            f"{100 * share:.0f} %" if share is not None and r["backend"] == "bullet" else "-"
        )
        lines.append(
            f"| {r['strategy']} | {r['backend']} | {r['robots']} | {r['tau']} | "
            f"{r['wall_s']:.2f} | {r['loop_s']:.2f} | {p['decide']:.2f} | "
            f"{p['drive']:.2f} | {p['sense']:.2f} | {p['update']:.2f} | "
            f"{p['coordinate']:.2f} | {share_txt} | {r['peak_rss_mb']} | "
            f"{r['coverage_mean_pct']:.1f} |"
        )
    lines += [
        "",
        "## Bare loop (bullet scene: physics + rays + raster, no strategy)",
        "",
        "| N | steps | " + " | ".join(k for k in rep["bare_loop"][0] if k.endswith("_s")) + " |",
        "|---|---|" + "---|" * len([k for k in rep["bare_loop"][0] if k.endswith("_s")]),
    ]
    for b in rep["bare_loop"]:
        keys = [k for k in b if k.endswith("_s")]
        lines.append(
            f"| {b['robots']} | {b['steps']} | " + " | ".join(f"{b[k]:.3f}" for k in keys) + " |"
        )
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.exit(main())
