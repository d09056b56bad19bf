"""A whole run folder: the simulation's data files plus the PNG plots.

``write_run_folder`` writes config.json, series.csv, explored.npz (``simulation.outputs``),
then coverage.png, progress.png and trajectories.png, and result.json last (atomically): a
folder without result.json is an unfinished run.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from bullet_search.render.plotworker import PlotWorker
from bullet_search.simulation.outputs import (
    check_out_dir,
    default_run_dir,
    read_series_csv,
    write_json_atomic,
    write_run_data,
    write_series_csv,
)
from bullet_search.simulation.result import Result
from bullet_search.world.model import World


def write_run_plots(result: Result, out: Path, obstacles: np.ndarray, cell_m: float) -> None:
    """coverage.png, progress.png and trajectories.png of one run."""
    from bullet_search.render.plots import plot_coverage, plot_progress, plot_trajectories

    plot_coverage(result, out / "coverage.png")
    plot_progress(result, out / "progress.png")
    plot_trajectories(result, obstacles, cell_m, out / "trajectories.png")


def write_run_folder(
    result: Result,
    out: Path,
    obstacles: np.ndarray,
    cell_m: float,
    plots: bool = True,
    extra_json: dict[str, Any] | None = None,
    plot_worker: PlotWorker | None = None,
    inputs: Iterable[Path | str | None] = (),
) -> None:
    """Write everything (the plots unless ``plots`` is False, and ``extra_json``'s files, e.g.
    ``{"env.json": {...}}``); result.json last. The folder takes the name ``out`` only when
    complete (``simulation.outputs.publish_folder``). ``plot_worker`` (``render.plotworker``,
    started before the run) draws the PNGs when given; if it fails they are drawn here."""

    def _before_result(folder: Path) -> None:
        for name, data in (extra_json or {}).items():
            write_json_atomic(folder / name, data)
        if not plots:
            if plot_worker is not None:
                plot_worker.close()
            return
        if plot_worker is not None and plot_worker.collect(result, folder, obstacles, cell_m):
            return
        # matplotlib is a costly import: only when plotting
        write_run_plots(result, folder, obstacles, cell_m)

    write_run_data(result, out, obstacles, cell_m, before_result=_before_result, inputs=inputs)


def save_run(
    result: Result, out: str | Path, world: World | None = None, plots: bool = True
) -> Path:
    """Write ``result``'s run folder at ``out`` (created) and return its path.

    ``world`` is the run's world (default: ``result.config["world"]``, loaded again); it gives
    the obstacle raster of ``explored.npz`` and the trajectory plot.
    """
    from bullet_search.world import load_world, rasterize_obstacles

    world = world if world is not None else load_world(result.config["world"])
    folder = check_out_dir(Path(out))
    write_run_folder(result, folder, rasterize_obstacles(world), world.cell_m, plots=plots)
    return folder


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
