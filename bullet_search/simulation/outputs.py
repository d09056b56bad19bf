"""Writing a run folder's data: config.json, result.json, series.csv, explored.npz.

The plots are not the simulation's job: ``render.runfolder.write_run_folder`` adds them.

The folder is written as a temporary sibling (``.NAME.tmp-<pid>-*``) and renamed to its name
only when complete, so an existing run folder is replaced only by a finished run and an
interrupted or failed write (full disk, Ctrl-C) leaves the old one intact. Inside it
``result.json`` is written after the data, then the marker ``.bullet-search`` listing every
file with its sha256: only such a folder, unchanged, is ever replaced (``bullet_search.ownership``).
"""

from __future__ import annotations

import csv
import hashlib
import json
import os
import tempfile
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from datetime import datetime
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from bullet_search.errors import InputError
from bullet_search.ownership import check_owned_folder, publish_owned_folder, temp_name
from bullet_search.simulation.result import Result
from bullet_search.world.loader import is_world_path


def default_run_dir(config_dict: dict[str, Any], root: Path = Path("runs")) -> Path:
    """A new folder under ``runs/`` named after the run and the time."""
    stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
    world = Path(str(config_dict["world"])).stem
    base = root / (
        f"{stamp}-{world}-{config_dict['strategy']}-{config_dict['backend']}"
        f"-n{config_dict['robots']}-s{config_dict['seed']}"
    )
    out, k = base, 1
    while out.exists():
        k += 1
        out = base.with_name(f"{base.name}-{k}")
    return out


RUN_FILES = frozenset(
    {
        "config.json",
        "result.json",
        "series.csv",
        "explored.npz",
        "coverage.png",
        "progress.png",
        "trajectories.png",
        "replay.mp4",
        "replay.webm",
        "replay.gif",
        "env.json",
    }
)
"""The files a run folder of ours may hold besides its marker (``ownership.MARKER``)."""

RUN_KIND = "run"
"""The marker's kind of a run folder."""


def check_out_dir(out: Path, inputs: Iterable[Path | str | None] = ()) -> Path:
    """Check, without writing anything, that a run can later take the name ``out``.

    ``out`` may be missing (its parents are made when the run is written), an empty folder or
    a run folder bullet-search wrote and nobody changed since (``ownership``); ``inputs`` (the
    world file, the config file, a video path) must not lie inside it. Anything else is an
    InputError, before any simulation.
    """
    if not str(out).strip():
        raise InputError("--out is empty: give a folder for the run")
    out = Path(out)
    check_owned_folder(out, RUN_KIND, inputs)
    if len(os.fsencode(out.name)) > 255:
        raise InputError(f"--out {out}: the folder name is longer than 255 bytes")
    try:
        probe = out.absolute().parent
        while not probe.exists():
            if probe.is_symlink():
                raise InputError(f"--out {out}: {probe} is a dangling symbolic link")
            if probe == probe.parent:
                break
            probe = probe.parent
        if not probe.is_dir():
            raise InputError(f"--out {out}: {probe} is not a folder")
        if not os.access(probe, os.W_OK | os.X_OK):
            raise InputError(f"--out {out}: cannot write in {probe} (permission denied)")
        os.rmdir(tempfile.mkdtemp(prefix=".probe-", dir=probe))  # really writable?
    except OSError as exc:
        raise InputError(f"--out {out}: cannot use it ({exc.strerror or exc})") from None
    return out


def publish_folder(
    out: Path,
    fill: Callable[[Path], None],
    inputs: Iterable[Path | str | None] = (),
    marker: dict[str, Any] | None = None,
) -> Path:
    """Write a run folder atomically (``ownership.publish_owned_folder``): ``fill(tmp)`` a
    temporary sibling, mark it, give it the name; an old run folder of ours is removed by name.
    """
    out = check_out_dir(Path(out), inputs)
    try:
        return publish_owned_folder(out, RUN_KIND, fill, RUN_FILES, inputs, marker)
    except OSError as exc:
        if exc.errno is not None:
            raise OSError(exc.errno, exc.strerror, str(out)) from exc  # name the run folder
        raise


def write_json_atomic(path: Path, data: Any) -> None:
    """JSON (strict: no NaN/inf) via a temporary file and a rename; no temp file left behind."""
    text = json.dumps(data, indent=2, sort_keys=False, allow_nan=False) + "\n"
    tmp = path.with_name(temp_name(path.name, "tmp"))
    try:
        tmp.write_text(text)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


SERIES_COLUMNS = (
    "step",
    "robot",
    "coverage_cells",
    "sensed_cells",
    "x_m",
    "y_m",
    "yaw_rad",
    "interrupted",
)
"""series.csv's header, in the order ``write_series_csv`` writes it."""


def write_series_csv(result: Result, path: Path) -> None:
    """One row per step and robot: cumulative coverage and sensed cells, pose, interrupted."""
    s = result.series
    T1, N = s.coverage_cells.shape
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(SERIES_COLUMNS)
        for t in range(T1):
            for i in range(N):
                x, y, yaw = s.poses[t, i]
                w.writerow(
                    [
                        t,
                        i,
                        int(s.coverage_cells[t, i]),
                        int(s.sensed_cells[t, i]),
                        f"{x:.4f}",
                        f"{y:.4f}",
                        f"{yaw:.4f}",
                        int(s.interrupted[t, i]),
                    ]
                )


def read_series_csv(path: Path) -> dict[str, np.ndarray]:
    """Read series.csv back as arrays shaped (T+1, N[, 3]).

    Strict, because the file may come from anywhere: the header must be ``SERIES_COLUMNS``,
    every value a finite number, step and robot whole numbers, and the rows exactly one per
    step 0..T and robot 0..N-1 (any order) -- a truncated, padded or edited file is refused
    with ``InputError`` (``ValueError`` from the parser for rows it cannot read), before any
    array of the claimed size is made.
    """
    with path.open() as fh:
        header = fh.readline().strip().split(",")
    if tuple(header) != SERIES_COLUMNS:
        raise InputError(f"series.csv: header must be {','.join(SERIES_COLUMNS)}")
    data = np.atleast_2d(np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2))
    if data.size == 0:
        raise InputError("series.csv: no rows")
    if data.shape[1] != len(SERIES_COLUMNS):
        raise InputError(f"series.csv: rows must have {len(SERIES_COLUMNS)} values")
    if not np.all(np.isfinite(data)):
        raise InputError("series.csv: holds values that are not finite numbers")
    col = {name: data[:, k] for k, name in enumerate(SERIES_COLUMNS)}
    for name in ("step", "robot", "coverage_cells", "sensed_cells", "interrupted"):
        v = col[name]
        if np.any(v < 0) or np.any(v != np.floor(v)) or np.any(v > 2**53):
            raise InputError(f"series.csv: {name} must hold whole numbers >= 0")
    if np.any(col["interrupted"] > 1):
        raise InputError("series.csv: interrupted must be 0 or 1")
    steps = col["step"].astype(np.int64)
    robots = col["robot"].astype(np.int64)
    T1, N = int(steps.max()) + 1, int(robots.max()) + 1
    if len(data) != T1 * N or len(np.unique(steps * N + robots)) != len(data):
        raise InputError(
            f"series.csv: {len(data)} rows, expected one per step 0..{T1 - 1} and robot "
            f"0..{N - 1} ({T1 * N}): truncated or edited?"
        )

    def grid(name: str) -> np.ndarray:
        out = np.zeros((T1, N))
        out[steps, robots] = col[name]
        return out

    poses = np.stack([grid("x_m"), grid("y_m"), grid("yaw_rad")], axis=2)
    return {
        "coverage_cells": grid("coverage_cells").astype(np.int64),
        "sensed_cells": grid("sensed_cells").astype(np.int64),
        "poses": poses,
        "interrupted": grid("interrupted").astype(bool),
    }


Writer = Callable[[Path], None]
"""Writes its file of a run folder into the (temporary) folder it is given."""


@dataclass(frozen=True)
class RunData:
    """A result's data files, each written by the method of its name (a ``Writer``)."""

    result: Result
    obstacles: np.ndarray
    cell_m: float

    def config_json(self, folder: Path) -> None:
        write_json_atomic(folder / "config.json", self.result.config)

    def series_csv(self, folder: Path) -> None:
        write_series_csv(self.result, folder / "series.csv")

    def explored_npz(self, folder: Path) -> None:
        """Who first covered each cell, and the obstacles (none for a result without it)."""
        if self.result.coverage_owner is not None:
            np.savez_compressed(
                folder / "explored.npz",
                coverage_owner=self.result.coverage_owner,
                obstacles=self.obstacles,
                cell_m=np.float64(self.cell_m),
            )

    def result_json(self, folder: Path) -> None:
        write_json_atomic(folder / "result.json", self.result.to_dict())


def write_each(writers: Iterable[Writer], folder: Path) -> None:
    """Run ``writers`` in order on ``folder``."""
    for write in writers:
        write(folder)


def write_run_data(
    result: Result,
    out: Path,
    obstacles: np.ndarray,
    cell_m: float,
    *writers: Writer,
    inputs: Iterable[Path | str | None] = (),
) -> Path:
    """Write the run folder atomically (see :func:`publish_folder`): config.json, series.csv,
    explored.npz, then ``writers`` (the plots, env.json), result.json last, then the marker
    naming them with the config's sha256. ``inputs`` (the run's world file, ...) may not lie
    in ``out``."""
    data = RunData(result, obstacles, cell_m)
    files = (data.config_json, data.series_csv, data.explored_npz, *writers, data.result_json)
    world = result.config.get("world") if isinstance(result.config, dict) else None
    if not (isinstance(world, str) and is_world_path(world)):
        world = None  # a shipped world's name is not a path
    canonical = json.dumps(result.config, sort_keys=True, separators=(",", ":"), default=str)
    marker = {"config_sha256": hashlib.sha256(canonical.encode("utf-8")).hexdigest()}
    return publish_folder(out, partial(write_each, files), [world, *inputs], marker)
