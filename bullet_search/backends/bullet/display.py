"""Can PyBullet open its window here? Checked before connecting in GUI mode.

PyBullet's GUI connect ends the whole process (exit status 1) when DISPLAY names an X server it
cannot reach, so the display is opened once with libX11 (ctypes) first. No pybullet import.
"""

from __future__ import annotations

from bullet_search.errors import InputError


def check_gui_display() -> None:
    """Raise InputError unless an X display can be opened (--gui pre-flight check).

    PyBullet's GUI connect ends the whole process (exit status 1, its message hidden by the
    output silencer) when DISPLAY names an X server it cannot reach, so the display is opened
    once with libX11 first. Without DISPLAY the physics client raises the same InputError.
    """
    import ctypes
    import ctypes.util
    import os
    import sys

    if not sys.platform.startswith("linux"):
        return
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
    handle = x11.XOpenDisplay(display.encode())
    if not handle:
        raise InputError(
            f"--gui cannot open display {display!r} (no X server there?); run without --gui"
        )
    x11.XCloseDisplay(handle)
