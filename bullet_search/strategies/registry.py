"""Strategies by name (SPEC section 3): built-ins plus any registered by a user's package.

A user adds a strategy without editing the core either by calling ``register`` or by declaring
an entry point in the group ``bullet_search.strategies`` pointing at a Strategy subclass, or
(tests, quick experiments, Dask workers) by the environment variable
``BULLET_SEARCH_EXTRA_STRATEGIES=module:Class[,module:Class...]``: each class is imported when
a registry is made and registered under its ``name``.
"""

from __future__ import annotations

import os
from importlib import import_module
from importlib.metadata import entry_points

from bullet_search.config import did_you_mean
from bullet_search.errors import InputError
from bullet_search.strategies.base import Strategy

EXTRA_ENV = "BULLET_SEARCH_EXTRA_STRATEGIES"
BUILTIN = {
    "frontier": "bullet_search.strategies.frontier:FrontierStrategy",
    "ars": "bullet_search.strategies.ars:ARSStrategy",
    "prs": "bullet_search.strategies.prs:PRSStrategy",
    "sos": "bullet_search.strategies.sos:SOSStrategy",
    "sos-plus": "bullet_search.strategies.sos:SOSPlusStrategy",
}


class StrategyRegistry:
    """Name -> Strategy class; built-ins are imported lazily."""

    def __init__(self) -> None:
        self._classes: dict[str, type[Strategy]] = {}
        self._lazy: dict[str, str] = dict(BUILTIN)
        for ep in entry_points(group="bullet_search.strategies"):
            self._lazy.setdefault(ep.name, ep.value)
        for spec in filter(None, os.environ.get(EXTRA_ENV, "").split(",")):
            module, _, attr = spec.strip().partition(":")
            try:
                self.register(getattr(import_module(module), attr))
            except (ImportError, AttributeError, ValueError) as exc:
                raise InputError(f"{EXTRA_ENV}: cannot load '{spec}' ({exc})") from None

    def register(self, cls: type[Strategy]) -> type[Strategy]:
        if not cls.name:
            raise ValueError("a strategy class needs a non-empty `name`")
        self._classes[cls.name] = cls
        return cls

    def names(self) -> list[str]:
        return sorted(set(self._classes) | set(self._lazy))

    def get(self, name: str) -> type[Strategy]:
        if name in self._classes:
            return self._classes[name]
        if name in self._lazy:
            module, _, attr = self._lazy[name].partition(":")
            cls = getattr(import_module(module), attr)
            self._classes[name] = cls
            return cls
        raise InputError(
            f"unknown strategy '{name}'{did_you_mean(name, self.names())}; "
            f"choose from {', '.join(self.names())}"
        )


def default_registry() -> StrategyRegistry:
    """A registry with the built-in and entry-point strategies."""
    return StrategyRegistry()
