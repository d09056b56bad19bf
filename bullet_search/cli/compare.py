"""``bullet-search compare``: one cross on both backends, grid versus continuous side by side."""

from __future__ import annotations

import argparse
from typing import Any

from bullet_search.cli.common import format_table, path_arg
from bullet_search.cli.sweep import (
    EPILOG,
    add_cross_arguments,
    execute,
    plan_from_args,
    print_outcome,
)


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
    print_outcome("compare", todo, outcome, args.db)
    if outcome.failed:
        print("compare: failed runs are left out of the comparison (see sweep --list)")
    print(format_table(HEADERS, table(comparison)))
    print()
    print(format_table(RANK_HEADERS, ranking_table(comparison)))
    if args.out is not None:
        files = write_compare(comparison, args.out, args.db)
        print(f"compare: wrote {', '.join(str(f) for f in files)}")
    return 1 if outcome.failed else 0
