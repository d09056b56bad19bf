"""Module names tell rooms apart (issue #35 point 7): a file name appears once in the package,
except where the pairing is the point -- ``cli/X.py`` is the command for ``experiments/X.py``
(or ``simulation/run.py``), and ``base.py`` is each layer's protocol."""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import bullet_search

PACKAGE = Path(bullet_search.__file__).parent
PAIRED = {
    "base.py": {"strategies/base.py", "backends/base.py"},
    "compare.py": {"cli/compare.py", "experiments/compare.py"},
    "export.py": {"cli/export.py", "experiments/export.py"},
    "report.py": {"cli/report.py", "experiments/report.py"},
    "sweep.py": {"cli/sweep.py", "experiments/sweep.py"},
    "run.py": {"cli/run.py", "simulation/run.py"},
}


def test_no_two_modules_share_a_name_but_the_declared_pairs() -> None:
    where: dict[str, set[str]] = defaultdict(set)
    for path in PACKAGE.rglob("*.py"):
        if path.name != "__init__.py":
            where[path.name].add(path.relative_to(PACKAGE).as_posix())
    shared = {name: paths for name, paths in where.items() if len(paths) > 1}
    assert shared == PAIRED
