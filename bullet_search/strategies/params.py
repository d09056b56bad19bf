"""Typed, declared strategy parameters and the one function that validates them.

Each strategy declares its parameters as a frozen dataclass deriving from ``StrategyParams``:
every field has a type (``int``, ``float``, ``bool``, ``str``, ``X | None`` or
``tuple[float, ...]``), a default and a declared range (``param(ge=1, le=64)``,
``param(gt=0, le=100)``, ``param(choices=(...))``): every number has an upper bound, so no
value can ask a run for unbounded memory or time (``tests/strategies/test_params.py`` checks
that every built-in parameter declares one), and a list holds at most ``MAX_ITEMS`` values.
``parse_params`` turns a user's mapping (from ``--param``, a config file or
``RunConfig(strategy_params=...)``) into that dataclass or raises a one-line ``InputError``
naming the key, the expected type and range, and the valid keys.
Booleans are not numbers, integers are not booleans, numbers are finite.

Strategies read their parameters as attributes (``params.block_cells``), which the type
checker sees; the simulation parses them once (``Strategy.parse_params``) and hands them to
the strategy in ``StrategyContext.params``.
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar, TypeVar, Union

from bullet_search.config import did_you_mean
from bullet_search.errors import InputError

P = TypeVar("P", bound="StrategyParams")
MAX_ITEMS = 16
"""Most values a list parameter (``tuple[float, ...]``) may hold."""


def param(
    default: Any,
    *,
    ge: float | None = None,
    gt: float | None = None,
    le: float | None = None,
    choices: tuple[Any, ...] | None = None,
    doc: str = "",
) -> Any:
    """A parameter field with a declared range (``ge``/``gt``/``le``) or set of ``choices``."""
    meta = {"ge": ge, "gt": gt, "le": le, "choices": choices, "doc": doc}
    if isinstance(default, list | dict | set):
        raise TypeError("parameter defaults must be immutable (use a tuple)")
    return dataclasses.field(default=default, metadata=meta)


@dataclass(frozen=True)
class StrategyParams:
    """Base of every strategy's parameter dataclass (fields read as attributes).

    ``paper_sections`` (a class attribute, merged over the bases) names the paper's section
    that each parameter belongs to; ``bullet-search strategies NAME`` lists it beside the
    field's ``doc``. A parameter the paper does not have is left out or given as "".
    """

    paper_sections: ClassVar[Mapping[str, str]] = {}

    def to_dict(self) -> dict[str, Any]:
        return {k: _plain(v) for k, v in dataclasses.asdict(self).items()}


def _plain(value: Any) -> Any:
    return list(value) if isinstance(value, tuple) else value


@dataclass(frozen=True)
class NoParams(StrategyParams):
    """A strategy without parameters."""


_NAMES = {int: "integer", float: "number", bool: "true or false", str: "string"}


def _bounds(meta: Mapping[str, Any]) -> str:
    ops = (("ge", ">="), ("gt", ">"), ("le", "<="))
    return " and ".join(f"{op} {_number(meta[k])}" for k, op in ops if meta.get(k) is not None)


def _number(value: float) -> str:
    """10000000 rather than 1e+07 for whole bounds; 0.5 as 0.5."""
    return str(int(value)) if float(value).is_integer() else f"{value:g}"


def _describe(kind: Any, meta: Mapping[str, Any]) -> str:
    """'an integer >= 1', 'a number > 0', 'true or false', 'one of map, sensed', ..."""
    origin = typing.get_origin(kind)
    if origin in (Union, types.UnionType):
        inner = [a for a in typing.get_args(kind) if a is not type(None)]
        return f"{_describe(inner[0], meta)} or null"
    bounds = _bounds(meta)
    if origin is tuple:
        item = _NAMES[typing.get_args(kind)[0]]
        head = f"a non-empty list of at most {MAX_ITEMS} {item}s"
        return head + (f", each {bounds}" if bounds else "")
    if meta.get("choices"):
        return "one of " + ", ".join(str(c) for c in meta["choices"])
    if kind is bool:
        return "true or false"
    name = {int: "an integer", float: "a number", str: "a string"}[kind]
    return name + (" " + bounds if bounds else "")


def _shown(value: Any, limit: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _in_range(value: float, meta: Mapping[str, Any]) -> bool:
    ge, gt, le = meta.get("ge"), meta.get("gt"), meta.get("le")
    return (
        (ge is None or value >= ge) and (gt is None or value > gt) and (le is None or value <= le)
    )


def _coerce(kind: Any, value: Any, meta: Mapping[str, Any]) -> tuple[bool, Any]:
    """(ok, value converted to the declared type)."""
    origin = typing.get_origin(kind)
    if origin in (Union, types.UnionType):
        if value is None:
            return True, None
        inner = [a for a in typing.get_args(kind) if a is not type(None)]
        return _coerce(inner[0], value, meta)
    if origin is tuple:
        if not isinstance(value, list | tuple) or not value or len(value) > MAX_ITEMS:
            return False, value
        item = typing.get_args(kind)[0]
        out = []
        for v in value:
            ok, c = _coerce(item, v, meta)
            if not ok:
                return False, value
            out.append(c)
        return True, tuple(out)
    if kind is bool:
        return isinstance(value, bool), value
    if kind is int:
        ok = isinstance(value, int) and not isinstance(value, bool) and _in_range(value, meta)
        return ok, value
    if kind is float:
        ok = (
            isinstance(value, int | float)
            and not isinstance(value, bool)
            and math.isfinite(value)
            and _in_range(value, meta)
        )
        return ok, float(value) if ok else value
    if kind is str:
        choices = meta.get("choices")
        return isinstance(value, str) and (not choices or value in choices), value
    raise TypeError(f"unsupported parameter type {kind!r}")


def parse_params(params_type: type[P], raw: Mapping[str, Any] | None, strategy: str = "") -> P:
    """The validated parameters: defaults overridden by ``raw`` (InputError on any bad entry).

    The one validation of strategy parameters, used by the CLI (``--param``), config files,
    sweeps and the Python API (``run``, ``RunConfig``).
    """
    raw = raw or {}
    who = f" of strategy '{strategy}'" if strategy else ""
    if not isinstance(raw, Mapping):
        raise InputError(f"strategy parameters{who} must be a mapping, got {type(raw).__name__}")
    fields = {f.name: f for f in dataclasses.fields(params_type)}
    hints = typing.get_type_hints(params_type)
    values: dict[str, Any] = {}
    for key, value in raw.items():
        if key not in fields:
            valid = ", ".join(fields) if fields else "none"
            hint = did_you_mean(str(key), list(fields))
            key = _shown(key, 40).strip("'")
            raise InputError(f"unknown strategy parameter '{key}'{hint}{who}; valid keys: {valid}")
        meta = fields[key].metadata
        ok, converted = _coerce(hints[key], value, meta)
        if not ok:
            raise InputError(
                f"strategy parameter '{key}' must be {_describe(hints[key], meta)}, got {value!r}"
            )
        values[key] = converted
    return params_type(**values)


@dataclass(frozen=True)
class ParamInfo:
    """One declared parameter, as ``bullet-search strategies NAME`` lists it."""

    key: str
    kind: str  # "integer", "number", "true or false", "string", "list of numbers", "... or null"
    default: Any
    bounds: str  # ">= 1 and <= 64", "one of nearest, gain" or ""
    meaning: str  # the field's ``doc``
    section: str  # the paper's section (``paper_sections``), "" when the paper has none


def _kind(kind: Any) -> str:
    origin = typing.get_origin(kind)
    if origin in (Union, types.UnionType):
        inner = [a for a in typing.get_args(kind) if a is not type(None)]
        return f"{_kind(inner[0])} or null"
    if origin is tuple:
        return f"list of {_NAMES[typing.get_args(kind)[0]]}s"
    return _NAMES[kind]


def _range(meta: Mapping[str, Any]) -> str:
    if meta.get("choices"):
        return "one of " + ", ".join(str(c) for c in meta["choices"])
    return _bounds(meta)


def paper_sections(params_type: type[StrategyParams]) -> dict[str, str]:
    """Parameter -> paper section, from the ``paper_sections`` of the class and its bases."""
    out: dict[str, str] = {}
    for cls in reversed(params_type.__mro__):
        out.update(cls.__dict__.get("paper_sections", {}))
    return out


def param_info(
    params_type: type[StrategyParams],
    defaults: Mapping[str, Any] | None = None,
    section: str = "",
) -> list[ParamInfo]:
    """Every declared parameter: type, default (``defaults`` override), range, meaning and
    paper section (``section``, the strategy's, for a parameter ``paper_sections`` omits)."""
    hints = typing.get_type_hints(params_type)
    sections = paper_sections(params_type)
    overrides = dict(defaults or {})
    return [
        ParamInfo(
            f.name,
            _kind(hints[f.name]),
            _plain(overrides.get(f.name, f.default)),
            _range(f.metadata),
            str(f.metadata.get("doc", "")),
            sections.get(f.name, section),
        )
        for f in dataclasses.fields(params_type)
    ]


def describe_params(params_type: type[StrategyParams]) -> list[tuple[str, str, Any]]:
    """(key, expected type and range, default) of every declared parameter."""
    hints = typing.get_type_hints(params_type)
    return [
        (f.name, _describe(hints[f.name], f.metadata), _plain(f.default))
        for f in dataclasses.fields(params_type)
    ]
