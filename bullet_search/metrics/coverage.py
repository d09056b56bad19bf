"""Ground-truth coverage kept by the simulator, not by the robots (docs/metrics.md).

A cell is *sensed* by a robot when it lies in one of its footprints (sensed free or occupied).
Two readings of what a robot contributed: ``coverage_i`` counts the truly free cells robot i
sensed first of the team, ``explored_i`` every world cell, free or occupied, robot i sensed
first (the area that A(τ) bounds). ``sensed_i`` is the number of distinct truly free cells
robot i sensed itself. When several robots sense a new cell in the same step, the lowest id is
credited (deterministic).

Each robot's own sensed set is one byte per cell, or one bit in large runs (``SensedBits``): 64
robots on a 1920 x 2400 grid take 37 MB instead of the 295 MB of an (N, rows, cols) bool array.
"""

from __future__ import annotations

import math

import numpy as np

from bullet_search.world.footprint import Footprint


def _word_dtype(n_robots: int) -> type[np.unsignedinteger]:
    """The smallest unsigned word holding ``n_robots`` bits (uint64 words beyond 64 robots)."""
    for bits, dtype in ((8, np.uint8), (16, np.uint16), (32, np.uint32)):
        if n_robots <= bits:
            return dtype
    return np.uint64


DENSE_LIMIT_BYTES = 64 * 2**20
"""Up to this many robot-cells, one bool per robot-cell (reads are views, the fastest);
beyond, one bit (``SensedBits``)."""


class SensedBits:
    """Every robot's set of sensed cells, packed when large.

    Small (N x rows x cols <= ``DENSE_LIMIT_BYTES``): an (N, rows, cols) bool array. Large:
    robot i is bit ``i % B`` of word ``i // B`` of a (W, rows, cols) array of B-bit unsigned
    words, W = ceil(N / B), B the smallest of 8, 16, 32, 64 that holds N (so one word per cell
    up to 64 robots: 64 robots on a 1920 x 2400 grid take 37 MB instead of 295 MB).
    """

    def __init__(self, shape: tuple[int, int], n_robots: int, packed: bool | None = None) -> None:
        self.n_robots = n_robots
        if packed is None:
            packed = n_robots * shape[0] * shape[1] > DENSE_LIMIT_BYTES
        self.packed = packed
        if not packed:
            self.bits_per_word = 1
            self.words = np.zeros((n_robots, *shape), dtype=bool)
            self._bit: list[np.unsignedinteger] = []
            return
        dtype = _word_dtype(n_robots)
        self.bits_per_word = np.dtype(dtype).itemsize * 8
        words = max(1, math.ceil(n_robots / self.bits_per_word))
        self.words = np.zeros((words, *shape), dtype=dtype)
        self._bit = [dtype(1 << (i % self.bits_per_word)) for i in range(n_robots)]

    def window(self, i: int, rows: slice, cols: slice) -> np.ndarray:
        """Bool (h, w): the cells of the window robot ``i`` has sensed (do not write to it)."""
        if not self.packed:
            view: np.ndarray = self.words[i, rows, cols]
            return view
        words = self.words[i // self.bits_per_word, rows, cols]
        return np.bitwise_and(words, self._bit[i]) != 0

    def add(self, i: int, rows: slice, cols: slice, cells: np.ndarray) -> None:
        """Mark ``cells`` (bool, the window's shape) sensed by robot ``i``."""
        if not self.packed:
            self.words[i, rows, cols] |= cells
            return
        words = self.words[i // self.bits_per_word, rows, cols]
        np.bitwise_or(words, self._bit[i], out=words, where=cells)

    def robot(self, i: int) -> np.ndarray | RobotSensed:
        """Robot ``i``'s set, indexable by a window ``[rows, cols]``: its bool plane, or a
        ``RobotSensed`` when packed (read only)."""
        if not self.packed:
            plane: np.ndarray = self.words[i]
            return plane
        return RobotSensed(self, i)

    def dense(self) -> np.ndarray:
        """(N, rows, cols) bool: every robot's set (a new array)."""
        if not self.packed:
            return self.words.copy()
        shape = self.words.shape[1:]
        out = np.zeros((self.n_robots, *shape), dtype=bool)
        for i in range(self.n_robots):
            out[i] = self.window(i, slice(None), slice(None))
        return out


class RobotSensed:
    """One robot's sensed set: ``view[rows, cols]`` is the bool window (read only)."""

    def __init__(self, bits: SensedBits, i: int) -> None:
        self._bits = bits
        self._i = i

    def __getitem__(self, key: tuple[slice, slice]) -> np.ndarray:
        return self._bits.window(self._i, key[0], key[1])


class CoverageTracker:
    """Per-robot sensed sets and first-sensed credit on the world grid."""

    def __init__(self, truth_free: np.ndarray, n_robots: int) -> None:
        self.truth_free = truth_free
        self.first_any = np.full(truth_free.shape, -1, dtype=np.int16)
        self.sensed_bits = SensedBits(truth_free.shape, n_robots)
        self.coverage_cells = np.zeros(n_robots, dtype=np.int64)
        self.explored_cells = np.zeros(n_robots, dtype=np.int64)
        self.sensed_cells = np.zeros(n_robots, dtype=np.int64)
        self.last_split = np.zeros((n_robots, 3), dtype=np.int64)
        """The last update's new-to-self cells per robot: covered, obstacle, others."""
        self._first_flat = self.first_any.reshape(-1)  # views on the same cells
        self._free_flat = np.ascontiguousarray(truth_free, dtype=bool).reshape(-1)
        words = self.sensed_bits.words
        self._planes = (
            [] if self.sensed_bits.packed else [words[i].reshape(-1) for i in range(n_robots)]
        )
        self._offsets: dict[tuple[int, int], np.ndarray] = {}  # window shape -> flat offsets

    @property
    def sensed_any(self) -> np.ndarray:
        """(N, rows, cols) bool: the cells each robot sensed itself (a new array, for reading)."""
        return self.sensed_bits.dense()

    @property
    def first_by(self) -> np.ndarray:
        """(rows, cols) int16: the robot credited with each free cell, -1 none (or occupied)."""
        return np.where(self.truth_free, self.first_any, np.int16(-1)).astype(np.int16)

    def update(self, footprints: list[Footprint]) -> np.ndarray:
        """Add one step's footprints; return each robot's newly first-sensed free cell count.

        A footprint with nothing new to its robot (a robot that stayed in its cell, or went
        back over its own cells) costs two numpy calls; the rest only runs on new cells.
        """
        n = len(footprints)
        gained = np.zeros(n, dtype=np.int64)
        bits = self.sensed_bits
        split = self.last_split
        split[:] = 0
        cols = self.truth_free.shape[1]
        for i, fp in enumerate(footprints):
            sl = fp.slices
            new = fp.sensed > bits.window(i, *sl)  # sensed now, not before
            local = np.flatnonzero(new)
            n_new = int(local.size)
            if not n_new:
                continue
            # the new cells' flat indices in the world grid: a few gathers instead of
            # window-sized numpy calls (the new cells are a thin crescent of the window)
            h, w = new.shape
            offsets = self._offsets.get((h, w))
            if offsets is None:
                offsets = self._offsets[(h, w)] = (
                    np.arange(h)[:, None] * cols + np.arange(w)[None, :]
                ).reshape(-1)
            cells = offsets[local] + (fp.row0 * cols + fp.col0)
            if bits.packed:
                bits.add(i, *sl, new)
            else:
                self._planes[i][cells] = True
            fresh = cells[self._first_flat[cells] < 0]
            explored = int(fresh.size)
            covered = 0
            if explored:
                self._first_flat[fresh] = i
                covered = int(np.count_nonzero(self._free_flat[fresh]))
            self.sensed_cells[i] += int(np.count_nonzero(self._free_flat[cells]))
            self.explored_cells[i] += explored
            split[i] = (covered, explored - covered, n_new - explored)
            gained[i] = covered
        self.coverage_cells += gained
        return gained

    @property
    def union_cells(self) -> int:
        """Free cells sensed by anyone: every such cell is credited to exactly one robot."""
        return int(self.coverage_cells.sum())
