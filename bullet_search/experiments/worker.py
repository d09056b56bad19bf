"""The function a sweep sends to a worker: one config dict in, one picklable payload out.

``execute_run`` is top level and takes and returns plain data, so it runs the same in a local
worker process (``ProcessPoolExecutor`` with the "spawn" context: every worker imports the
package afresh and builds its own PyBullet client per run) and on a Dask worker
(``client.submit``). It never raises for a failing run: the payload then has
``status = "failed"`` and the traceback text, which the parent stores instead of printing.
Workers never touch the database; only the sweep's parent process writes it.
"""

from __future__ import annotations

import os
import platform
import signal
import socket
import sys
import threading
import time
import traceback
from datetime import UTC, datetime
from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as dist_version
from typing import Any

from bullet_search.experiments.codec import config_hash, encode_explored, encode_series

PR_SET_PDEATHSIG = 1  # <linux/prctl.h>


PARENT_POLL_S = 1.0


def _set_parent_death_signal() -> None:
    """Linux: have the kernel send SIGTERM to this process when its parent dies."""
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)
    except (OSError, AttributeError):  # no prctl: the getppid() watch below still works
        pass


def _watch_parent(parent_pid: int) -> None:
    """Exit as soon as the parent is gone (its pid is no longer our parent's)."""
    while True:
        if os.getppid() != parent_pid:
            os._exit(1)
        time.sleep(PARENT_POLL_S)


def init_worker(parent_pid: int) -> None:
    """Initialiser of a sweep's local worker process: die with the sweep, however it ends.

    SIGINT is ignored (the parent handles Ctrl-C and stops the workers); SIGTERM keeps its
    default action (the parent's shutdown and the parent-death signal use it); a daemon thread
    polls ``os.getppid()`` where prctl is not available or the parent was replaced.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    _set_parent_death_signal()
    if os.getppid() != parent_pid:  # the parent died before we got here
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent_pid,), daemon=True).start()


def utc_now() -> str:
    """ISO 8601 UTC timestamp with microseconds (the store's start/finish stamps)."""
    return datetime.now(UTC).isoformat(timespec="microseconds")


def versions() -> dict[str, str | None]:
    """Versions of what produced a run (pybullet read from its metadata, not imported)."""
    import numpy

    from bullet_search._version import __version__

    try:
        pybullet = dist_version("pybullet")
    except PackageNotFoundError:
        pybullet = None
    return {
        "bullet_search": __version__,
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "pybullet": pybullet,
    }


def execute_run(config_dict: dict[str, Any]) -> dict[str, Any]:
    """Run one config; return the payload the store records (ok with metrics, or failed)."""
    started = utc_now()
    t0, cpu0 = time.perf_counter(), time.process_time()
    payload: dict[str, Any] = {
        "hash": None,
        "config": config_dict,
        "started_at": started,
        "host": socket.gethostname(),
        "pid": os.getpid(),
        "versions": versions(),
    }
    try:
        from bullet_search.config import RunConfig
        from bullet_search.simulation.run import run
        from bullet_search.world import load_world, rasterize_obstacles
        from bullet_search.world.resolve import resolve_config

        config = resolve_config(RunConfig.from_dict(config_dict))  # an edited world fails here
        payload["hash"] = config_hash(config)
        world = load_world(config.world)
        result = run(config, world=world)
        payload.update(
            status="ok",
            error=None,
            result=result.to_dict(),
            series=encode_series(result.series),
            explored=(
                encode_explored(result.coverage_owner, rasterize_obstacles(world), world.cell_m)
                if result.coverage_owner is not None
                else None
            ),
        )
    except Exception as exc:  # noqa: BLE001 - a failing run is data, not a crash of the sweep
        payload.update(
            status="failed",
            result=None,
            series=None,
            explored=None,
            error=f"{type(exc).__name__}: {exc}\n\n{traceback.format_exc()}",
        )
    payload["finished_at"] = utc_now()
    payload["wall_s"] = round(time.perf_counter() - t0, 4)
    payload["cpu_s"] = round(time.process_time() - cpu0, 4)
    return payload


def failed_payload(config_dict: dict[str, Any], error: str) -> dict[str, Any]:
    """A failed payload made by the parent when the worker itself was lost (crash, cluster)."""
    now = utc_now()
    return {
        "hash": config_hash(config_dict),
        "config": config_dict,
        "started_at": None,
        "finished_at": now,
        "host": None,
        "pid": None,
        "versions": versions(),
        "status": "failed",
        "error": error,
        "result": None,
        "series": None,
        "explored": None,
        "wall_s": None,
        "cpu_s": None,
    }
