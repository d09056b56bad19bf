"""Build steps pyproject.toml cannot say: the optional C kernels and the shipped data folders.

* ``bullet_search._kernels`` (``csrc/_kernels.c``) is an optional extension: when it cannot be
  built (no C compiler, no Python headers) the install goes on without it, with one line on
  the build's log, and the package runs its pure-Python reference (``bullet_search/kernels.py``).
  Compiled with ``-ffp-contract=off`` so no fused multiply-add changes a rounding.
* The top-level ``worlds/`` and ``urdf/`` folders ship inside a built wheel as
  ``bullet_search/data/worlds`` and ``bullet_search/data/urdf`` (found by
  ``bullet_search/paths.py``); an editable install reads them beside the package.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext
from setuptools.command.build_py import build_py

HERE = Path(__file__).resolve().parent
DATA_FOLDERS = ("worlds", "urdf")


def _not_built(exc: Exception) -> None:
    reason = " ".join(str(exc).split())[:200] or type(exc).__name__
    print(
        f"bullet-search: C kernels not built ({reason}); the pure-Python implementation "
        "will be used",
        file=sys.stderr,
    )


class OptionalBuildExt(build_ext):
    """Build the kernels if this machine can; otherwise one line and a pure-Python install.

    Always compiled afresh (a small file): an extension left in ``build/`` by an earlier
    build must not ship from a build that could not compile it.
    """

    def build_extension(self, ext: Extension) -> None:
        if self.compiler.compiler_type == "unix":
            ext.extra_compile_args = ["-O2", "-ffp-contract=off", "-fno-fast-math"]
        self.force = True
        try:
            super().build_extension(ext)
        except Exception as exc:  # a missing or failing compiler: any error of the toolchain
            _not_built(exc)
            Path(self.get_ext_fullpath(ext.name)).unlink(missing_ok=True)

    def run(self) -> None:
        try:
            super().run()
        except Exception as exc:  # e.g. no compiler found at all (distutils' setup errors)
            _not_built(exc)
            for ext in self.extensions:
                Path(self.get_ext_fullpath(ext.name)).unlink(missing_ok=True)


def _git_head(root: Path) -> str | None:
    """The checkout's commit, or None (no git, not a checkout, e.g. built from the sdist)."""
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


class BuildPyWithData(build_py):
    """Copy ``worlds/`` and ``urdf/`` into the built package as ``bullet_search/data/``, and
    record the commit a wheel is built from in ``bullet_search/_revision.txt`` (so
    ``pip install .`` from a clone knows its ``provenance.source_revision``)."""

    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False):
            return  # an editable install reads the checkout's folders (bullet_search/paths.py)
        revision = _git_head(HERE)
        if revision is not None:
            target = Path(self.build_lib) / "bullet_search" / "_revision.txt"
            target.write_text(revision + "\n", encoding="ascii")
        for name in DATA_FOLDERS:
            source = HERE / name
            target = Path(self.build_lib) / "bullet_search" / "data" / name
            shutil.rmtree(target, ignore_errors=True)  # no stale file from an earlier build
            shutil.copytree(
                source, target, ignore=shutil.ignore_patterns("__pycache__"), dirs_exist_ok=True
            )


setup(
    ext_modules=[
        Extension(
            "bullet_search._kernels",
            sources=[os.path.join("csrc", "_kernels.c")],
            optional=True,
        )
    ],
    cmdclass={"build_ext": OptionalBuildExt, "build_py": BuildPyWithData},
)
