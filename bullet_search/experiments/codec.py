"""How a run is named and packed for the result store: config hash, series and map blobs.

A run is keyed by ``config_hash``: the sha256 of the canonical JSON of its resolved
``RunConfig`` (every field, defaults filled in, keys sorted, no whitespace, float fields as
floats so ``k=1`` and ``k=1.0`` are one run). The config holds the world file's content hash
(``world_sha256``, set by ``world.resolve.resolve_config`` when the plan is expanded), so an
edited world is a new key. The code version is *not* part of the key: it is
stored beside the run, so a store resumes across code edits (start a new database to re-run).

The series blob is ``numpy.savez_compressed`` of ``coverage_cells``, ``sensed_cells``
(int32, shape (T+1, N)), ``union_cells`` (int32, (T+1,)), ``interrupted`` (bool, (T+1, N)) and
``poses`` (float32, (T+1, N, 3): x_m, y_m, yaw_rad). The explored blob has the same layout as a
run folder's ``explored.npz``: ``coverage_owner`` (int16, first robot to sense each cell, -1
none), ``obstacles`` (bool) and ``cell_m``.
"""

from __future__ import annotations

import dataclasses
import hashlib
import io
import json
from typing import Any

import numpy as np

from bullet_search.config import RunConfig
from bullet_search.errors import InputError
from bullet_search.simulation.npz import load_npz, read_explored
from bullet_search.simulation.result import Series
from bullet_search.strategies.registry import default_registry

FLOAT_FIELDS = frozenset(f.name for f in dataclasses.fields(RunConfig) if "float" in str(f.type))


def canonical_config(config: RunConfig | dict[str, Any]) -> dict[str, Any]:
    """The resolved config as a plain dict with float fields normalised to float."""
    data = (
        config.to_dict()
        if isinstance(config, RunConfig)
        else RunConfig.from_dict(dict(config)).to_dict()
    )
    for name in FLOAT_FIELDS:
        value = data.get(name)
        if isinstance(value, int) and not isinstance(value, bool):
            data[name] = float(value)
    return data


def canonical_json(data: Any) -> str:
    """Deterministic JSON: sorted keys, no whitespace, ASCII only."""
    return json.dumps(
        data, sort_keys=True, separators=(",", ":"), ensure_ascii=True, allow_nan=False
    )


def config_hash(config: RunConfig | dict[str, Any]) -> str:
    """sha256 (hex) of the canonical JSON of the resolved config: the run's key in the store.

    A strategy the project does not ship under that name (a plug-in, one registered with
    ``replace=True``) adds its implementation's identity (``module:Class``, a plug-in file's
    sha256), so a look-alike never serves or overwrites the built-in's stored runs.
    """
    data = canonical_config(config)
    try:
        implementation = default_registry().implementation_id(str(data.get("strategy")))
    except InputError:  # a strategy this process cannot find: the key is the config's
        implementation = None
    if implementation is not None:
        data = {**data, "strategy_implementation": implementation}
    return hashlib.sha256(canonical_json(data).encode("ascii")).hexdigest()


def _npz(**arrays: Any) -> bytes:
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    return buf.getvalue()


def encode_series(series: Series) -> bytes:
    """Pack a run's per-step series (coverage, sensed, union, interrupted, poses)."""
    return _npz(
        coverage_cells=np.asarray(series.coverage_cells, dtype=np.int32),
        sensed_cells=np.asarray(series.sensed_cells, dtype=np.int32),
        union_cells=np.asarray(series.union_cells, dtype=np.int32),
        interrupted=np.asarray(series.interrupted, dtype=bool),
        poses=np.asarray(series.poses, dtype=np.float32),
    )


def decode_series(blob: bytes) -> Series:
    """Unpack ``encode_series`` (integers back to int64, poses to float64); ValueError or
    KeyError when the blob is not one (arrays missing, of other shapes, non-finite poses)."""
    d = load_npz(blob)
    poses = d["poses"]
    if poses.ndim != 3 or poses.shape[2] != 3 or poses.shape[0] < 1 or poses.shape[1] < 1:
        raise ValueError(f"series: poses of shape {poses.shape}, expected (T+1, N, 3)")
    if not np.all(np.isfinite(poses)):
        raise ValueError("series: poses that are not finite numbers")
    for name in ("coverage_cells", "sensed_cells", "interrupted"):
        if d[name].shape != poses.shape[:2] or d[name].dtype.kind not in "iub":
            raise ValueError(f"series: {name} is not (T+1, N) whole numbers like the poses")
    if d["union_cells"].shape != poses.shape[:1] or d["union_cells"].dtype.kind not in "iu":
        raise ValueError("series: union_cells is not (T+1,) whole numbers")
    return Series(
        coverage_cells=d["coverage_cells"].astype(np.int64),
        sensed_cells=d["sensed_cells"].astype(np.int64),
        poses=d["poses"].astype(np.float64),
        interrupted=d["interrupted"].astype(bool),
        union_cells=d["union_cells"].astype(np.int64),
    )


def encode_explored(coverage_owner: np.ndarray, obstacles: np.ndarray, cell_m: float) -> bytes:
    """Pack who explored each cell and the world's obstacles (for the trajectory plot)."""
    return _npz(
        coverage_owner=np.asarray(coverage_owner, dtype=np.int16),
        obstacles=np.asarray(obstacles, dtype=bool),
        cell_m=np.float64(cell_m),
    )


def decode_explored(blob: bytes) -> tuple[np.ndarray, np.ndarray, float]:
    """``(coverage_owner, obstacles, cell_m)`` from ``encode_explored``: the run folder's
    explored.npz layout, read and checked by ``simulation.npz.read_explored``."""
    return read_explored(blob)
