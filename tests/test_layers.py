"""The package's import graph keeps its layers (docs/design.md, "Layers").

The contracts are in ``.importlinter``: layers import downwards only; strategies, coordination,
navigation, maps, metrics and world never import a backend; only ``backends/`` imports
``backends/bullet`` and pybullet; coordination, maps and metrics (pure algorithms) never
raise the user-input error.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_import_contracts_kept():
    lint = shutil.which("lint-imports")
    assert lint is not None, "import-linter is part of the test extra: pip install -e '.[test]'"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), *sys.path]))
    proc = subprocess.run(
        [lint, "--config", str(ROOT / ".importlinter"), "--no-cache"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        env=env,
    )
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-1000:]
    assert "4 kept, 0 broken" in proc.stdout, proc.stdout[-2000:]
