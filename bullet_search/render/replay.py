"""Re-rendering the map-panel video of a finished run from its run folder, without simulating.

A run folder holds the final owner grid (``explored.npz``: ``coverage_owner``, ``obstacles``,
``cell_m``), every robot's pose at every step and its coverage count (``series.csv``), the
meetings and strategy overlays (``result.json``) and the config (``config.json``). What it does
not hold is *when* each cell was explored; that is re-derived here:

- The gridworld's sensing (a disk of radius r cells around the robot's cell, docs/metrics.md) is
  replayed along the saved poses with the first-sensed rule (earliest step first, lowest robot id
  within a step), giving each free cell the step at which it was first sensed. For a grid run
  this reproduces the run's own bookkeeping: the replayed owner grid equals the saved
  ``coverage_owner`` (up to the 0.1 mm rounding of the saved poses).
- A bullet run sensed with a lidar, whose footprint is occluded by obstacles and rasterised with
  edge cells; the disk (radius r + 1 cell, covering the rasteriser's edge cells) then gives the
  *time* at which each cell came within range, and the saved ``coverage_owner`` decides *whether*
  and *by whom* it was explored. Cells the disk never reached (none, in practice) appear in the
  last frame.

Either way a frame at step t shows the saved owner of every cell re-derived as sensed by t, so
the last frame shows exactly the run's final explored map. Per-robot coverage numbers come from
``series.csv`` unchanged; overlays and meetings from ``result.json`` appear at the step they
carry (a replay knows only the final regions/sectors, not ones that were later replaced).
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from bullet_search.backends.grid import disk_mask
from bullet_search.errors import InputError
from bullet_search.render.info import InfoColumn
from bullet_search.render.panel import FrameLayout, FrameState, MapPanel, compose
from bullet_search.render.recorder import run_title
from bullet_search.render.saved_run import SavedRun, load_saved_run
from bullet_search.render.video import (
    VideoFile,
    VideoOptions,
    check_encoder,
    check_video_path,
    frame_steps,
)


def first_sensed(
    poses: np.ndarray, free: np.ndarray, cell_m: float, r_cells: float
) -> tuple[np.ndarray, np.ndarray]:
    """Replay disk sensing along ``poses`` (T+1, N, 3) on the ``free`` cells.

    Returns ``(first_step, first_by)``: the step at which each free cell first fell inside a
    robot's disk (-1 never) and that robot's id (lowest id within a step; -1 never), the
    gridworld's first-sensed rule (``metrics.coverage.CoverageTracker``).
    """
    disk = disk_mask(r_cells)
    rad = disk.shape[0] // 2
    rows, cols = free.shape
    first_step = np.full(free.shape, -1, np.int32)
    first_by = np.full(free.shape, -1, np.int16)
    for t in range(poses.shape[0]):
        for i in range(poses.shape[1]):
            rc = int(np.floor(poses[t, i, 1] / cell_m))
            cc = int(np.floor(poses[t, i, 0] / cell_m))
            r0, r1 = max(rc - rad, 0), min(rc + rad + 1, rows)
            c0, c1 = max(cc - rad, 0), min(cc + rad + 1, cols)
            if r0 >= r1 or c0 >= c1:
                continue
            win = disk[r0 - (rc - rad) : r1 - (rc - rad), c0 - (cc - rad) : c1 - (cc - rad)]
            steps = first_step[r0:r1, c0:c1]
            new = win & free[r0:r1, c0:c1] & (steps < 0)
            steps[new] = t
            first_by[r0:r1, c0:c1][new] = i
    return first_step, first_by


def explored_steps(run: SavedRun) -> np.ndarray:
    """Step at which each cell of the saved owner grid appears in the replay (-1 never)."""
    from bullet_search.backends import sensing_slack_cells

    slack = sensing_slack_cells(run.backend)
    steps, _ = first_sensed(run.poses, ~run.obstacles, run.cell_m, run.r_cells + slack)
    owned = run.owner >= 0
    steps = np.where(owned, steps, -1)
    steps[owned & (steps < 0)] = run.steps_total
    return steps


def replay_states(run: SavedRun, stride: int) -> Iterator[FrameState]:
    """One FrameState per frame step of the saved run."""
    appear = explored_steps(run)
    overlays = run.overlays()
    area_max = max(int(run.result.get("area_max_cells", 1)), 1)
    free_cells = max(int(run.result.get("free_cells", int(np.count_nonzero(~run.obstacles)))), 1)
    dt_s = float(run.config.get("dt_s", 0.1))
    title = (
        run_title(
            str(run.result.get("strategy", "?")),
            str(run.result.get("world", "?")),
            run.backend,
            run.n_robots,
            run.result.get("seed"),
        )
        + " (replay)"
    )
    cov_pct = 100.0 * run.coverage_cells / area_max
    for t in frame_steps(run.steps_total, stride):
        shown = (appear >= 0) & (appear <= t)
        owner = np.where(shown, run.owner, -1).astype(np.int16)
        yield FrameState(
            step=t,
            steps_total=run.steps_total,
            dt_s=dt_s,
            owner=owner,
            trails_m=run.poses[: t + 1, :, :2],
            poses=run.poses[t],
            coverage_pct=cov_pct[t],
            union_pct_of_free=100.0 * int(np.count_nonzero(shown)) / free_cells,
            overlays=overlays.until(t),
            title=title,
            coverage_history_pct=cov_pct[: t + 1],
        )


def render_saved_run(run_dir: Path, out: Path, options: VideoOptions) -> tuple[Path, int, int]:
    """Write the map-panel video of a finished run folder; returns (path, frames, stride)."""
    options.validate()
    run = load_saved_run(run_dir)
    return write_replay(run, out, options)


def saved_run_from_result(result: Any, obstacles: np.ndarray, cell_m: float) -> SavedRun:
    """A ``SavedRun`` from a ``simulation.result.Result`` (e.g. one loaded from a sweep store)."""
    if result.coverage_owner is None:
        raise InputError(f"run of {result.strategy} on {result.world}: no explored map stored")
    data = result.to_dict()
    data.setdefault("seed", result.config.get("seed"))
    return SavedRun(
        Path("."),
        dict(result.config),
        data,
        np.asarray(result.series.poses, float),
        np.asarray(result.series.coverage_cells),
        np.asarray(result.coverage_owner).astype(np.int16),
        np.asarray(obstacles).astype(bool),
        float(cell_m),
    )


def write_replay(run: SavedRun, out: Path, options: VideoOptions) -> tuple[Path, int, int]:
    """Write the map-panel video of ``run`` to ``out``; returns (path, frames, stride)."""
    options.validate()
    out = check_video_path(Path(out))
    options = options.for_path(out)
    check_encoder(out.suffix.lower(), options.fps)
    rows, cols = run.obstacles.shape
    layout = FrameLayout(cols * run.cell_m, rows * run.cell_m, options.panel_px, with_camera=False)
    panel = MapPanel(
        run.obstacles,
        run.cell_m,
        options.panel_px,
        run.n_robots,
        float(run.config.get("robot_radius_m", 0.15)),
    )
    info = InfoColumn(options.panel_px, run.n_robots, layout.info_width_px)
    stride = options.stride_for(run.steps_total)
    with VideoFile(out, options.fps, layout.size) as video:
        for state in replay_states(run, stride):
            video.write(compose([panel.draw(state), info.draw(state)]))
        video.finish()
    return out, video.frames, stride
