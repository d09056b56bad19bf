"""System tools some tests drive (Xvfb, Chromium): found on PATH, or the test is skipped.

A skip names the tool and how to install it, and pytest's summary (``-ra``) lists it. CI
(``.ci/run``) installs the tools and sets ``BULLET_SEARCH_REQUIRE_TOOLS=1``, which turns each
such skip into a failure, so CI always runs these tests.
"""

from __future__ import annotations

import os
import shutil

import pytest

REQUIRE_TOOLS_ENV = "BULLET_SEARCH_REQUIRE_TOOLS"


def need_tool(*names: str, install: str) -> str:
    """The path of the first of ``names`` on PATH; otherwise skip (fail under CI's variable)."""
    for name in names:
        found = shutil.which(name)
        if found:
            return found
    reason = f"needs {names[0]}, not found on PATH: {install} (.ci/run does)"
    if os.environ.get(REQUIRE_TOOLS_ENV, "") not in ("", "0"):
        pytest.fail(f"{reason}; {REQUIRE_TOOLS_ENV} is set, so this is a failure", pytrace=False)
    pytest.skip(reason)
