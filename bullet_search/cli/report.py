"""``bullet-search report``: a result database as the paper's figures and tables."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from bullet_search.cli.common import HelpFormatter, path_arg
from bullet_search.cli.output import add_format_option, machine_format, print_result, print_tables
from bullet_search.experiments.table import Table


def register(sub: Any) -> None:
    p = sub.add_parser(
        "report",
        help="the paper's figures and tables from a sweep database (PNG, Markdown, HTML)",
        description="Turn a sweep database into error bars per strategy and team size, one-shot "
        "coverage and progress panels, trajectories, and a table of mean ± std coverage, "
        "sustainability and interruptibility beside the paper's numbers (report.md, "
        "report.html with the images and one short video per strategy embedded). Without "
        "--out, print what the database holds (a listing: -q does not hide it); with --out "
        "and -q, print only the report folder.",
        formatter_class=HelpFormatter,
    )
    p.add_argument("--db", type=path_arg, default=Path("runs/sweep.db"), help="the sweep database")
    p.add_argument("--out", type=path_arg, default=None, help="folder to write the report into")
    p.add_argument(
        "--run",
        action="append",
        default=[],
        metavar="HASH",
        help="also draw this run's trajectories (a hash or >= 6 leading hex digits; "
        "repeatable; see `sweep --list` / report.md)",
    )
    p.add_argument(
        "--no-videos",
        action="store_true",
        help="leave out the short H.264 video of each strategy's representative run",
    )
    add_format_option(p)
    p.set_defaults(func=handle)


def slug_name(title: str) -> str:
    """A table's key in JSON output, from its title."""
    return "_".join("".join(c if c.isalnum() else " " for c in title.lower()).split())[:60]


def handle(args: argparse.Namespace) -> int:
    from bullet_search.experiments.report import TABLE_HEADERS, build_report, table_rows
    from bullet_search.experiments.store import Store
    from bullet_search.experiments.summary import group_stats, store_table

    with Store.open(args.db, readonly=True) as store:
        if args.out is None:  # a listing: printed even with -q
            for h in args.run:
                store.resolve_hash(h)
            held = store_table(store)
            coverage = Table("coverage", TABLE_HEADERS, table_rows(group_stats(store)), keys=4)
            if not held.rows and not machine_format(args):
                print(held.title)
            print_tables([held, coverage], args.format)
            return 0
        report = build_report(store, args.out, args.run, videos=not args.no_videos)
    if not args.quiet:
        tables = [Table("coverage", TABLE_HEADERS, report.table, keys=4)]
        for title, headers, rows in report.extra:  # the conditions study's tables
            tables.append(Table(slug_name(title), headers, rows, title=title))
        print_tables(tables, args.format)
    line = (
        f"report: {len(report.files)} files in {report.out} "
        f"({report.out / 'report.md'}, {report.out / 'report.html'})"
    )
    if machine_format(args) and not args.quiet:
        print(line, file=sys.stderr)
    else:
        print_result(args, line, report.out)
    return 0
