"""The ``bullet-search`` command: a thin layer over the package's functions."""

from __future__ import annotations

import argparse
import sys

from bullet_search._version import __version__
from bullet_search.cli.logs import add_to_every_command, configure_logging, level_from_args
from bullet_search.errors import InputError


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="bullet-search",
        description="Multi-robot search by solitary robots (SOS, ARS, PRS), PyBullet and grid.",
    )
    parser.add_argument("--version", action="version", version=f"bullet-search {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    from bullet_search.cli import compare as compare_cmd
    from bullet_search.cli import render as render_cmd
    from bullet_search.cli import report as report_cmd
    from bullet_search.cli import run as run_cmd
    from bullet_search.cli import sweep as sweep_cmd
    from bullet_search.cli import worlds as worlds_cmd

    run_cmd.register(sub)
    worlds_cmd.register(sub)
    sweep_cmd.register(sub)
    report_cmd.register(sub)
    compare_cmd.register(sub)
    render_cmd.register(sub)
    add_to_every_command(parser)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    configure_logging(level_from_args(args))
    try:
        return int(args.func(args) or 0)
    except InputError as exc:
        print(f"bullet-search: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("bullet-search: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
