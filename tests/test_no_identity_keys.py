"""No state keyed on ``id()``: CPython reuses a freed object's id for the next object, so a
cache or watch keyed on it carries over to a new object in some processes and not in others.

This is how SOS runs came to differ between fresh processes (about 1 run in 4 on world2): the
lane-point watch in ``strategies/sos/agent.py`` was keyed on ``id(coverer)``, and a new region's
coverer sometimes got the old one's id. Hold the object and compare with ``is`` instead.
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "bullet_search"


def _id_calls(path: Path) -> list[int]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    return [
        node.lineno
        for node in ast.walk(tree)
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "id"
    ]


def test_the_scan_finds_an_id_call(tmp_path):
    sample = tmp_path / "sample.py"
    sample.write_text("cache = {}\ndef f(x):\n    return cache.get(id(x))\n", encoding="utf-8")
    assert _id_calls(sample) == [3]


def test_no_id_calls_in_the_package():
    found = {
        str(path.relative_to(PACKAGE)): lines
        for path in sorted(PACKAGE.rglob("*.py"))
        if (lines := _id_calls(path))
    }
    assert found == {}, f"id() used (its value is reused after the object is freed): {found}"
