"""Tables of results, rendered for a terminal (fitted to its width), CSV, JSON or Markdown.

A ``Table`` holds headers and rows of cells. A cell is a string, an int, a ``Num`` or a
``PlusMinus``: the last two print as text (``78.473 ± 2.673``) on a terminal and in Markdown,
and as numbers in CSV and JSON, where a ``PlusMinus`` column becomes two (``coverage % mean``,
``coverage % std``), so a script never parses "±". ``str(cell)`` is always the text form, so
documents (report.md) take the same rows.

On a terminal, a table wider than the screen first wraps its headers at spaces; if it is still
too wide, its columns are shown in blocks that each fit, the first ``keys`` columns repeated in
every block (as pandas prints a wide frame). Cells are never cut or wrapped.
"""

from __future__ import annotations

import csv
import io
import json
import math
import textwrap
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

FORMATS = ("table", "csv", "json", "md")
GAP = 2
"""Spaces between two columns of a text table."""


def counted(n: int, noun: str, plural: str | None = None) -> str:
    """``1 run``, ``2 runs``, ``1 box``, ``3 boxes`` (``plural``: when not noun + "s")."""
    return f"{n} {noun if n == 1 else (plural or noun + 's')}"


@dataclass(frozen=True)
class Num:
    """A number shown with ``digits`` decimals (``signed``: with its sign); None is "—"."""

    value: float | None
    digits: int = 2
    signed: bool = False

    def __str__(self) -> str:
        if self.value is None or not math.isfinite(self.value):
            return "—"
        return f"{self.value:{'+' if self.signed else ''}.{self.digits}f}"

    def plain(self) -> float | None:
        if self.value is None or not math.isfinite(self.value):
            return None
        return round(float(self.value), self.digits + 3)


@dataclass(frozen=True)
class PlusMinus:
    """Mean ± std, ``digits`` decimals; two columns (mean, std) in CSV and JSON."""

    mean: float
    std: float
    digits: int = 3

    def __str__(self) -> str:
        return f"{self.mean:.{self.digits}f} ± {self.std:.{self.digits}f}"


@dataclass
class Table:
    """A titled table; ``name`` keys it in JSON, ``notes`` are printed under it as text."""

    name: str
    headers: list[str]
    rows: list[list[Any]]
    title: str = ""
    notes: list[str] = field(default_factory=list)
    keys: int = 1
    """How many leading columns identify a row (repeated in each block of a wide table)."""


def format_table(headers: list[str], rows: list[list[Any]], width: int | None = None) -> str:
    """A plain aligned text table (fitted to ``width`` columns when given)."""
    return text_table(Table("table", headers, rows), width)


# --- text ------------------------------------------------------------------------------------
def _widths(headers: list[list[str]], cells: list[list[str]]) -> list[int]:
    return [
        max([len(line) for line in h] + [len(r[i]) for r in cells]) for i, h in enumerate(headers)
    ]


def _block(headers: list[list[str]], cells: list[list[str]], cols: list[int]) -> str:
    widths = _widths([headers[c] for c in cols], [[r[c] for c in cols] for r in cells])
    height = max(len(headers[c]) for c in cols)
    lines = []
    for k in range(height):  # headers bottom-aligned: a wrapped header ends on the rule
        row = []
        for c, w in zip(cols, widths, strict=True):
            parts = headers[c]
            line = parts[k - (height - len(parts))] if k >= height - len(parts) else ""
            row.append(line.rjust(w))
        lines.append((" " * GAP).join(row).rstrip())
    lines.append((" " * GAP).join("-" * w for w in widths))
    for r in cells:
        lines.append((" " * GAP).join(r[c].rjust(w) for c, w in zip(cols, widths, strict=True)))
    return "\n".join(lines)


def _total(widths: Sequence[int]) -> int:
    return sum(widths) + GAP * max(len(widths) - 1, 0)


def _wrapped(header: str, cell_width: int) -> list[str]:
    longest_word = max((len(w) for w in header.split()), default=0)
    return textwrap.wrap(header, max(cell_width, longest_word)) or [""]


def text_table(table: Table, width: int | None = None) -> str:
    """The table as aligned text, at most ``width`` columns wide when it can be."""
    cells = [[str(c) for c in row] for row in table.rows]
    full = [[h] for h in table.headers]
    if width is None or _total(_widths(full, cells)) <= width:
        return _block(full, cells, list(range(len(full))))
    cell_w = [max((len(r[i]) for r in cells), default=0) for i in range(len(full))]
    wrapped = [_wrapped(h, w) for h, w in zip(table.headers, cell_w, strict=True)]
    widths = _widths(wrapped, cells)
    every = list(range(len(wrapped)))
    if _total(widths) <= width:
        return _block(wrapped, cells, every)
    keys = every[: min(table.keys, len(every) - 1)]
    blocks: list[list[int]] = []
    current: list[int] = []
    for c in every[len(keys) :]:
        if current and _total([widths[i] for i in keys + current + [c]]) > width:
            blocks.append(current)
            current = []
        current.append(c)
    blocks.append(current)
    return "\n\n".join(_block(wrapped, cells, keys + b) for b in blocks)


# --- machine formats -------------------------------------------------------------------------
def _columns(table: Table) -> list[str]:
    """Column names for CSV / JSON: a PlusMinus column is two (mean, std)."""
    out = []
    for i, h in enumerate(table.headers):
        if any(isinstance(r[i], PlusMinus) for r in table.rows):
            out += [f"{h} mean", f"{h} std"]
        else:
            out.append(h)
    return out


def _values(table: Table, row: list[Any]) -> list[Any]:
    out: list[Any] = []
    for i, cell in enumerate(row):
        pm_column = any(isinstance(r[i], PlusMinus) for r in table.rows)
        if isinstance(cell, PlusMinus):
            out += [round(cell.mean, cell.digits + 3), round(cell.std, cell.digits + 3)]
        elif pm_column:  # a single number (one robot's) is its own mean; "—" is nothing
            value = cell.plain() if isinstance(cell, Num) else _number(cell)
            out += [value, None]
        elif isinstance(cell, Num):
            out.append(cell.plain())
        elif isinstance(cell, int | float | str) or cell is None:
            out.append(None if cell == "—" else cell)
        else:
            out.append(str(cell))
    return out


def _number(cell: Any) -> float | int | None:
    return cell if isinstance(cell, int | float) and not isinstance(cell, bool) else None


def records(table: Table) -> list[dict[str, Any]]:
    """The rows as mappings of column name to plain value (JSON's form)."""
    cols = _columns(table)
    return [dict(zip(cols, _values(table, r), strict=True)) for r in table.rows]


def csv_text(tables: Sequence[Table]) -> str:
    """Each table as CSV (header row, then rows), tables separated by an empty line."""
    parts = []
    for table in tables:
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(_columns(table))
        for row in table.rows:
            writer.writerow(["" if v is None else v for v in _values(table, row)])
        parts.append(buffer.getvalue())
    return "\n".join(parts).rstrip("\n")


def json_text(tables: Sequence[Table]) -> str:
    """One JSON object: table name -> list of records."""
    return json.dumps({t.name: records(t) for t in tables}, indent=1, ensure_ascii=False)


def markdown_table(table: Table) -> str:
    def esc(text: Any) -> str:
        return str(text).replace("|", "\\|")

    lines = ["| " + " | ".join(esc(h) for h in table.headers) + " |"]
    lines.append("|" + "|".join("---" for _ in table.headers) + "|")
    lines += ["| " + " | ".join(esc(c) for c in row) + " |" for row in table.rows]
    return "\n".join(lines)


def render(tables: Sequence[Table], fmt: str, width: int | None = None) -> str:
    """The tables in one of ``FORMATS`` (text fitted to ``width`` columns when given)."""
    if fmt == "csv":
        return csv_text(tables)
    if fmt == "json":
        return json_text(tables)
    parts = []
    for table in tables:
        if fmt == "md":
            text = markdown_table(table)
            if table.title:
                text = f"**{table.title}**\n\n{text}"
            notes = "\n\n".join(table.notes)
        else:
            text = text_table(table, width)
            if table.title:  # one line, as written (a terminal folds it; grep still finds it)
                text = f"{table.title}\n{text}"
            notes = "\n".join(
                line for n in table.notes for line in (textwrap.wrap(n, width) if width else [n])
            )
        parts.append(text + (("\n\n" if fmt == "md" else "\n") + notes if notes else ""))
    return "\n\n".join(parts)
