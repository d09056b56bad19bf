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
import socket
import time
import traceback
from datetime import UTC, datetime
from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as dist_version
from typing import Any

from bullet_search.experiments.codec import config_hash, encode_explored, encode_series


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
