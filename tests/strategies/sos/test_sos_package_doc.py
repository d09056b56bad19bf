"""The sos package's docstring names every one of its modules (a reader's map of the package)."""

from __future__ import annotations

from pathlib import Path

import bullet_search.strategies.sos as sos


def test_the_package_docstring_lists_every_module():
    modules = {p.stem for p in Path(sos.__file__).parent.glob("*.py")} - {"__init__"}
    doc = sos.__doc__ or ""
    missing = sorted(m for m in modules if f"``{m}``" not in doc)
    assert len(modules) >= 20 and not missing, missing
