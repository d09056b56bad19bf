"""Compile a checkout's bytecode before it is timed: a user's install has it, a fresh clone not.

``pip install`` writes ``__pycache__`` for the package; a clone does not until the first import
writes it, and never where ``PYTHONDONTWRITEBYTECODE`` is set (as on the development VM). There
every timed process compiled bullet_search's ~100 modules from source again, 0.1-0.5 s of its
wall time (``results.md``, "Session of 2026-12-22, third round"). Each harness calls
``ensure_bytecode`` on every checkout it times, before its first timed run.
"""

from __future__ import annotations

import compileall
from pathlib import Path


def ensure_bytecode(checkout: Path) -> None:
    """Write (or refresh) the ``.pyc`` files of ``checkout/bullet_search``; quiet."""
    package = Path(checkout) / "bullet_search"
    if not package.is_dir():
        raise SystemExit(f"{checkout}: no bullet_search/ package to time there")
    if not compileall.compile_dir(str(package), quiet=1):
        raise SystemExit(f"{package}: a module does not compile")
