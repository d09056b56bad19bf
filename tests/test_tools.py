"""A test that needs a missing system tool is skipped with the reason, or fails under CI."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
PROBE = """
from tests.tools import need_tool

def test_needs_a_tool_nobody_has():
    need_tool("no-such-tool-bullet-search", install="apt-get install -y no-such-tool")

def test_needs_python():
    assert need_tool("no-such-tool-bullet-search", "{python}", install="-").endswith("{name}")
"""


def _pytest(tmp_path: Path, env_value: str | None) -> subprocess.CompletedProcess[str]:
    probe = tmp_path / "test_probe.py"
    python = Path(sys.executable)
    probe.write_text(PROBE.format(python=python, name=python.name))
    env = {"PATH": "/usr/bin:/bin", "PYTHONPATH": str(REPO)}
    if env_value is not None:
        env["BULLET_SEARCH_REQUIRE_TOOLS"] = env_value
    return subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-ra", "-p", "no:cacheprovider", str(probe)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_a_missing_tool_is_a_skip_with_its_reason(tmp_path: Path) -> None:
    done = _pytest(tmp_path, None)
    assert done.returncode == 0, done.stdout
    assert "1 passed, 1 skipped" in done.stdout
    assert "needs no-such-tool-bullet-search, not found on PATH: apt-get install -y" in done.stdout


def test_under_ci_a_missing_tool_is_a_failure(tmp_path: Path) -> None:
    done = _pytest(tmp_path, "1")
    assert done.returncode == 1, done.stdout
    assert "1 failed, 1 passed" in done.stdout
    assert "BULLET_SEARCH_REQUIRE_TOOLS is set, so this is a failure" in done.stdout
