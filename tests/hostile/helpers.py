"""Running the installed ``bullet-search`` console script in a subprocess, as a user would."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
TINY_RUN = ["--backend", "grid", "--steps", "3", "--no-plots", "--quiet"]


def console_script() -> list[str]:
    """The installed entry point (beside this Python), else ``python -m``."""
    exe = Path(sys.executable).with_name("bullet-search")
    if exe.exists():
        return [str(exe)]
    found = shutil.which("bullet-search")
    return [found] if found else [sys.executable, "-m", "bullet_search.cli.main"]


def cli_env(**extra: str) -> dict[str, str]:
    """The environment with this checkout first on PYTHONPATH (so the script runs this code)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(REPO)] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else [])
    )
    env.pop("BULLET_SEARCH_LOG_LEVEL", None)
    env.update(extra)
    return env


def bullet_search(*argv: str, cwd: Path | None = None, **extra: str) -> subprocess.CompletedProcess:
    """Run the console script to completion; the timeout only guards against a hang."""
    return subprocess.run(
        [*console_script(), *argv],
        capture_output=True,
        text=True,
        cwd=cwd,
        env=cli_env(**extra),
        timeout=600,
    )


def error_lines(stderr: str) -> list[str]:
    return [line for line in stderr.splitlines() if line.strip()]
