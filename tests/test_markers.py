"""Every entry of ``SLOW`` (tests/conftest.py) still names a collected test, and the fast subset
(``-m "not slow"``) leaves out exactly the tests it names."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

from tests.conftest import SLOW, is_slow

REPO = Path(__file__).resolve().parent.parent


def _collected(*args: str) -> list[str]:
    done = subprocess.run(
        [sys.executable, "-m", "pytest", "--collect-only", "-q", "-p", "no:cacheprovider", *args],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    # an id may hold an object's address, different in each process
    return [re.sub(r" at 0x[0-9a-f]+", "", ln) for ln in done.stdout.splitlines() if "::" in ln]


def test_every_slow_entry_names_collected_tests_and_the_subset_leaves_them_out() -> None:
    everything = _collected("tests")
    fast = set(_collected("tests", "-m", "not slow"))
    for path, tests in SLOW.items():
        mine = [n for n in everything if n.startswith(path + "::")]
        assert mine, f"{path}: no test collected (renamed or removed? update SLOW)"
        for name in tests:
            hits = [
                n
                for n in mine
                if n.split("::", 1)[1].split("[", 1)[0] == name or n.split("::", 1)[1] == name
            ]
            assert hits, f"{path}::{name}: no such test (renamed? update SLOW)"
    assert fast == {n for n in everything if not is_slow(n)}
    assert 0 < len(everything) - len(fast) < len(everything) // 5  # a subset, most of the suite
