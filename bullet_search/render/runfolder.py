"""A whole run folder: the simulation's data files plus the PNG plots.

``write_run_folder`` writes config.json, series.csv, explored.npz (``simulation.outputs``),
then any extra JSON files and coverage.png, progress.png and trajectories.png
(``render.plotworker``), and result.json last (atomically): a folder without result.json is an
unfinished run.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from bullet_search.render.plotworker import PlotWorker, RunPlots, write_run_plots
from bullet_search.simulation.outputs import (
    Writer,
    check_out_dir,
    default_run_dir,
    read_series_csv,
    write_json_atomic,
    write_run_data,
    write_series_csv,
)
from bullet_search.simulation.result import Result
from bullet_search.world.model import World


@dataclass(frozen=True)
class JsonFile:
    """One more JSON file of a run folder (e.g. the env's ``env.json``), as a ``Writer``."""

    name: str
    data: Any

    def __call__(self, folder: Path) -> None:
        write_json_atomic(folder / self.name, self.data)


def write_run_folder(
    result: Result,
    out: Path,
    obstacles: np.ndarray,
    cell_m: float,
    plots: bool = True,
    extra_json: dict[str, Any] | None = None,
    plot_worker: PlotWorker | None = None,
    inputs: Iterable[Path | str | None] = (),
) -> Path:
    """Write everything (the plots unless ``plots`` is False, and ``extra_json``'s files, e.g.
    ``{"env.json": {...}}``); result.json last. The folder takes the name ``out`` only when
    complete (``simulation.outputs.publish_folder``); → its path. ``plot_worker``
    (``render.plotworker``, started before the run) draws the PNGs when given; if it fails
    they are drawn here."""
    writers: list[Writer] = [JsonFile(name, data) for name, data in (extra_json or {}).items()]
    if plots:
        writers.append(RunPlots(result, obstacles, cell_m, plot_worker))
    elif plot_worker is not None:
        plot_worker.close()
    return write_run_data(result, out, obstacles, cell_m, *writers, inputs=inputs)


def save_run(
    result: Result, out: str | Path, world: World | None = None, plots: bool = True
) -> Path:
    """Write ``result``'s run folder at ``out`` (created) and return its path.

    ``world`` is the run's world (default: ``result.config["world"]``, loaded again); it gives
    the obstacle raster of ``explored.npz`` and the trajectory plot.
    """
    from bullet_search.world import load_world, rasterize_obstacles

    world = world if world is not None else load_world(result.config["world"])
    return write_run_folder(result, Path(out), rasterize_obstacles(world), world.cell_m, plots)


__all__ = [
    "default_run_dir",
    "check_out_dir",
    "read_series_csv",
    "save_run",
    "write_json_atomic",
    "write_run_folder",
    "write_run_plots",
    "write_series_csv",
]
