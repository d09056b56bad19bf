"""``bullet-search strategies [NAME]``: the registered strategies and their declared parameters.

Everything shown comes from the strategies' declarations (``strategies/params.py``): each
parameter's type, default, range and ``doc``, the paper section from ``paper_sections`` (or
the strategy's ``paper_section``), and a bundle's ``variant_defaults`` (sos-plus).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import textwrap
from typing import Any

from bullet_search.cli.common import HelpFormatter
from bullet_search.cli.output import add_format_option, print_tables, terminal_columns
from bullet_search.experiments.table import Table


def register(sub: Any) -> None:
    p = sub.add_parser(
        "strategies",
        help="list the strategies, or one strategy's parameters",
        description="Without NAME: every registered strategy (built-in, plug-in or from "
        "BULLET_SEARCH_EXTRA_STRATEGIES) with its paper section. With NAME: each parameter "
        "`--param KEY=VALUE` takes, with its type, default, range, meaning and the paper's "
        "section (empty: the paper leaves it to the implementation). A listing: -q does not "
        "hide it.",
        formatter_class=HelpFormatter,
    )
    p.add_argument("name", nargs="?", default=None, metavar="NAME", help="a strategy name")
    add_format_option(p)
    p.set_defaults(func=handle)


def _shown(value: Any) -> str:
    """A default as ``--param`` takes it (JSON: strings quoted, lists bracketed, null)."""
    return json.dumps(value)


def strategies_table() -> Table:
    from bullet_search.strategies.registry import default_registry

    registry = default_registry()
    rows: list[list[Any]] = []
    for name in registry.names():
        cls = registry.get(name)
        count = 0 if cls.params_type is None else len(dataclasses.fields(cls.params_type))
        rows.append([name, cls.paper_section, count, cls.description])
    return Table("strategies", ["strategy", "paper section", "parameters", "about"], rows)


def params_table(name: str) -> tuple[Table, str]:
    """(the parameters of strategy ``name``, its one-line heading)."""
    from bullet_search.strategies.params import param_info
    from bullet_search.strategies.registry import default_registry

    cls = default_registry().get(name)  # unknown: a one-line InputError naming the choices
    section = f" (paper: {cls.paper_section})" if cls.paper_section else " (not in the paper)"
    head = f"{cls.name}: {cls.description}{section}"
    if cls.params_type is None:
        return Table("parameters", [], []), head + "; parameters undeclared (passed as given)"
    infos = param_info(cls.params_type, dict(cls.variant_defaults), cls.paper_section)
    rows: list[list[Any]] = [
        [i.key, i.kind, _shown(i.default), i.bounds, i.meaning, i.section] for i in infos
    ]
    headers = ["parameter", "type", "default", "range", "meaning", "paper section"]
    return Table("parameters", headers, rows, title=head), head


def _card(row: list[Any], width: int) -> str:
    """One parameter in a compact view that fits ``width``: a line, then its meaning wrapped."""
    key, kind, default, bounds, meaning, section = (str(c) for c in row)
    head = f"{key} = {default}  ({kind}{', ' + bounds if bounds else ''})"
    if section:
        head += f"  [paper {section}]"
    lines = textwrap.wrap(head, width, subsequent_indent="    ", break_on_hyphens=False)
    if meaning:
        lines += textwrap.wrap(
            meaning, width, initial_indent="    ", subsequent_indent="    ", break_on_hyphens=False
        )
    return "\n".join(lines)


def handle(args: argparse.Namespace) -> int:
    width = terminal_columns()
    if args.name is None:
        table = strategies_table()
        if args.format != "table":
            print_tables([table], args.format)
            return 0
        for name, section, count, about in table.rows:
            where = f"paper {section}" if section else "not in the paper"
            line = f"{name:<10} {about} ({where}; {count} parameters)"
            print("\n".join(textwrap.wrap(line, width, subsequent_indent=" " * 11)))
        print("\n`bullet-search strategies NAME` lists a strategy's parameters (--param KEY=VALUE)")
        return 0
    table, head = params_table(args.name)
    if args.format != "table":
        print_tables([table], args.format)
        return 0
    print("\n".join(textwrap.wrap(head, width)))
    for row in table.rows:
        print(_card(row, width))
    return 0
