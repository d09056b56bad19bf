"""Small helpers shared by CLI commands: parsing KEY=VALUE options, the help formatter.

``format_table`` lives in ``experiments.table`` and ``StepProgress`` in ``cli.progress``
(both re-exported here for the commands).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from bullet_search.cli.progress import StepProgress
from bullet_search.errors import InputError
from bullet_search.experiments.table import format_table
from bullet_search.world.safe_yaml import check_plain, loads_strict_json


class HelpFormatter(argparse.HelpFormatter):
    """Appends " (default: X)" to an option's help, unless the help already states its default
    in words or there is none to show (None, False): each default is printed exactly once."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        default = action.default
        if (
            "default" in text
            or not action.option_strings
            or default is None
            or default is False
            or default is argparse.SUPPRESS
        ):
            return text
        return f"{text} (default: %(default)s)"


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    return value


def path_arg(text: str) -> Path:
    """An argparse type for output paths: a non-empty path (``--out ""`` is refused)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("empty path: give a file or folder name")
    if "\x00" in text:
        raise argparse.ArgumentTypeError("the path contains a NUL character")
    return Path(text)


def parse_params(items: list[str] | None, flag: str = "--param") -> dict[str, Any]:
    """``["a=1", "b=x"]`` -> {"a": 1, "b": "x"} (values parsed as JSON when they can be,
    nested at most ``MAX_DEPTH`` levels as in world and config files)."""
    out: dict[str, Any] = {}
    for item in items or []:
        key, sep, raw = item.partition("=")
        if not sep or not key:
            raise InputError(f"{flag} {item!r}: expected KEY=VALUE")
        try:
            value = loads_strict_json(raw, f"{flag} {key}")
        except json.JSONDecodeError:
            value = raw
        check_plain(value, f"{flag} {key}")
        out[key] = value
    return out


__all__ = ["StepProgress", "format_table", "parse_params", "positive_int"]
