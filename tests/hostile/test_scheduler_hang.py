"""A scheduler address that accepts TCP and never answers is refused within the timeout."""

from __future__ import annotations

import socket
import threading
import time

import pytest

from tests.hostile.helpers import bullet_search

pytest.importorskip("distributed", reason="--scheduler needs the [cluster] extra (Dask)")


@pytest.fixture
def silent_server():
    """A loopback TCP server that accepts every connection and never sends a byte."""
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(16)
    held: list[socket.socket] = []
    stop = threading.Event()

    def accept() -> None:
        server.settimeout(0.2)
        while not stop.is_set():
            try:
                conn, _ = server.accept()
            except OSError:
                continue
            held.append(conn)

    thread = threading.Thread(target=accept, daemon=True)
    thread.start()
    yield f"tcp://127.0.0.1:{server.getsockname()[1]}"
    stop.set()
    thread.join(5)
    for conn in held:
        conn.close()
    server.close()


def test_a_scheduler_that_never_answers_is_one_line_within_its_timeout(tmp_path, silent_server):
    start = time.monotonic()
    done = bullet_search(
        "sweep",
        "--db",
        str(tmp_path / "s.db"),
        "--worlds",
        "world2",
        "--strategies",
        "frontier",
        "--robots",
        "2",
        "--seeds",
        "1",
        "--backend",
        "grid",
        "--steps",
        "3",
        "--scheduler",
        silent_server,
        "--scheduler-timeout",
        "2",
        cwd=tmp_path,
        HOME=str(tmp_path),
    )
    took = time.monotonic() - start
    assert done.returncode == 2, done.stderr
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "no answer from a Dask scheduler within 2 s" in lines[0]
    assert took < 60  # was: no end (the handshake had no deadline)
