"""The whole package type-checks under the mypy configuration in pyproject.toml ([tool.mypy]);
no module is excluded."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_mypy_clean():
    mypy = shutil.which("mypy")
    assert mypy is not None, "mypy is part of the test extra: pip install -e '.[test]'"
    proc = subprocess.run(
        [mypy, "--no-incremental"], cwd=ROOT, capture_output=True, text=True, timeout=600
    )
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-1000:]
    assert "Success: no issues found" in proc.stdout
