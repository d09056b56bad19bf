"""Sweep throughput (benchmarks/results.md): `python benchmarks/sweep_throughput.py`.

1. A fixed set of grid runs (world2, ``--strategy`` (default frontier), N = 3, k = 0.6, seeds
   0..``--runs``-1) swept into a fresh database with 1 and with 2 local worker processes; the
   wall time includes starting the worker processes and every commit. Target: 2 workers give
   >= 1.8x the throughput of 1.
2. The paper's protocol on the grid backend (``--preset paper``: 900 statistics runs N = 8, 10
   plus 12 one-shot runs), timed end to end on 2 workers for the first ``--protocol-seeds``
   seeds of the 50 (default 5, a tenth) and extrapolated: statistics part x 50 / seeds, plus
   the one-shot runs as measured. Needs sos, ars and prs registered; strategies that are not
   yet are reported as missing and the protocol is timed with the ones that are (say so).

Writes ``benchmarks/results-sweep.md`` (``--out``) and prints it.
"""

from __future__ import annotations

import argparse
import os
import platform
import sqlite3
import tempfile
import time
from datetime import UTC, datetime
from pathlib import Path

from bullet_search.experiments.plan import PAPER_STRATEGIES, Axes, build_plan, expand, validate
from bullet_search.experiments.store import Store
from bullet_search.experiments.sweep import Runner, missing_runs
from bullet_search.strategies.registry import default_registry

HERE = Path(__file__).resolve().parent


def busy_cpu_s() -> float | None:
    """CPU seconds all processes of the machine have used (Linux /proc/stat), or None."""
    try:
        fields = Path("/proc/stat").read_text().splitlines()[0].split()[1:]
    except OSError:
        return None
    ticks = [int(f) for f in fields[:8]]
    idle = ticks[3] + ticks[4]  # idle + iowait
    return (sum(ticks) - idle) / os.sysconf("SC_CLK_TCK")


def timed_sweep(configs: list, jobs: int, db: Path) -> dict:
    """Sweep ``configs`` into a fresh ``db`` on ``jobs`` workers; wall and per-run seconds.

    ``others_cores``: CPU the rest of the machine used meanwhile (the whole machine's busy CPU
    minus this sweep's runs and parent), in cores: other work that slows the figures.
    """
    with Store.open(db) as store:
        todo = missing_runs(configs, store, retry_failed=False)
        busy0, own0 = busy_cpu_s(), time.process_time()
        t0 = time.perf_counter()
        outcome = Runner(store, todo).run_local(jobs)
        wall = time.perf_counter() - t0
        busy1, own1 = busy_cpu_s(), time.process_time()
        conn = sqlite3.connect(db)
        run_s = conn.execute(
            "SELECT SUM(wall_s), AVG(wall_s), SUM(cpu_s), AVG(cpu_s) FROM runs"
        ).fetchone()
        conn.close()
    if outcome.failed:
        raise RuntimeError(f"{outcome.failed} runs failed: {outcome.failures[:3]}")
    others = None
    if busy0 is not None and busy1 is not None:
        others = max(0.0, (busy1 - busy0) - run_s[2] - (own1 - own0)) / wall
    return {
        "runs": outcome.ran,
        "wall_s": wall,
        "runs_per_s": outcome.ran / wall,
        "sum_run_s": run_s[0],
        "mean_run_s": run_s[1],
        "sum_cpu_s": run_s[2],
        "mean_cpu_s": run_s[3],
        "cores_used": run_s[2] / wall,
        "others_cores": others,
        "per_free_core": None
        if others is None
        else outcome.ran / wall / max(0.05, min(jobs, (os.cpu_count() or 1) - others)),
    }


def throughput(
    strategy: str, runs: int, k: float, repeat: int, tmp: Path
) -> list[tuple[int, dict]]:
    """Trials alternating 1 and 2 workers (1, 2, 1, 2, ...), each into a fresh database.

    Alternating spreads load from other work on the machine over both; the table shows every
    trial and the ratio uses the best (shortest) trial of each.
    """
    crosses = validate(
        build_plan(
            None,
            Axes(
                worlds=("world2",),
                strategies=(strategy,),
                robots=(3,),
                seeds=tuple(range(runs)),
                backends=("grid",),
                base={"k": k},
            ),
        )
    )
    configs = expand(crosses)
    trials = []
    for i in range(repeat):
        for jobs in (1, 2):
            m = timed_sweep(configs, jobs, tmp / f"throughput-{jobs}-{i}.db")
            trials.append((jobs, m))
    return trials


def protocol(seeds: int, strategies: tuple[str, ...], tmp: Path) -> dict:
    """The paper preset on 2 workers for the first ``seeds`` seeds, extrapolated to 50."""
    axes = Axes(strategies=strategies, seeds=tuple(range(seeds)), backends=("grid",))
    configs = expand(validate(build_plan("paper", axes)))
    stats = [c for c in configs if c.robots in (8, 10)]
    one_shot = [c for c in configs if c.robots not in (8, 10)]
    a = timed_sweep(one_shot, 2, tmp / "protocol-oneshot.db")
    b = timed_sweep(stats, 2, tmp / "protocol-stats.db")
    full_stats_s = b["wall_s"] * 50 / seeds
    return {
        "seeds": seeds,
        "strategies": strategies,
        "one_shot": a,
        "stats": b,
        "stats_runs_full": len(stats) * 50 // seeds,
        "extrapolated_s": full_stats_s + a["wall_s"],
        "cpu_bound_s": (b["sum_cpu_s"] * 50 / seeds + a["sum_cpu_s"]) / 2,
    }


def _fmt(value: float | None) -> str:
    return "—" if value is None else f"{value:.3f}"


def _cores(m: dict) -> str:
    return "—" if m["others_cores"] is None else f"{m['others_cores']:.2f}"


def render(thr: list[tuple[int, dict]], proto: dict | None, missing: list[str], args) -> str:
    one = min((m for j, m in thr if j == 1), key=lambda m: m["wall_s"])
    two = min((m for j, m in thr if j == 2), key=lambda m: m["wall_s"])
    speedup = two["runs_per_s"] / one["runs_per_s"]
    load = os.getloadavg()
    lines = [
        "# Sweep throughput",
        "",
        f"`python benchmarks/sweep_throughput.py` — {datetime.now(UTC):%Y-%m-%d %H:%M} UTC, "
        f"{platform.node()}, {os.cpu_count()} cores, Python {platform.python_version()}; "
        f"load average after the run {load[0]:.2f} / {load[1]:.2f} / {load[2]:.2f} "
        "(other work on the machine slows both figures).",
        "",
        f"## 1 versus 2 worker processes ({args.runs} grid runs: world2, {args.strategy}, "
        f"N = 3, k = {args.k})",
        "",
        "Wall time from the first submission to the last commit, worker start-up included; "
        "trials alternate 1 and 2 workers.",
        "",
        "| trial | workers | runs | wall s | runs/s | mean run wall s | mean run CPU s | "
        "cores used by the runs | cores used by other work | runs/s per free core |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for i, (jobs, m) in enumerate(thr):
        lines.append(
            f"| {i + 1} | {jobs} | {m['runs']} | {m['wall_s']:.2f} | "
            f"{m['runs_per_s']:.3f} | {m['mean_run_s']:.3f} | {m['mean_cpu_s']:.3f} | "
            f"{m['cores_used']:.2f} | {_cores(m)} | {_fmt(m['per_free_core'])} |"
        )
    verdict = "meets" if speedup >= 1.8 else "misses"
    lines += [
        "",
        f"Throughput ratio 2 : 1 workers (best trial of each) = **{speedup:.2f}x** "
        f'({verdict} the ≥ 1.8x target). "Cores used by the runs" = the runs\' CPU time / '
        'sweep wall time (1 worker: at most 1, 2 workers: at most 2); "other work" = the '
        "machine's busy CPU meanwhile minus this sweep's, in cores (other jobs on the machine "
        "take cores from the sweep and lower both the throughput and the ratio).",
        "",
    ]
    free = [(j, m["per_free_core"]) for j, m in thr if m["per_free_core"] is not None]
    if free:
        best1 = max(v for j, v in free if j == 1)
        best2 = max(v for j, v in free if j == 2)
        lines += [
            "Per free core (runs/s divided by the cores the sweep could have had: "
            "min(workers, cores − other work)), best trial of each: 1 worker "
            f"{best1:.3f}, 2 workers {best2:.3f} runs/s; the 2-worker sweep keeps "
            f"{100 * best2 / best1:.0f} % of the per-core throughput, i.e. about "
            f"**{2 * best2 / best1:.2f}x** on two otherwise idle cores (an estimate from the "
            "accounting, not a measurement; rerun on a quiet machine to measure it).",
            "",
        ]
    lines += ["## The paper's protocol on the grid backend", ""]
    if proto is None:
        lines.append("Not timed (`--protocol-seeds 0`).")
    else:
        o, s = proto["one_shot"], proto["stats"]
        lines += [
            f"`--preset paper --backend grid --jobs 2` with the first {proto['seeds']} of 50 "
            f"seeds, strategies {', '.join(proto['strategies'])}"
            + (
                f" (**not yet registered: {', '.join(missing)}**; timed without them)"
                if missing
                else ""
            )
            + ".",
            "",
            "| part | runs | wall s | mean run wall s | mean run CPU s | cores used by other "
            "work |",
            "|---|---|---|---|---|---|",
            f"| one-shot N = 2, 3, 4, 7 | {o['runs']} | {o['wall_s']:.1f} | "
            f"{o['mean_run_s']:.2f} | {o['mean_cpu_s']:.2f} | {_cores(o)} |",
            f"| statistics N = 8, 10, {proto['seeds']} seeds | {s['runs']} | {s['wall_s']:.1f} | "
            f"{s['mean_run_s']:.2f} | {s['mean_cpu_s']:.2f} | {_cores(s)} |",
            "",
            f"Extrapolated to 50 seeds ({proto['stats_runs_full']} statistics runs + "
            f"{o['runs']} one-shot): **{proto['extrapolated_s'] / 60:.1f} min** on 2 workers "
            f"(target for the 900 statistics runs of all three strategies: ≤ 10 min). "
            f"From CPU time alone (2 idle cores, no other work): "
            f"**{proto['cpu_bound_s'] / 60:.1f} min**.",
        ]
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=24, help="runs in the throughput set")
    ap.add_argument("--strategy", default="frontier", help="strategy of the throughput set")
    ap.add_argument("--k", type=float, default=0.6, help="k of the throughput set")
    ap.add_argument("--repeat", type=int, default=2, help="trials per worker count")
    ap.add_argument(
        "--protocol-seeds",
        type=int,
        default=5,
        help="seeds of the paper protocol to time (0: skip)",
    )
    ap.add_argument("--out", type=Path, default=HERE / "results-sweep.md")
    args = ap.parse_args()
    known = default_registry().names()
    missing = [s for s in PAPER_STRATEGIES if s not in known]
    present = tuple(s for s in PAPER_STRATEGIES if s in known) or ("frontier",)
    with tempfile.TemporaryDirectory() as tmp:
        thr = throughput(args.strategy, args.runs, args.k, args.repeat, Path(tmp))
        proto = protocol(args.protocol_seeds, present, Path(tmp)) if args.protocol_seeds else None
    text = render(thr, proto, missing, args)
    args.out.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
