"""docs/paper-map.md's code references resolve: every ``file.py``, ``file.py: Name.member`` and
``test_file.py::test_name`` it cites names a file of the package or the tests that defines it."""

from __future__ import annotations

import ast
import re
from functools import cache
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MAP = ROOT / "docs" / "paper-map.md"
REF = re.compile(r"`([\w/]+\.py)(?:(::)(\w+)|: ([\w.]+))?`")


@cache
def _files(name: str) -> tuple[Path, ...]:
    """The repository's file ``name``, or the package's, tests' and benchmarks' files whose path
    ends with it (``sos/fresh.py``)."""
    if (ROOT / name).is_file():
        return (ROOT / name,)
    found = [*ROOT.glob(f"bullet_search/**/{name}"), *ROOT.glob(f"tests/**/{name}")]
    found += ROOT.glob(f"benchmarks/{name}")
    return tuple(p for p in found if p.as_posix().endswith("/" + name))


@cache
def _names(path: Path) -> frozenset[str]:
    """``Name`` and ``Name.member`` for the file's classes, functions and assigned names
    (a class's methods, class attributes and ``self.x`` attributes included)."""
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            out.add(node.name)
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            out.add(node.id)
        if isinstance(node, ast.ClassDef):
            for sub in ast.walk(node):
                if isinstance(sub, ast.FunctionDef | ast.AsyncFunctionDef):
                    out.add(f"{node.name}.{sub.name}")
                elif isinstance(sub, ast.AnnAssign | ast.Assign):
                    targets = sub.targets if isinstance(sub, ast.Assign) else [sub.target]
                    for t in targets:
                        if isinstance(t, ast.Name):
                            out.add(f"{node.name}.{t.id}")
                        elif isinstance(t, ast.Attribute) and isinstance(t.value, ast.Name):
                            out.add(f"{node.name}.{t.attr}")
    return frozenset(out)


def _unresolved(text: str) -> list[str]:
    bad = []
    for match in REF.finditer(text):
        name, _, test, symbol = match.groups()
        files = _files(name)
        wanted = test or symbol
        if not files or (wanted and not any(wanted in _names(f) for f in files)):
            bad.append(match.group(0))
    return bad


def test_every_code_reference_resolves():
    text = MAP.read_text(encoding="utf-8")
    assert len(REF.findall(text)) > 100  # the map cites the code throughout
    assert _unresolved(text) == []


def test_a_reference_to_something_gone_is_caught():
    gone = "`agent.py: SOSAgent._watch_target`"
    assert _unresolved(gone) == [gone]
    assert _unresolved("`watch.py: ProgressWatch.watch_target`") == []
    assert _unresolved("`nowhere.py`, `test_sos_rules.py::test_no_such_test`") != []
