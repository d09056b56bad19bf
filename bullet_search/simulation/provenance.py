"""What produced a run (``result.json``'s ``provenance``): versions, source revision, platform.

Versions are read from the installed distributions' metadata (nothing is imported, so a grid
run never loads pybullet). The source revision is ``git rev-parse HEAD`` of the checkout the
package runs from, when it runs from one; an installed wheel has the commit it was built from
when it was built from a checkout (``pip install .`` from a clone; ``setup.py``'s build step), else
``null``. The same machine and checkout give the same provenance, so two identical runs still
have identical ``result.json`` files apart from ``timing``. It is read once per process (the
code a process runs is the code it imported) and copied out.
"""

from __future__ import annotations

import copy
import functools
import platform
import shutil
import subprocess
from importlib import resources
from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as dist_version
from typing import Any

from bullet_search._version import __version__
from bullet_search.paths import REPO_ROOT

DISTRIBUTIONS = ("numpy", "scipy", "pybullet", "shapely")
GIT_TIMEOUT_S = 2.0


def _version(dist: str) -> str | None:
    try:
        return dist_version(dist)
    except PackageNotFoundError:
        return None


def source_revision() -> str | None:
    """The commit of the checkout holding the package, else the commit an installed wheel was
    built from (``_revision.txt``, written by ``setup.py``'s build step), else None."""
    git = shutil.which("git")
    if git is None or not (REPO_ROOT / ".git").exists() or not (REPO_ROOT / "worlds").is_dir():
        return built_revision()
    try:
        done = subprocess.run(
            [git, "-C", str(REPO_ROOT), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=GIT_TIMEOUT_S,
            check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    revision = done.stdout.strip()
    return revision if done.returncode == 0 and revision else None


def built_revision() -> str | None:
    """The commit recorded in the wheel at build time, or None (built without git)."""
    try:
        text = resources.files("bullet_search").joinpath("_revision.txt").read_text("ascii")
    except (OSError, UnicodeDecodeError):
        return None
    revision = text.strip()
    is_hex = len(revision) == 40 and all(c in "0123456789abcdef" for c in revision)
    return revision if is_hex else None


def provenance() -> dict[str, Any]:
    """Versions (python, bullet_search, numpy, scipy, pybullet, shapely), revision, platform."""
    return copy.deepcopy(_read_provenance())


@functools.cache
def _read_provenance() -> dict[str, Any]:
    versions: dict[str, str | None] = {
        "python": platform.python_version(),
        "bullet_search": __version__,
    }
    versions.update({dist: _version(dist) for dist in DISTRIBUTIONS})
    return {
        "versions": versions,
        "source_revision": source_revision(),
        "platform": {
            "system": platform.system(),
            "machine": platform.machine(),
            "platform": platform.platform(),
            "python_implementation": platform.python_implementation(),
        },
    }
