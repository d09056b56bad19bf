"""Keep C-level prints (PyBullet's banner, per-``loadURDF`` lines) out of the user's terminal.

PyBullet writes with C ``printf`` straight to file descriptors 1 and 2, past ``sys.stdout``;
only redirecting the descriptors themselves (``os.dup2``) silences it.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import sys
import threading
from collections.abc import Iterator


def _flush_c_stdio() -> None:
    """Flush the C library's stdio buffers so nothing buffered leaks after the redirect ends."""
    with contextlib.suppress(OSError, AttributeError, TypeError):
        ctypes.CDLL(None).fflush(None)


class _DescriptorRedirect:
    """Descriptors 1 and 2 to /dev/null while any thread is inside a silenced block.

    File descriptors belong to the process, not to a thread, so this is one object per
    process (``_PROCESS``): the first thread in saves the real descriptors and redirects, the
    last one out restores them. Two threads each saving and restoring on their own (two
    ``run()`` calls on the bullet backend at once) used to leave 1 and 2 on /dev/null for good.
    """

    def __init__(self) -> None:
        # reentrant: the garbage collector may run a forgotten backend's __del__ (close(),
        # silenced) on this thread while it holds the lock; a plain Lock deadlocked there
        self._lock = threading.RLock()
        self._depth = 0
        self._saved: list[int] = []

    def enter(self) -> bool:
        """Redirect (or count one more user); False if there is nothing to redirect."""
        with self._lock:
            if self._depth == 0:
                for stream in (sys.stdout, sys.stderr):
                    with contextlib.suppress(AttributeError, ValueError, OSError):
                        stream.flush()
                try:
                    saved = [os.dup(1), os.dup(2)]
                except OSError:  # no usable descriptors (an embedded interpreter)
                    return False
                devnull = os.open(os.devnull, os.O_WRONLY)
                try:
                    os.dup2(devnull, 1)
                    os.dup2(devnull, 2)
                finally:
                    os.close(devnull)
                self._saved = saved
            self._depth += 1
            return True

    def leave(self) -> None:
        with self._lock:
            if self._depth == 1:
                _flush_c_stdio()  # still counted: a nested block (a __del__) only counts
            self._depth -= 1
            if self._depth == 0:
                os.dup2(self._saved[0], 1)
                os.dup2(self._saved[1], 2)
                for fd in self._saved:
                    os.close(fd)
                self._saved = []


_PROCESS = _DescriptorRedirect()


@contextlib.contextmanager
def silenced_c_output() -> Iterator[None]:
    """Redirect file descriptors 1 and 2 to /dev/null for the duration of the block
    (thread-safe: the descriptors are restored when the last silenced block ends)."""
    entered = _PROCESS.enter()
    try:
        yield
    finally:
        if entered:
            _PROCESS.leave()


class COutputToNull:
    """While a GUI window is open: descriptors 1 and 2 go to /dev/null for good, Python's
    ``sys.stdout`` / ``sys.stderr`` keep writing to the terminal.

    PyBullet's GUI thread prints from C at any time after connecting ("ven = Mesa/X.org", thread
    start/stop lines), so a block around ``connect`` is not enough. Here the original
    descriptors are duplicated, 1 and 2 are pointed at /dev/null, and the Python streams that
    wrote to 1 and 2 are replaced by streams on the duplicates (a stream that was already
    replaced, e.g. by a test's capture, is left alone). ``stop`` undoes it all.
    """

    def __init__(self) -> None:
        self._saved: list[int] = []
        self._streams: list[tuple[str, object]] = []

    def start(self) -> None:
        if self._saved:
            return
        for name in ("stdout", "stderr"):
            with contextlib.suppress(AttributeError, ValueError, OSError):
                getattr(sys, name).flush()
        try:
            self._saved = [os.dup(1), os.dup(2)]
        except OSError:
            self._saved = []
            return
        for fd, name in ((1, "stdout"), (2, "stderr")):
            stream = getattr(sys, name)
            try:
                uses_fd = stream.fileno() == fd
            except (AttributeError, ValueError, OSError):
                uses_fd = False
            if uses_fd:
                dup = os.fdopen(
                    os.dup(self._saved[fd - 1]),
                    "w",
                    buffering=1,
                    encoding=getattr(stream, "encoding", None) or "utf-8",
                    errors=getattr(stream, "errors", None) or "strict",
                )
                self._streams.append((name, stream))
                setattr(sys, name, dup)
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        os.close(devnull)

    def stop(self) -> None:
        if not self._saved:
            return
        _flush_c_stdio()
        for name, original in self._streams:
            replacement = getattr(sys, name)
            with contextlib.suppress(AttributeError, ValueError, OSError):
                replacement.flush()
            setattr(sys, name, original)
            with contextlib.suppress(AttributeError, ValueError, OSError):
                replacement.close()
        self._streams = []
        os.dup2(self._saved[0], 1)
        os.dup2(self._saved[1], 2)
        for fd in self._saved:
            os.close(fd)
        self._saved = []
