"""``bullet-search sweep``: a cross of runs, in parallel or on Dask, into an SQLite store."""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path
from typing import Any

from bullet_search.cli.common import parse_params, path_arg
from bullet_search.cli.output import add_format_option, machine_format, print_tables
from bullet_search.errors import InputError, Terminated
from bullet_search.experiments.table import counted

log = logging.getLogger("bullet_search.cli")

MAX_JOBS = 256
"""Most local worker processes one sweep may start."""
AXIS_KEYS = ("world", "strategy", "robots", "seed", "backend")
EPILOG = """\
seeds: COUNT (10 = seeds 0-9), A-B (inclusive, 0-49), A:B (half open, 5:10 = 5-9) or a list
(3,7,11). Lists: --worlds world1,world2 --strategies sos,ars --robots 8,10 (or 2-4)
--backend grid|bullet|both.

The paper preset (--preset paper): world1-3 x sos,ars,prs x N = 8, 10 x seeds 0-49 (the 150-run
statistics) plus one-shot runs (world1, seed 0) for N = 2, 3, 4, 7; k = 0.6. Given --worlds,
--strategies and --seeds replace the preset's, --robots keeps only those team sizes.

The conditions preset (--preset conditions): start centre, wall, corner x obstacle cover 0, 3,
6, 9, 12 % x N = 2, 8 x sos,ars,prs, three generated worlds per cell x seeds 0-9 (2,700 runs);
its worlds are written into conditions-worlds/ beside --db (never over a file that differs).

Each run is committed to the database as it finishes; run the same command again to finish an
interrupted sweep (only missing runs run). Exit status: 0 all ran, 1 some runs failed (stored
with their traceback; see --list, rerun with --retry-failed), 2 bad input.
Docs: docs/experiments.md."""


def add_cross_arguments(p: argparse.ArgumentParser, backend: bool = True) -> None:
    """The options that define a cross (shared by sweep and compare)."""
    p.add_argument(
        "--preset", default=None, help="a named protocol: paper or conditions (see below)"
    )
    p.add_argument(
        "--worlds", default=None, help="comma-separated world names or files (default: world2)"
    )
    p.add_argument(
        "--strategies", default=None, help="comma-separated strategies (default: sos,ars,prs)"
    )
    p.add_argument("--robots", default=None, help="team sizes N, e.g. 3 or 8,10 (default: 3)")
    p.add_argument(
        "--seeds", default=None, help="seeds: a count, A-B, A:B or a list (default: 10 = seeds 0-9)"
    )
    if backend:
        p.add_argument(
            "--backend",
            default=None,
            help="grid, bullet or both (default: grid, the paper's gridworld, where its "
            "experiments are, 2-3x faster per run than bullet; `bullet-search run` uses "
            "to bullet, the physics run)",
        )
    p.add_argument(
        "--k",
        type=float,
        default=None,
        help="fraction of the world the time budget allows (default 0.6)",
    )
    p.add_argument(
        "--steps",
        type=int,
        default=None,
        help="stop every run after this many steps (tests, smoke runs)",
    )
    p.add_argument(
        "--set",
        dest="settings",
        action="append",
        metavar="KEY=VALUE",
        help="any other run setting for every run, e.g. --set meeting_steps=20 "
        "or --set physics_substeps=4 (repeatable)",
    )
    p.add_argument(
        "--db",
        type=path_arg,
        default=Path("runs/sweep.db"),
        help="SQLite result store, created if missing (default: runs/sweep.db)",
    )
    p.add_argument(
        "--jobs",
        type=int,
        default=None,
        help="local worker processes (default: the number of cores)",
    )
    p.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="run on a Dask cluster, e.g. tcp://10.0.0.5:8786, instead of locally",
    )
    p.add_argument(
        "--scheduler-timeout",
        type=float,
        default=10.0,
        metavar="S",
        help="seconds to wait for the Dask scheduler to answer (default 10)",
    )
    p.add_argument(
        "--retry-failed", action="store_true", help="run again the runs stored as failed"
    )


def register(sub: Any) -> None:
    p = sub.add_parser(
        "sweep",
        help="run a cross of experiments (or the paper's protocol) into a result database",
        description="Run worlds x strategies x robot counts x seeds x backends in parallel "
        "worker processes or on a Dask cluster; every finished run is stored at once in an "
        "SQLite database, so a sweep resumes where it stopped.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_cross_arguments(p)
    p.add_argument(
        "--list",
        action="store_true",
        help="print what the database holds (runs per cell, failures) and exit",
    )
    add_format_option(p)
    p.add_argument(
        "--dry-run",
        action="store_true",
        help="print how many runs the cross has and how many are missing, run none",
    )
    p.set_defaults(func=handle)


def plan_from_args(args: argparse.Namespace, backends: tuple[str, ...] | None = None) -> list:
    """The validated list of RunConfigs the options describe (nothing written)."""
    from bullet_search.experiments.plan import (
        Axes,
        build_plan,
        check_backends_available,
        expand,
        parse_backends,
        parse_names,
        parse_robots,
        parse_seeds,
        validate,
        write_pending,
    )

    base = parse_params(args.settings, "--set")
    for key in base:
        if key in AXIS_KEYS:
            raise InputError(f"--set {key}=...: use the sweep's own option for {key}")
    for key, given in (("k", args.k), ("steps", args.steps)):
        if given is None:
            continue
        if key in base:  # two values for one setting: say so rather than pick one
            raise InputError(f"--set {key}=... conflicts with --{key}: give {key} once")
        base[key] = given
    given_backend = getattr(args, "backend", None)
    axes = Axes(
        worlds=parse_names(args.worlds, "--worlds") if args.worlds is not None else None,
        strategies=(
            parse_names(args.strategies, "--strategies") if args.strategies is not None else None
        ),
        robots=parse_robots(args.robots) if args.robots is not None else None,
        seeds=parse_seeds(args.seeds) if args.seeds is not None else None,
        backends=backends or (parse_backends(given_backend) if given_backend is not None else None),
        base=base,
        db=args.db,
    )
    crosses = validate(build_plan(args.preset, axes))
    check_backends_available(b for c in crosses for b in c.backends)
    configs = expand(crosses)
    if not configs:
        raise InputError("the sweep is empty: no runs")
    if not getattr(args, "dry_run", False):  # every check passed: the preset's worlds
        from bullet_search.experiments.store import Store

        Store.check(args.db)  # a bad --db is one line before any world is written
        written = write_pending(crosses)
        if written and not getattr(args, "quiet", False):
            print(f"wrote {written} generated worlds beside {args.db}", file=sys.stderr)
    return configs


def execute(configs: list, args: argparse.Namespace, label: str = "sweep") -> Any:
    """Open the store, run what is missing, commit each run; return (store, todo, outcome)."""
    from bullet_search.cli.progress import Progress
    from bullet_search.experiments.store import Store
    from bullet_search.experiments.sweep import (
        Runner,
        connect_dask,
        default_jobs,
        missing_runs,
    )

    jobs = args.jobs if args.jobs is not None else default_jobs()
    if jobs < 1:
        raise InputError(f"--jobs must be >= 1, got {jobs}")
    if jobs > MAX_JOBS:
        raise InputError(f"--jobs must be at most {MAX_JOBS}, got {jobs}")
    Store.check(args.db)
    client = (
        connect_dask(args.scheduler, args.scheduler_timeout) if args.scheduler is not None else None
    )
    try:
        store = Store.open(args.db)
        todo = missing_runs(configs, store, args.retry_failed)
        where = (
            f"the Dask cluster at {args.scheduler}"
            if client is not None
            else f"{jobs} local process{'es' if jobs != 1 else ''}"
        )
        skipped = (
            f", {todo.failed_skipped} failed before (skipped; --retry-failed)"
            if todo.failed_skipped
            else ""
        )
        log.info(  # a notice: stderr, hidden by -q
            "%s: %s, %d already stored%s; running %d on %s; db %s",
            label,
            counted(len(configs), "run"),
            todo.ok,
            skipped,
            todo.total,
            where,
            args.db,
        )
        bar: Progress | None = Progress(
            todo.total, label, "run", enabled=not (args.quiet or todo.total == 0), smoothing=0.05
        )
        runner = Runner(store, todo, bar)
        try:
            if todo.total:
                outcome = runner.run_dask(client) if client is not None else runner.run_local(jobs)
            else:
                outcome = runner.outcome
        except (KeyboardInterrupt, Terminated):
            if bar is not None:
                bar.close()
                bar = None
            print(
                f"{label}: interrupted; {runner.outcome.ran} finished runs of this sweep are "
                f"stored, run the same command again to do the rest",
                file=sys.stderr,
            )
            raise
        finally:
            if bar is not None:
                bar.close()
    finally:
        if client is not None:
            client.close()
    return store, todo, outcome


def print_outcome(
    label: str, todo: Any, outcome: Any, db: Path, quiet: bool = False, file: Any = None
) -> None:
    """The closing line on stdout, or ``file`` (with ``quiet``, none: the caller prints the one
    line a script needs); failures as warnings."""
    skipped = (
        f"; {todo.failed_skipped} failed before, skipped (--retry-failed runs them)"
        if todo.failed_skipped
        else ""
    )
    line = (
        f"{label}: ran {outcome.ran} ({outcome.ok} ok, {outcome.failed} failed) in "
        f"{outcome.wall_s:.1f} s; {todo.ok + outcome.skipped_meanwhile} were already stored"
        f"{skipped}; db {db}"
    )
    if not quiet:
        print(line, file=file)
    if outcome.duplicates:
        log.info(
            "  %d of these had been stored meanwhile by another sweep on the same database "
            "(the first result is kept)",
            outcome.duplicates,
        )
    for h, failure in outcome.failures[:5]:
        log.warning("  failed %s: %s", h[:12], failure)
    if len(outcome.failures) > 5:
        log.warning("  ... and %d more (bullet-search sweep --list)", len(outcome.failures) - 5)


def handle(args: argparse.Namespace) -> int:
    from bullet_search.experiments.store import Store
    from bullet_search.experiments.summary import store_table

    if args.list:  # a listing: printed even with -q
        with Store.open(args.db, readonly=True) as store:
            held = store_table(store)
        if not held.rows and not machine_format(args):
            print(held.title)
        print_tables([held], args.format)
        return 0
    configs = plan_from_args(args)
    if args.dry_run:
        from bullet_search.experiments.sweep import missing_runs

        if Store.check(args.db):
            with Store.open(args.db, readonly=True) as store:
                todo = missing_runs(configs, store, args.retry_failed)
            failed = todo.failed_skipped + todo.retry
            print(
                f"sweep: {counted(len(configs), 'run')}, {todo.ok} stored ok, "
                f"{failed} stored failed, {todo.total} to run"
            )
        else:
            print(
                f"sweep: {counted(len(configs), 'run')}, none stored ({args.db} does not exist yet)"
            )
        return 0
    store, todo, outcome = execute(configs, args)
    store.close()
    print_outcome("sweep", todo, outcome, args.db, args.quiet)
    if args.quiet:
        print(args.db)
    return 1 if outcome.failed else 0
