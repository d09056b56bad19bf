"""Strategies by name (docs/design.md): built-ins plus any registered by a user's package.

A user adds a strategy without editing the core in one of three ways:

- from Python: ``register_strategy(MyStrategy)`` (or ``default_registry().register``) — the
  process has one default registry, which ``run`` and the CLI use;
- from a package: an entry point in the group ``bullet_search.strategies`` pointing at a
  Strategy subclass (found by every process, the CLI and sweep workers included);
- from the environment (the command line, quick experiments, Dask workers):
  ``BULLET_SEARCH_EXTRA_STRATEGIES=module:Class[,module:Class...]``, where ``module`` is an
  importable module or a path to a ``.py`` file. The variable is read on every lookup, so what
  it names is registered exactly while it is set.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.util
import os
import sys
from importlib import import_module
from importlib.metadata import entry_points
from pathlib import Path
from types import ModuleType
from typing import TypeVar

from bullet_search.config import did_you_mean
from bullet_search.errors import InputError
from bullet_search.strategies.base import Strategy

EXTRA_ENV = "BULLET_SEARCH_EXTRA_STRATEGIES"
ENTRY_POINT_GROUP = "bullet_search.strategies"
S = TypeVar("S", bound=type[Strategy])
BUILTIN = {
    "frontier": "bullet_search.strategies.frontier:FrontierStrategy",
    "ars": "bullet_search.strategies.ars:ARSStrategy",
    "prs": "bullet_search.strategies.prs:PRSStrategy",
    "sos": "bullet_search.strategies.sos:SOSStrategy",
    "sos-plus": "bullet_search.strategies.sos:SOSPlusStrategy",
}


def _import_module(module: str) -> ModuleType:
    """An importable module by name, or a ``.py`` file by path (imported once per process)."""
    if not module.endswith(".py"):
        return import_module(module)
    path = Path(module).resolve()
    name = f"bullet_search_plugin_{path.stem}"
    loaded = sys.modules.get(name)
    if loaded is not None and Path(str(loaded.__file__)).resolve() == path:
        return loaded
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None or not path.is_file():
        raise ImportError(f"no such file {module}")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    try:
        spec.loader.exec_module(mod)
    except BaseException:
        del sys.modules[name]  # a failed import leaves nothing half-made behind
        raise
    return mod


def load_strategy_class(spec: str, source: str = EXTRA_ENV) -> type[Strategy]:
    """``module:Class`` -> the Strategy subclass, or a one-line InputError naming ``source``."""
    module, _, attr = spec.strip().partition(":")
    try:
        cls = getattr(_import_module(module), attr)
    except (ImportError, AttributeError, ValueError, SyntaxError) as exc:
        raise InputError(f"{source}: cannot load '{spec}' ({exc})") from None
    if not (isinstance(cls, type) and issubclass(cls, Strategy) and cls.name):
        raise InputError(f"{source}: '{spec}' is not a Strategy subclass with a `name`")
    return cls


class StrategyRegistry:
    """Name -> Strategy class: registered classes, then the environment's, then built-ins and
    entry points (imported lazily, on first use)."""

    def __init__(self) -> None:
        self._classes: dict[str, type[Strategy]] = {}
        self._lazy: dict[str, str] = dict(BUILTIN)
        for ep in entry_points(group=ENTRY_POINT_GROUP):
            self._lazy.setdefault(ep.name, ep.value)
        self._from_env: dict[str, type[Strategy]] = {}  # spec -> class, imported once

    def register(self, cls: S, replace: bool = False) -> S:
        """Add ``cls`` under ``cls.name``; returns it. A name already taken by another class
        (a built-in such as ``sos`` included) is an InputError unless ``replace`` is True."""
        if not (isinstance(cls, type) and issubclass(cls, Strategy)):
            raise TypeError(f"{cls!r} is not a subclass of bullet_search.Strategy")
        if not cls.name:
            raise ValueError("a strategy class needs a non-empty `name`")
        taken = self._taken_by(cls.name)
        if taken is not None and taken != class_spec(cls) and not replace:
            raise InputError(
                f"strategy name '{cls.name}' is taken by {taken}; give your strategy another "
                "name, or register it with replace=True"
            )
        self._classes[cls.name] = cls
        return cls

    def _taken_by(self, name: str) -> str | None:
        if name in self._classes:
            return class_spec(self._classes[name])
        return self._lazy.get(name)

    def _environment(self) -> dict[str, type[Strategy]]:
        """The classes ``BULLET_SEARCH_EXTRA_STRATEGIES`` names right now, by strategy name;
        one named like a built-in or an entry point is an InputError (it would shadow it)."""
        out: dict[str, type[Strategy]] = {}
        for spec in filter(None, (s.strip() for s in os.environ.get(EXTRA_ENV, "").split(","))):
            if spec not in self._from_env:
                self._from_env[spec] = load_strategy_class(spec)
            cls = self._from_env[spec]
            if cls.name in self._lazy:
                raise InputError(
                    f"{EXTRA_ENV}: '{spec}' is named '{cls.name}', which is taken by "
                    f"{self._lazy[cls.name]}; give the plug-in another name"
                )
            out[cls.name] = cls
        return out

    def implementation_id(self, name: str) -> str | None:
        """What implements ``name``, for the sweep store's key: None for the project's own
        strategy of that name (its key is the config's alone), else ``module:Class`` and, for
        a plug-in loaded from a ``.py`` file, that file's sha256."""
        cls = self.get(name)
        spec = class_spec(cls)
        if name in BUILTIN and cls is _builtin_class(name):
            return None
        module = sys.modules.get(cls.__module__)
        path = getattr(module, "__file__", None) if module is not None else None
        if cls.__module__.startswith("bullet_search_plugin_") and path:
            digest = hashlib.sha256(Path(path).read_bytes()).hexdigest()
            return f"{spec}@sha256:{digest}"
        return spec

    def names(self) -> list[str]:
        return sorted(set(self._classes) | set(self._environment()) | set(self._lazy))

    def get(self, name: str) -> type[Strategy]:
        """The class registered as ``name``; an unknown name is a one-line InputError."""
        if name in self._classes:
            return self._classes[name]
        env = self._environment()
        if name in env:
            return env[name]
        if name in self._lazy:
            spec = self._lazy[name]
            if BUILTIN.get(name) == spec:  # the project's own: an import error is a bug, raised
                return _builtin_class(name)
            return load_strategy_class(spec, source=f"entry point '{name}'")
        raise InputError(
            f"unknown strategy '{name}'{did_you_mean(name, self.names())}; "
            f"choose from {', '.join(self.names())}"
        )


@functools.cache
def default_registry() -> StrategyRegistry:
    """The process's one registry (built-ins, entry points, the environment, ``register``).

    Made on first use and kept, by design: ``register_strategy`` then ``run`` see one registry.
    """
    return StrategyRegistry()


def register_strategy(cls: S, replace: bool = False) -> S:
    """Register a Strategy subclass in the default registry under ``cls.name``; returns ``cls``.

    A name already taken (``sos``, another plug-in's) is refused unless ``replace`` is True.
    Usable as a class decorator. The CLI and sweep workers are other processes: there, name the
    class in ``BULLET_SEARCH_EXTRA_STRATEGIES`` or declare an entry point (module docstring).
    """
    return default_registry().register(cls, replace=replace)


def _builtin_class(name: str) -> type:
    """The project's own class for ``name``, by identity: a package may re-export it
    (``strategies.sos`` re-exports ``strategies.sos.strategy``'s), so its spec string need
    not be the class's ``module:QualifiedName``."""
    module, _, attr = BUILTIN[name].partition(":")
    found: type = getattr(import_module(module), attr)
    return found


def class_spec(cls: type) -> str:
    """``module:QualifiedName`` of a class (how BUILTIN and entry points name theirs)."""
    return f"{cls.__module__}:{cls.__qualname__}"
