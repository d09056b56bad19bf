"""Build hook (hatchling): a wheel built from a git checkout records the commit it was built from.

``pip install .`` from a clone builds a wheel; without this, the installed package had no way
to know its revision and ``result.json``'s ``provenance.source_revision`` was null. The commit
is written to ``bullet_search/_revision.txt`` inside the wheel (never into the source tree);
``simulation/provenance.py`` reads it when the package does not run from a checkout. A wheel
built without git or outside a checkout (e.g. from the sdist) records nothing.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path
from typing import Any

from hatchling.builders.hooks.plugin.interface import BuildHookInterface

REVISION_FILE = "bullet_search/_revision.txt"


class CustomBuildHook(BuildHookInterface):  # type: ignore[type-arg,misc,unused-ignore]
    def initialize(self, version: str, build_data: dict[str, Any]) -> None:
        self._tmp: str | None = None
        if self.target_name != "wheel" or version == "editable":
            return  # an editable install runs from the checkout: git answers at run time
        revision = _git_head(Path(self.root))
        if revision is None:
            return
        self._tmp = tempfile.mkdtemp(prefix="bullet-search-build-")
        path = Path(self._tmp) / "_revision.txt"
        path.write_text(revision + "\n", encoding="ascii")
        build_data["force_include"][str(path)] = REVISION_FILE

    def finalize(self, version: str, build_data: dict[str, Any], artifact_path: str) -> None:
        if self._tmp is not None:
            shutil.rmtree(self._tmp, ignore_errors=True)


def _git_head(root: Path) -> str | None:
    git = shutil.which("git")
    if git is None or not (root / ".git").exists():
        return None
    try:
        done = subprocess.run(
            [git, "-C", str(root), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    revision = done.stdout.strip()
    return revision if done.returncode == 0 and len(revision) == 40 else None
