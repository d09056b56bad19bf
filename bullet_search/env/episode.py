"""An env episode as a normal run: its Result, run folder, sweep-database row and video.

The episode's ``Simulation`` is the CLI's, so ``collect_result`` (the code behind every
result.json) turns it into the same ``Result``; the run folder is written by the same
``write_run_folder`` (plus ``env.json`` with the env's options), and ``record_episode`` stores
it in a sweep database the way a sweep worker does, so ``bullet-search report`` lists it.
"""

from __future__ import annotations

import json
import os
import socket
import time
from pathlib import Path
from typing import Any

from bullet_search.simulation.loop import Simulation
from bullet_search.simulation.result import Result
from bullet_search.simulation.run import collect_result
from bullet_search.world.model import World


class EpisodeClock:
    """Wall time since reset and time spent inside ``step`` (result.json's timing)."""

    def __init__(self) -> None:
        self.started = time.perf_counter()
        self.loop_s = 0.0

    def add_step(self, seconds: float) -> None:
        self.loop_s += seconds

    @property
    def wall_s(self) -> float:
        return time.perf_counter() - self.started


class EpisodeVideo:
    """``bullet-search run --video`` for env episodes: one video file per episode (the last)."""

    def __init__(self, path: Path, world: World, config: Any) -> None:
        from bullet_search.render.recorder import VideoRecorder, run_title
        from bullet_search.render.video import VideoOptions

        title = run_title(config.strategy, world.name, config.backend, config.robots, config.seed)
        self.recorder = VideoRecorder(
            path, VideoOptions(), world, config.backend, config.robots, config.robot_radius_m, title
        )
        self.done = False

    def observe(self, sim: Simulation) -> None:
        self.recorder(sim.snapshot())

    def finish(self, abort: bool = False) -> None:
        if self.done:
            return
        self.done = True
        if abort:
            self.recorder.abort()
        else:
            self.recorder.finish()


def episode_result(sim: Simulation, world: World, clock: EpisodeClock) -> Result:
    """The episode so far as a ``Result`` (exactly what ``run()`` returns, timing aside)."""
    return collect_result(sim, world, clock.wall_s, clock.loop_s)


def write_episode(
    result: Result,
    sim: Simulation,
    world: World,
    env_options: dict[str, Any],
    out: Path | None = None,
    plots: bool = True,
) -> Path:
    """Write the run folder (config.json, result.json, series.csv, plots) plus env.json."""
    from bullet_search.render.runfolder import default_run_dir, write_run_folder

    # the folder is checked once, when it takes its name; env.json is written inside it before
    return write_run_folder(
        result,
        Path(out) if out is not None else default_run_dir(result.config),
        sim.truth_occupied,
        world.cell_m,
        plots=plots,
        extra_json={"env.json": env_options},
    )


def record_episode(result: Result, sim: Simulation, world: World, db: Path) -> str:
    """Store the episode in a sweep database (as a sweep worker's payload); return its hash.

    The key is the run's config hash: an episode replaces nothing already stored under the
    same config (``Store.record`` keeps an existing ok row), so give each policy its own
    ``policy_name``.
    """
    from bullet_search.experiments.codec import config_hash, encode_explored, encode_series
    from bullet_search.experiments.store import Store
    from bullet_search.experiments.worker import utc_now, versions

    run_hash = config_hash(result.config)
    now = utc_now()
    payload = {
        "hash": run_hash,
        "config": result.config,
        "started_at": now,
        "finished_at": now,
        "host": socket.gethostname(),
        "pid": os.getpid(),
        "versions": versions(),
        "status": "ok",
        "error": None,
        "result": json.loads(json.dumps(result.to_dict())),
        "series": encode_series(result.series),
        "explored": (
            encode_explored(result.coverage_owner, sim.truth_occupied, world.cell_m)
            if result.coverage_owner is not None
            else None
        ),
        "wall_s": result.timing.get("wall_s"),
        "cpu_s": None,
    }
    with Store.open(Path(db)) as store:
        store.record(run_hash, payload)
    return run_hash
