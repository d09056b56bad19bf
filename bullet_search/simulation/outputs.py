"""Writing a run folder's data: config.json, result.json, series.csv, explored.npz.

The plots are not the simulation's job: ``render.runfolder.write_run_folder`` adds them.

``result.json`` is written last and atomically (temporary file, then rename): a folder without
it is an unfinished run, never a half-written result that looks complete.
"""

from __future__ import annotations

import csv
import json
import os
import tempfile
from collections.abc import Callable
from datetime import datetime
from pathlib import Path
from typing import Any

import numpy as np

from bullet_search.errors import InputError
from bullet_search.simulation.result import Result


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


def prepare_out_dir(out: Path) -> Path:
    """Create ``out`` (or accept an empty/existing run folder) and check it is writable."""
    try:
        out.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=out, prefix=".probe-"):
            pass
    except OSError as exc:
        raise InputError(f"--out {out}: cannot write there ({exc.strerror or exc})") from None
    if not out.is_dir():
        raise InputError(f"--out {out}: not a directory")
    stale = out / "result.json"
    if stale.exists():
        stale.unlink()
    return out


def write_json_atomic(path: Path, data: Any) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(json.dumps(data, indent=2, sort_keys=False) + "\n")
    os.replace(tmp, path)


def write_series_csv(result: Result, path: Path) -> None:
    """One row per step and robot: cumulative coverage and sensed cells, pose, interrupted."""
    s = result.series
    T1, N = s.coverage_cells.shape
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(
            [
                "step",
                "robot",
                "coverage_cells",
                "sensed_cells",
                "x_m",
                "y_m",
                "yaw_rad",
                "interrupted",
            ]
        )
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
    """Read series.csv back as arrays shaped (T+1, N[, 3])."""
    data = np.genfromtxt(path, delimiter=",", names=True)
    steps = data["step"].astype(int)
    robots = data["robot"].astype(int)
    T1, N = steps.max() + 1, robots.max() + 1

    def grid(col: str) -> np.ndarray:
        out = np.zeros((T1, N))
        out[steps, robots] = data[col]
        return out

    poses = np.stack([grid("x_m"), grid("y_m"), grid("yaw_rad")], axis=2)
    return {
        "coverage_cells": grid("coverage_cells").astype(np.int64),
        "sensed_cells": grid("sensed_cells").astype(np.int64),
        "poses": poses,
        "interrupted": grid("interrupted").astype(bool),
    }


def write_run_data(
    result: Result,
    out: Path,
    obstacles: np.ndarray,
    cell_m: float,
    before_result: Callable[[Path], None] | None = None,
) -> None:
    """Write the run's data files; ``before_result(out)`` (e.g. the plots) runs just before
    result.json, which is written last."""
    write_json_atomic(out / "config.json", result.config)
    write_series_csv(result, out / "series.csv")
    if result.coverage_owner is not None:
        np.savez_compressed(
            out / "explored.npz",
            coverage_owner=result.coverage_owner,
            obstacles=obstacles,
            cell_m=np.float64(cell_m),
        )
    if before_result is not None:
        before_result(out)
    write_json_atomic(out / "result.json", result.to_dict())
