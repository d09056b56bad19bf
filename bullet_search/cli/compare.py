"""``bullet-search compare``: one cross on both backends, grid versus continuous side by side."""

from __future__ import annotations

import argparse
import logging
import sys
from typing import Any

from bullet_search.cli.common import path_arg
from bullet_search.cli.output import add_format_option, machine_format, print_tables
from bullet_search.cli.sweep import (
    EPILOG,
    add_cross_arguments,
    execute,
    plan_from_args,
    print_outcome,
)
from bullet_search.experiments.table import Table

log = logging.getLogger("bullet_search.cli")


def register(sub: Any) -> None:
    p = sub.add_parser(
        "compare",
        help="run a cross on the grid and the bullet backend and compare them",
        description="Run (through the sweep database, so stored runs are reused) the same "
        "worlds, strategies, robot counts and seeds on the grid and the bullet backend, then "
        "print mean ± std coverage per strategy on each, the difference, and whether the "
        "strategies rank the same; --out writes compare.md and compare.png.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_cross_arguments(p, backend=False)
    p.add_argument(
        "--out", type=path_arg, default=None, help="folder for compare.md and compare.png"
    )
    add_format_option(p)
    p.set_defaults(func=handle)


def handle(args: argparse.Namespace) -> int:
    from bullet_search.experiments.codec import config_hash
    from bullet_search.experiments.compare import (
        HEADERS,
        RANK_HEADERS,
        compare,
        ranking_table,
        table,
        write_compare,
    )
    from bullet_search.experiments.report import prepare_out
    from bullet_search.experiments.store import Store

    configs = plan_from_args(args, backends=("grid", "bullet"))
    Store.check(args.db)
    if args.out is not None:
        prepare_out(args.out, "compare")
    store, todo, outcome = execute(configs, args, label="compare")
    try:
        comparison = compare(store, {config_hash(c) for c in configs})
    finally:
        store.close()
    print_outcome("compare", todo, outcome, args.db, args.quiet, _closing(args))
    if outcome.failed:
        log.warning("compare: failed runs are left out of the comparison (see sweep --list)")
    if not args.quiet:
        print_tables(
            [
                Table("coverage", HEADERS, table(comparison), keys=3),
                Table("ranking", RANK_HEADERS, ranking_table(comparison), keys=2),
            ],
            args.format,
        )
    files = write_compare(comparison, args.out, args.db) if args.out is not None else []
    if args.quiet:
        print(args.out if args.out is not None else args.db)
    elif files:
        print(f"compare: wrote {', '.join(str(f) for f in files)}", file=_closing(args))
    return 1 if outcome.failed else 0


def _closing(args: argparse.Namespace) -> Any:
    return sys.stderr if machine_format(args) else sys.stdout
