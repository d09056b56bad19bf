"""Can PyBullet open its window here? Checked before connecting in GUI mode.

PyBullet's GUI connect ends the whole process (exit status 1) when DISPLAY names an X server it
cannot reach, so the display is opened with libX11 (ctypes) first. No pybullet import.

An X server without other clients (Xvfb, ``xvfb-run``) resets itself when its last client
disconnects, and refuses connections while it does: PyBullet connecting right after a check
that closed its connection then fails now and then ("cannot connect to X server", exit 1).
``hold_gui_display`` therefore keeps the check's connection open until PyBullet's window is up.
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Iterator
from typing import Any

from bullet_search.errors import InputError

OPEN_TRIES = 20  # a resetting X server refuses clients for a few milliseconds
OPEN_PAUSE_S = 0.05


def _open_display() -> tuple[Any, Any] | None:
    """(libX11, Display*) of $DISPLAY, or None off Linux; InputError when it cannot be opened."""
    import ctypes
    import ctypes.util
    import os
    import sys

    if not sys.platform.startswith("linux"):
        return None
    display = os.environ.get("DISPLAY")
    if not display:
        raise InputError("--gui needs a display (DISPLAY is not set); run without --gui")
    lib = ctypes.util.find_library("X11")
    if lib is None:
        raise InputError("--gui needs libX11 (not found on this machine); run without --gui")
    x11 = ctypes.CDLL(lib)
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    for attempt in range(OPEN_TRIES):
        handle = x11.XOpenDisplay(display.encode())
        if handle:
            return x11, handle
        if attempt == 0 and not os.path.exists(f"/tmp/.X11-unix/X{display.lstrip(':')}"):
            break  # nothing listens there: no point in waiting
        time.sleep(OPEN_PAUSE_S)
    raise InputError(
        f"--gui cannot open display {display!r} (no X server there?); run without --gui"
    )


def check_gui_display() -> None:
    """Raise InputError unless an X display can be opened (--gui pre-flight check)."""
    opened = _open_display()
    if opened is not None:
        x11, handle = opened
        x11.XCloseDisplay(handle)


@contextlib.contextmanager
def hold_gui_display() -> Iterator[None]:
    """``check_gui_display``, keeping the connection open for the block (PyBullet's connect)."""
    opened = _open_display()
    try:
        yield
    finally:
        if opened is not None:
            x11, handle = opened
            x11.XCloseDisplay(handle)
