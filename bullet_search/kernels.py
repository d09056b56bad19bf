"""The compiled kernels (``bullet_search._kernels``, C) or the pure-Python reference.

A few hot, narrow functions have a C port in ``csrc/_kernels.c``, built by ``pip install``
when a C compiler is there (``setup.py``: an optional extension; without a compiler the
install goes on, pure Python). The pure-Python functions stay the reference: the tests
compare each port with its reference on seeded random inputs (exact equality), and CI runs
the identity check and the test suite both ways.

``BULLET_SEARCH_KERNELS=0`` in the environment (read once, at import) selects the pure-Python
path even when the kernels are built; ``1`` or unset uses them when they are built.
``bullet-search --version`` says which path this process took (``describe``).
"""

from __future__ import annotations

import importlib
import logging
import os
from types import ModuleType

__all__ = ["ENV_VAR", "compiled", "describe"]

ENV_VAR = "BULLET_SEARCH_KERNELS"
_VALUES = ("0", "1")

log = logging.getLogger(__name__)


def _load() -> tuple[ModuleType | None, str]:
    """The extension module (None: pure Python) and a few words on why."""
    value = os.environ.get(ENV_VAR, "1").strip()
    if value == "0":
        return None, f"pure Python: {ENV_VAR}=0"
    try:
        # by name: the extension has no .py source for the import-layer contracts to follow
        kernels = importlib.import_module("bullet_search._kernels")
    except ImportError as exc:
        log.debug("compiled kernels not available (%s): using the pure-Python reference", exc)
        return None, "pure Python: the C kernels were not built"
    return kernels, "compiled C kernels"


compiled, _why = _load()
"""The extension module when this process uses the compiled kernels, else None."""


def describe() -> str:
    """Which path this process took, for ``--version``: 'compiled C kernels' or why not."""
    value = os.environ.get(ENV_VAR)
    note = "" if value is None or value.strip() in _VALUES else f"; {ENV_VAR}={value!r} read as 1"
    return f"{_why}{note}"
