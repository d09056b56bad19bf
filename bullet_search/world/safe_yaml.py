"""Reading untrusted YAML files safely: world files and the sweep's config files.

A file is read only when it is a regular file of at most ``MAX_FILE_BYTES`` (never blocking
on a FIFO or device), decoded as UTF-8, checked event by event before it is parsed (no
anchors, aliases, tags or merge keys; at most ``MAX_DEPTH`` levels and ``MAX_EVENTS``
items), parsed with a safe loader that refuses duplicate keys, and checked to hold only
mappings, lists, strings, numbers, booleans and null. Every problem is one ``InputError``
line prefixed by the caller's ``source`` (``tests/hostile/test_world_files.py``).
"""

from __future__ import annotations

import json
import math
import os
import re
import stat
from pathlib import Path
from typing import Any

import yaml

from bullet_search.errors import InputError

MAX_FILE_BYTES = 1_000_000
"""Largest world file read (a shipped world is ~2 kB)."""
MAX_DEPTH = 8
"""Deepest nesting of mappings and lists a world file may use (the schema needs 3)."""
MAX_EVENTS = 200_000

_SafeBase: Any = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml's parser when built


class _UniqueKeyLoader(_SafeBase):
    """A safe YAML loader that refuses duplicate keys instead of keeping the last one."""


def _construct_unique_mapping(loader: yaml.SafeLoader, node: yaml.MappingNode) -> dict:
    loader.flatten_mapping(node)
    seen: set[Any] = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=True)
        if not isinstance(key, str | int | float | bool | None):
            # a mapping or a list as a key (``{}: 1``): PyYAML's own message, not a TypeError
            raise yaml.constructor.ConstructorError(
                None, None, "a key must be a string or a number", key_node.start_mark
            )
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", key_node.start_mark
            )
        seen.add(key)
    return loader.construct_mapping(node, deep=True)


_UniqueKeyLoader.add_constructor(
    yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_unique_mapping
)

MAX_NUMBER_CHARS = 400
"""Longest number read (a float64 needs fewer than 30 characters; Python refuses 4300 digits)."""

# YAML 1.2's core schema, not PyYAML's YAML 1.1: ``8:00`` stays a string (1.1: 480, base 60),
# ``030`` is 30 (1.1: octal 24), ``yes``/``on`` stay strings, a date stays a string.
_CORE_TAGS = {
    "tag:yaml.org,2002:bool",
    "tag:yaml.org,2002:int",
    "tag:yaml.org,2002:float",
    "tag:yaml.org,2002:null",
    "tag:yaml.org,2002:timestamp",
}
_UniqueKeyLoader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag not in _CORE_TAGS]
    for first, resolvers in _SafeBase.yaml_implicit_resolvers.items()
}
_CORE_RESOLVERS = [
    ("tag:yaml.org,2002:null", r"^(?:~|null|Null|NULL|)$", ["~", "n", "N", ""]),
    ("tag:yaml.org,2002:bool", r"^(?:true|True|TRUE|false|False|FALSE)$", list("tTfF")),
    (
        "tag:yaml.org,2002:int",
        r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$",
        list("-+0123456789"),
    ),
    (
        "tag:yaml.org,2002:float",
        r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
        r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$",
        list("-+.0123456789"),
    ),
]
for _tag, _pattern, _first in _CORE_RESOLVERS:
    _UniqueKeyLoader.add_implicit_resolver(_tag, re.compile(_pattern), _first)


def _core_number_text(loader: yaml.SafeLoader, node: yaml.ScalarNode) -> str:
    text = str(loader.construct_scalar(node))
    if len(text) > MAX_NUMBER_CHARS:
        raise yaml.constructor.ConstructorError(
            None, None, f"a number of {len(text)} characters", node.start_mark
        )
    return text


def _construct_core_int(loader: yaml.SafeLoader, node: yaml.ScalarNode) -> int:
    text = _core_number_text(loader, node)
    if text.startswith(("0o", "0x")):
        return int(text[2:], 8 if text[1] == "o" else 16)
    return int(text, 10)


def _construct_core_float(loader: yaml.SafeLoader, node: yaml.ScalarNode) -> float:
    text = _core_number_text(loader, node).lower()
    return float(text.replace(".inf", "inf").replace(".nan", "nan"))


_UniqueKeyLoader.add_constructor("tag:yaml.org,2002:int", _construct_core_int)
_UniqueKeyLoader.add_constructor("tag:yaml.org,2002:float", _construct_core_float)


def read_regular_file(path: Path, source: str, max_bytes: int = MAX_FILE_BYTES) -> bytes:
    """The bytes of a regular file of at most ``max_bytes``, never blocking (FIFOs, devices).

    Every problem (missing, a directory, a FIFO, a symlink loop, too large) is a one-line
    InputError prefixed by ``source``.
    """
    try:
        info = path.stat()  # follows symlinks; a loop fails here with ELOOP
    except FileNotFoundError:
        raise InputError(f"{source}: no such file") from None
    except OSError as exc:
        raise InputError(f"{source}: cannot read ({exc.strerror or exc})") from None
    if stat.S_ISDIR(info.st_mode):
        raise InputError(f"{source}: is a directory, not a YAML file")
    if not stat.S_ISREG(info.st_mode):
        raise InputError(f"{source}: not a regular file (a FIFO, socket or device?)")
    if info.st_size > max_bytes:
        raise InputError(f"{source}: too large ({info.st_size} bytes, at most {max_bytes})")
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
        with os.fdopen(fd, "rb") as fh:
            if not stat.S_ISREG(os.fstat(fh.fileno()).st_mode):  # swapped since stat()
                raise InputError(f"{source}: not a regular file")
            raw = fh.read(max_bytes + 1)
    except OSError as exc:
        raise InputError(f"{source}: cannot read ({exc.strerror or exc})") from None
    if len(raw) > max_bytes:
        raise InputError(f"{source}: too large (at most {max_bytes} bytes)")
    return raw


def _read_text(path: Path, source: str) -> str:
    """The file's text (see :func:`read_regular_file`), UTF-8."""
    raw = read_regular_file(path, source)
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise InputError(f"{source}: not valid YAML (not UTF-8 text)") from None


def _check_events(text: str, source: str) -> None:
    """Only plain YAML: no anchors, aliases, tags or merge keys; bounded nesting and size."""
    depth = 0
    try:
        for count, event in enumerate(yaml.parse(text, Loader=_SafeBase)):
            if count > MAX_EVENTS:
                raise InputError(f"{source}: too many YAML items (at most {MAX_EVENTS})")
            where = _event_where(event)
            if isinstance(event, yaml.AliasEvent):
                raise InputError(f"{source}: YAML aliases (*name) are not allowed{where}")
            if getattr(event, "anchor", None) is not None:
                raise InputError(f"{source}: YAML anchors (&name) are not allowed{where}")
            tag = getattr(event, "tag", None)
            if tag is not None:
                raise InputError(f"{source}: YAML tags ({tag}) are not allowed{where}")
            if isinstance(event, yaml.ScalarEvent) and event.value == "<<" and not event.style:
                raise InputError(f"{source}: YAML merge keys (<<) are not allowed{where}")
            if isinstance(event, yaml.MappingStartEvent | yaml.SequenceStartEvent):
                depth += 1
                if depth > MAX_DEPTH:
                    raise InputError(f"{source}: nested deeper than {MAX_DEPTH} levels{where}")
            elif isinstance(event, yaml.MappingEndEvent | yaml.SequenceEndEvent):
                depth -= 1
    except yaml.YAMLError as exc:
        problem = _yaml_problem(exc)
        if "nesting depth" in problem:  # libyaml >= 0.2.5 (PyYAML 6.0.5's wheels) scans ahead
            raise InputError(f"{source}: nested deeper than {MAX_DEPTH} levels") from None
        raise InputError(f"{source}: not valid YAML ({problem})") from None


def _event_where(event: Any) -> str:
    mark = getattr(event, "start_mark", None)
    return f" (line {mark.line + 1})" if mark is not None else ""


def check_plain(value: Any, source: str, depth: int = 0) -> None:
    """The parsed data holds only mappings, lists, strings, numbers, booleans and null."""
    if depth > MAX_DEPTH:
        raise InputError(f"{source}: nested deeper than {MAX_DEPTH} levels")
    if isinstance(value, dict):
        for key, item in value.items():
            check_plain(key, source, depth + 1)
            check_plain(item, source, depth + 1)
    elif isinstance(value, list):
        for item in value:
            check_plain(item, source, depth + 1)
    elif value is not None and not isinstance(value, str | int | float | bool):
        raise InputError(
            f"{source}: only mappings, lists, strings, numbers, booleans and null are "
            f"allowed, got a {type(value).__name__}"
        )


def read_plain_yaml(path: Path, source: str) -> Any:
    """A YAML (or JSON) file parsed safely: plain mappings, lists and scalars only (see
    :func:`_check_events`); every failure is a one-line InputError prefixed by ``source``."""
    text = _read_text(path, source)
    _check_events(text, source)
    try:
        data = yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506 - a SafeLoader subclass
    except yaml.YAMLError as exc:
        raise InputError(f"{source}: not valid YAML ({_yaml_problem(exc)})") from None
    except (ValueError, RecursionError, OverflowError) as exc:  # e.g. a 5000-digit integer
        raise InputError(f"{source}: not valid YAML ({type(exc).__name__}: {exc})") from None
    if data is None:
        raise InputError(f"{source}: is empty")
    check_plain(data, source)
    return data


def _yaml_problem(exc: yaml.YAMLError) -> str:
    """One line from a PyYAML error: its problem and line number."""
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    mark = getattr(exc, "problem_mark", None)
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
    return " ".join(f"{problem}{where}".split())


def loads_strict_json(text: str, source: str) -> Any:
    """JSON as the run's files and options take it: no duplicate keys, no NaN/Infinity, no
    number of more than ``MAX_NUMBER_CHARS`` characters, no float that overflows to inf;
    ``json.JSONDecodeError`` for text that is not JSON, InputError for the rest."""

    def pairs(items: list[tuple[str, Any]]) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for key, value in items:
            if key in out:
                raise InputError(f"{source}: duplicate key {key!r}")
            out[key] = value
        return out

    def number(kind: type[int] | type[float]) -> Any:
        def parse(digits: str) -> int | float:
            if len(digits) > MAX_NUMBER_CHARS:
                raise InputError(f"{source}: a number of {len(digits)} characters")
            value = kind(digits)
            if isinstance(value, float) and not math.isfinite(value):
                raise InputError(f"{source}: {digits} is not a finite number")
            return value

        return parse

    def constant(name: str) -> Any:
        raise InputError(f"{source}: {name} is not a finite number")

    try:
        return json.loads(
            text,
            object_pairs_hook=pairs,
            parse_int=number(int),
            parse_float=number(float),
            parse_constant=constant,
        )
    except RecursionError:
        raise InputError(f"{source}: nested deeper than {MAX_DEPTH} levels") from None
