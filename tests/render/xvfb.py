"""A private X server (Debian's ``xvfb``; ``.ci/run`` installs it) whose screen is a file.

Without Xvfb on PATH the test is skipped with the reason (a failure under CI, tests/tools.py).

``Xvfb -fbdir DIR`` keeps its framebuffer in ``DIR/Xvfb_screen0`` as an XWD image, so a
screenshot of whatever is on the screen is reading that file (``read_xwd``), no extra tools.
"""

from __future__ import annotations

import contextlib
import struct
import subprocess
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from tests.tools import need_tool


def read_xwd(path: Path) -> np.ndarray:
    """(height, width, 3) RGB uint8 of a 24/32-bit TrueColor XWD file (X11's xwd format)."""
    data = Path(path).read_bytes()
    fields = struct.unpack(">25I", data[:100])
    header_size, depth, width, height = fields[0], fields[3], fields[4], fields[5]
    byte_order, bits_per_pixel, bytes_per_line, ncolors = (
        fields[7],
        fields[11],
        fields[12],
        fields[19],
    )
    assert depth == 24 and bits_per_pixel == 32, (depth, bits_per_pixel)
    offset = header_size + 12 * ncolors
    raw = np.frombuffer(data, np.uint8, count=bytes_per_line * height, offset=offset)
    px = raw.reshape(height, bytes_per_line)[:, : width * 4].reshape(height, width, 4)
    rgb = px[..., [2, 1, 0]] if byte_order == 0 else px[..., [1, 2, 3]]  # LSB first: B G R x
    return np.ascontiguousarray(rgb)


def accepts_clients(display: str) -> bool:
    """Can a client open ``display`` now (the socket appears before the server is ready)?"""
    import ctypes
    import ctypes.util

    lib = ctypes.util.find_library("X11")
    assert lib is not None, "libX11 is missing"
    x11 = ctypes.CDLL(lib)
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    handle = x11.XOpenDisplay(display.encode())
    if not handle:
        return False
    x11.XCloseDisplay(handle)
    return True


@contextlib.contextmanager
def virtual_display(fbdir: Path, size: tuple[int, int] = (1024, 768)) -> Iterator[str]:
    """Start Xvfb on a free display number; yields the DISPLAY value."""
    exe = need_tool("Xvfb", install="apt-get install -y xvfb")  # else skipped (tests/tools.py)
    fbdir.mkdir(parents=True, exist_ok=True)
    for number in range(91, 140):
        if Path(f"/tmp/.X11-unix/X{number}").exists() or Path(f"/tmp/.X{number}-lock").exists():
            continue
        proc = subprocess.Popen(
            [
                *(exe, f":{number}", "-screen", "0", f"{size[0]}x{size[1]}x24"),
                *("-nolisten", "tcp", "-fbdir", str(fbdir)),
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        for _ in range(200):
            if proc.poll() is not None or accepts_clients(f":{number}"):
                break
            time.sleep(0.05)
        if proc.poll() is None and accepts_clients(f":{number}"):
            try:
                yield f":{number}"
            finally:
                proc.terminate()
                proc.wait(timeout=10)
            return
        proc.kill()
        proc.wait()
    raise AssertionError("no free X display number for Xvfb")
