"""A finished run folder read back for ``render``, checked before any frame is drawn.

A run folder may come from anywhere (another machine, an older version, a hand edit), so
``load_saved_run`` checks what the replay relies on and names the first problem in one
``InputError`` line: the four files present and readable; config.json a run config that
``run`` would accept (``RunConfig.from_dict``); result.json's fields of the right types and
agreeing with config.json (strategy, backend, robots, seed); series.csv one row per step and
robot, exactly as many as result.json's ``steps_run`` and ``n_robots`` say
(``simulation.outputs.read_series_csv``), every pose inside the map's rectangle (give or take
a metre); explored.npz two grids of one shape, the owner grid holding robot ids or -1
(``simulation.npz.read_explored``, which also reads the sweep store's explored blobs).
"""

from __future__ import annotations

import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from bullet_search.config import BACKENDS, RunConfig, default_of
from bullet_search.errors import InputError
from bullet_search.render.overlays import Overlays, parse_overlays
from bullet_search.simulation.npz import read_explored
from bullet_search.world.safe_yaml import loads_strict_json, read_regular_file

RUN_FILES = ("config.json", "result.json", "series.csv", "explored.npz")

POSE_SLACK_M = 1.0
"""How far outside the map's rectangle a saved pose may lie (robots stay inside the walls)."""


@dataclass
class SavedRun:
    """What ``render`` needs from a run folder."""

    run_dir: Path
    config: dict[str, Any]
    result: dict[str, Any]
    poses: np.ndarray  # (T+1, N, 3)
    coverage_cells: np.ndarray  # (T+1, N)
    owner: np.ndarray  # (rows, cols) int16
    obstacles: np.ndarray  # (rows, cols) bool
    cell_m: float

    @property
    def steps_total(self) -> int:
        return int(self.poses.shape[0] - 1)

    @property
    def n_robots(self) -> int:
        return int(self.poses.shape[1])

    @property
    def backend(self) -> str:
        return str(self.result.get("backend", self.config.get("backend", "grid")))

    @property
    def r_cells(self) -> float:
        """The grid backend's disk radius, computed exactly as ``GridBackend.reset`` does."""
        r = float(self.config.get("sensing_range_cells", default_of("sensing_range_cells")))
        return (r * self.cell_m) / self.cell_m

    def overlays(self) -> Overlays:
        return parse_overlays(self.result.get("strategy_outputs"), self.result.get("meetings"))


def _whole(value: Any, low: int) -> bool:
    """An int (not a bool) of at least ``low`` (json gives ints for whole numbers)."""
    return isinstance(value, int) and not isinstance(value, bool) and value >= low


def check_result(result: dict[str, Any], config: RunConfig) -> None:
    """result.json's fields that the replay reads: present, typed, and agreeing with config."""
    for key in ("world", "strategy", "backend"):
        if not isinstance(result.get(key), str):
            raise InputError(f"result.json: {key} must be a name, got {result.get(key)!r:.40}")
    if result["backend"] not in BACKENDS:
        raise InputError(f"result.json: unknown backend {result['backend']!r:.40}")
    for key, low in (("n_robots", 1), ("steps_run", 0), ("area_max_cells", 1), ("tau", 1)):
        if not _whole(result.get(key), low):
            raise InputError(
                f"result.json: {key} must be a whole number >= {low}, got {result.get(key)!r:.40}"
            )
    if "free_cells" in result and not _whole(result["free_cells"], 1):
        raise InputError("result.json: free_cells must be a whole number >= 1")
    if result.get("seed") is not None and not _whole(result["seed"], 0):
        raise InputError("result.json: seed must be a whole number >= 0 or null")
    if result["steps_run"] > result["tau"]:
        raise InputError(
            f"result.json: steps_run {result['steps_run']} is beyond tau {result['tau']}"
        )
    robots = result.get("robots")
    if robots is not None and (not isinstance(robots, list) or len(robots) != result["n_robots"]):
        raise InputError(f"result.json: robots must list the {result['n_robots']} robots")
    meetings = result.get("meetings", [])
    if not isinstance(meetings, list):
        raise InputError("result.json: meetings must be a list")
    most = (result["steps_run"] + 1) * max(1, result["n_robots"] // 2)
    if len(meetings) > most:  # each robot is in at most one meeting a step
        raise InputError(
            f"result.json: {len(meetings)} meetings in {result['steps_run']} steps of "
            f"{result['n_robots']} robots (at most {most})"
        )
    if not isinstance(result.get("strategy_outputs") or {}, dict):
        raise InputError("result.json: strategy_outputs must be a mapping")
    pairs = (
        ("strategy", config.strategy, result["strategy"]),
        ("backend", config.backend, result["backend"]),
        ("robots", config.robots, result["n_robots"]),
        ("seed", config.seed, config.seed if result.get("seed") is None else result["seed"]),
    )
    for name, in_config, in_result in pairs:
        if in_config != in_result:
            raise InputError(
                f"config.json and result.json disagree on {name} ({in_config!r:.40} against "
                f"{in_result!r:.40})"
            )


def check_series(series: dict[str, np.ndarray], result: dict[str, Any], extent_m: tuple) -> None:
    """series.csv's steps and robots as result.json counts them; poses inside the map."""
    poses = series["poses"]
    steps, n = poses.shape[0] - 1, poses.shape[1]
    if (steps, n) != (result["steps_run"], result["n_robots"]):
        raise InputError(
            f"series.csv: steps 0..{steps} of {n} robots, result.json says 0..{result['steps_run']}"
            f" of {result['n_robots']}"
        )
    width_m, height_m = extent_m
    x, y = poses[:, :, 0], poses[:, :, 1]
    s = POSE_SLACK_M
    if x.min() < -s or y.min() < -s or x.max() > width_m + s or y.max() > height_m + s:
        raise InputError(
            f"series.csv: poses outside the {width_m:g} x {height_m:g} m map of explored.npz"
        )


MAX_JSON_BYTES = 256 * 2**20
"""Largest config.json or result.json read back (a 64-robot run's result.json is < 5 MB)."""
MAX_EXTENT_M = 1e12
"""A saved map wider than this is not a run's (a world file is at most 50 million cells)."""


def _read_json(path: Path) -> Any:
    """A run folder's JSON, strictly (``world.safe_yaml.loads_strict_json``): no NaN, no
    duplicate keys, bounded numbers and nesting, a regular file of bounded size."""
    text = read_regular_file(path, path.name, MAX_JSON_BYTES).decode("utf-8")
    return loads_strict_json(text, path.name)


def load_saved_run(run_dir: Path) -> SavedRun:
    """Read and check a finished run folder; InputError naming what is missing or wrong."""
    from bullet_search.simulation.outputs import read_series_csv

    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise InputError(f"run folder {run_dir}: not a directory")
    missing = [name for name in RUN_FILES if not (run_dir / name).is_file()]
    if missing:
        hint = " (unfinished run?)" if "result.json" in missing else ""
        raise InputError(f"run folder {run_dir}: missing {', '.join(missing)}{hint}")
    try:
        try:
            config = _read_json(run_dir / "config.json")
            result = _read_json(run_dir / "result.json")
            series = read_series_csv(run_dir / "series.csv")
            owner, obstacles, cell_m = read_explored(run_dir / "explored.npz")
        except InputError:
            raise
        except (OSError, ValueError, KeyError, TypeError, EOFError, zipfile.BadZipFile) as exc:
            raise InputError(f"cannot read it ({exc})") from None
        if not isinstance(config, dict) or not isinstance(result, dict):
            raise InputError("config.json and result.json must hold mappings")
        try:
            run_config = RunConfig.from_dict(config)
        except InputError as exc:
            raise InputError(f"config.json: {exc}") from None
        absent = [k for k in ("world", "strategy", "backend", "robots", "seed") if k not in config]
        if absent:
            raise InputError(f"config.json: missing {', '.join(absent)}")
        check_result(result, run_config)
        if int(owner.max()) >= result["n_robots"]:
            raise InputError(f"explored.npz: owners beyond robot ids 0..{result['n_robots'] - 1}")
        rows, cols = owner.shape
        if not max(rows, cols) * cell_m <= MAX_EXTENT_M:
            raise InputError(
                f"explored.npz: cell_m {cell_m:g} makes a map beyond {MAX_EXTENT_M:g} m"
            )
        check_series(series, result, (cols * cell_m, rows * cell_m))
    except InputError as exc:
        raise InputError(f"run folder {run_dir}: {exc}") from None
    return SavedRun(
        run_dir,
        config,
        result,
        series["poses"],
        series["coverage_cells"],
        owner,
        obstacles,
        cell_m,
    )
