"""``bullet-search export``: a sweep database's rows as CSV, JSON or Parquet (no pandas)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from bullet_search.cli.common import HelpFormatter, path_arg
from bullet_search.cli.output import print_result


def register(sub: Any) -> None:
    p = sub.add_parser(
        "export",
        help="write a sweep database's runs (or robots) to a CSV, JSON or Parquet file",
        description="One row per run -- the cross axes, status, tau, A(tau), team coverage, "
        "sustainability, interruptibility, timing and a failed run's error -- or with --robots "
        "one row per robot of an ok run, with its loss buckets. The format follows --out: "
        ".csv or .json (nothing to install), .parquet (needs pyarrow). The file is written "
        "whole or not at all.",
        formatter_class=HelpFormatter,
    )
    p.add_argument("--db", type=path_arg, default=Path("runs/sweep.db"), help="the sweep database")
    p.add_argument(
        "--out", type=path_arg, required=True, metavar="FILE", help="runs.csv, .json or .parquet"
    )
    p.add_argument("--robots", action="store_true", help="one row per robot instead of one per run")
    p.set_defaults(func=handle)


def handle(args: argparse.Namespace) -> int:
    from bullet_search.experiments.export import check_out, export
    from bullet_search.experiments.store import Store

    check_out(args.out)  # a bad name or a missing pyarrow: one line, before the store is read
    with Store.open(args.db, readonly=True) as store:
        count = export(store, args.out, robots=args.robots)
    what = "robot" if args.robots else "run"
    print_result(args, f"export: {count} {what}{'' if count == 1 else 's'} to {args.out}", args.out)
    return 0
