"""What a command prints, by one rule for every command.

Results go to stdout, everything else (progress, notices, warnings) to stderr. Tables take
``--format table|csv|json|md``; ``table`` fits the terminal's width (``COLUMNS`` or the
terminal's own; 80 when neither is known). ``-q`` keeps only the one line a script needs --
the run folder, the database, the report folder, the file written -- on stdout; a command whose
result *is* a listing (``worlds list``, ``strategies``, ``report`` without ``--out``,
``sweep --list``) prints it regardless.
"""

from __future__ import annotations

import argparse
import shutil
from collections.abc import Sequence
from pathlib import Path

from bullet_search.experiments.table import FORMATS, Table, render

FALLBACK_COLUMNS = 80


def add_format_option(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--format",
        choices=FORMATS,
        default="table",
        help="how tables are printed: table (aligned text that fits the terminal), csv, json "
        "or md (Markdown) (default: table)",
    )


def terminal_columns() -> int:
    return shutil.get_terminal_size((FALLBACK_COLUMNS, 24)).columns


def print_tables(tables: Sequence[Table], fmt: str = "table") -> None:
    """The tables on stdout in ``fmt`` (aligned text fitted to the terminal by default)."""
    tables = [t for t in tables if t.rows]
    if tables:
        print(render(tables, fmt, terminal_columns() if fmt == "table" else None))


def print_result(args: argparse.Namespace, line: str, path: Path | str) -> None:
    """The command's closing line on stdout; with ``-q`` just ``path`` (for scripts)."""
    print(str(path) if getattr(args, "quiet", False) else line)


def machine_format(args: argparse.Namespace) -> bool:
    """csv / json / md: stdout holds the tables alone (other lines go to stderr)."""
    return getattr(args, "format", "table") != "table"
