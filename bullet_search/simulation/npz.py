"""Reading back the npz arrays this code writes: an explored map and the store's blobs.

A run folder's ``explored.npz`` and the sweep store's explored blob have one layout:
``coverage_owner`` (int16, the first robot to sense each cell, -1 none), ``obstacles`` (bool)
and ``cell_m``. Both are read by ``read_explored``, which checks what a damaged or foreign
file could break (grids of one shape, whole numbers, owners -1 or a robot id, a positive cell
size); ``load_npz`` refuses pickled objects and arrays that would unpack to more than
``MAX_ARRAY_BYTES``. Problems are ``ValueError`` (or ``KeyError`` for a missing array); the
callers name the file or the run.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

MAX_ARRAY_BYTES = 500_000_000
"""Largest array an npz may unpack to (a 64-robot, 10^5-step series' poses are ~ 77 MB)."""


def load_npz(source: bytes | Path) -> dict[str, np.ndarray]:
    """The arrays of an npz file or blob; ValueError for anything else or anything too big."""
    if not isinstance(source, bytes | Path):
        raise ValueError(f"not a blob but {type(source).__name__}")
    with np.load(
        io.BytesIO(source) if isinstance(source, bytes) else source, allow_pickle=False
    ) as data:
        if not hasattr(data, "files"):
            raise ValueError("not an npz archive")
        if any(i.file_size > MAX_ARRAY_BYTES for i in data.zip.infolist()):
            raise ValueError(f"an array unpacks to more than {MAX_ARRAY_BYTES:,} bytes")
        return {name: data[name] for name in data.files}


def read_explored(source: bytes | Path) -> tuple[np.ndarray, np.ndarray, float]:
    """``(coverage_owner int16, obstacles bool, cell_m)`` of an explored map (module docstring)."""
    d = load_npz(source)
    owner, obstacles, cell_m = d["coverage_owner"], d["obstacles"], float(d["cell_m"])
    if owner.ndim != 2 or owner.shape != obstacles.shape or owner.size == 0:
        raise ValueError("grids differ in shape")
    if owner.dtype.kind not in "iu" or obstacles.dtype.kind not in "iub":
        raise ValueError("grids must hold whole numbers")
    if int(owner.min()) < -1 or int(owner.max()) > np.iinfo(np.int16).max:
        raise ValueError("coverage_owner must hold -1 or robot ids")
    if int(obstacles.min()) < 0 or int(obstacles.max()) > 1:
        raise ValueError("obstacles must hold 0 or 1")
    if not (np.isfinite(cell_m) and cell_m > 0):
        raise ValueError(f"cell_m must be a positive number, got {cell_m!r}")
    return owner.astype(np.int16), obstacles.astype(bool), cell_m
