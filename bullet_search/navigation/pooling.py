"""Pooling a fine map into planning blocks, and a robot's inflated obstacles (planner.py).

The 5 cm map is pooled into square blocks: a block is blocked when any of its cells is (after
inflating obstacles by the robot's body radius); its unknown share is the mean of its cells.
The 4-cell blocks of the default grid take byte-level fast paths that give the same values as
OpenCV's dilation and area resize (tests/navigation/test_planner_exact.py).
"""

from __future__ import annotations

import cv2
import numpy as np


def disk_kernel(radius_cells: int) -> np.ndarray:
    size = 2 * radius_cells + 1
    return cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (size, size))


def _quad_rows(mask: np.ndarray, block: int) -> np.ndarray | None:
    """The bool mask as uint8 (rows/4, 4, cols) when the 4-cell fast paths apply, else None."""
    rows, cols = mask.shape
    if block != 4 or rows % 4 or cols % 4 or mask.dtype != bool:
        return None
    return np.ascontiguousarray(mask).view(np.uint8).reshape(rows // 4, 4, cols)


def pool_any(mask: np.ndarray, block: int) -> np.ndarray:
    """Bool (ceil(rows/block), ceil(cols/block)): True where any cell of the block is True.

    4-cell blocks on a map of whole blocks (the default): the max over a block's 4 rows, then
    a block's 4 bytes read as one uint32 (the same mask as the dilation, measured faster:
    benchmarks/results-timings.md).
    """
    quad = _quad_rows(mask, block)
    if quad is not None:
        return quad.max(axis=1).view(np.uint32) != 0
    rows, cols = mask.shape
    pr, pc = -rows % block, -cols % block
    m = mask.astype(np.uint8)
    if pr or pc:
        m = np.pad(m, ((0, pr), (0, pc)), constant_values=0)
    # a block-sized max filter anchored at its top-left corner, sampled at block corners
    grown = cv2.dilate(
        m,
        np.ones((block, block), np.uint8),
        anchor=(0, 0),
        borderType=cv2.BORDER_CONSTANT,
        borderValue=0,
    )
    return grown[::block, ::block] > 0


def pool_mean(mask: np.ndarray, block: int) -> np.ndarray:
    """Float32: the share of True cells per block.

    4-cell blocks (the default): count a block's cells as bytes (sum of its 4 rows, then the
    4 bytes of one uint32 summed by a multiply) and scale by 1/16 -- k/16 is exact in float32,
    the value ``cv2.resize(INTER_AREA)`` gives bit for bit, measured faster
    (benchmarks/results-timings.md).
    """
    quad = _quad_rows(mask, block)
    if quad is not None:
        counts = quad.sum(axis=1, dtype=np.uint8).view(np.uint32) * np.uint32(0x01010101)
        return (counts >> np.uint32(24)).astype(np.float32) * np.float32(1.0 / 16.0)
    rows, cols = mask.shape
    if rows % block == 0 and cols % block == 0:
        return cv2.resize(
            mask.astype(np.float32), (cols // block, rows // block), interpolation=cv2.INTER_AREA
        )
    pr, pc = -rows % block, -cols % block
    m = mask.astype(np.float32)
    if pr or pc:
        m = np.pad(m, ((0, pr), (0, pc)), constant_values=0.0)
    r, c = m.shape
    return m.reshape(r // block, block, c // block, block).mean(axis=(1, 3))


class Inflation:
    """A robot's known obstacles grown by its body radius (``inflate_cells``, a disk), kept
    between plans and re-grown only around the cells whose state changed since the last one.

    The map's edge is the world's edge (boundary walls stand just outside it), so a body of
    radius > 0 keeps clear of it as of any obstacle: the mask is padded with obstacles. A
    dilation is a local maximum, so re-dilating the changed box plus k cells (from the padded
    mask plus 2k) gives the same cells as dilating the whole map. A map changes near the robot
    between two plans, and the whole-map dilation was measured costly for every plan
    (benchmarks/results-timings.md).
    """

    def __init__(self, inflate_cells: int) -> None:
        self.inflate_cells = int(inflate_cells)
        self._kernel = disk_kernel(self.inflate_cells)
        self._occ: np.ndarray | None = None  # bool (rows, cols): the last obstacle mask
        self._padded: np.ndarray | None = None  # uint8 (rows + 2k, cols + 2k)
        self._grown: np.ndarray | None = None  # bool (rows, cols): its inflation

    def update(self, occ: np.ndarray) -> np.ndarray:
        """Bool (rows, cols): ``occ`` (bool) inflated; the returned array is read-only."""
        k = self.inflate_cells
        if self._occ is None or self._occ.shape != occ.shape:
            self._occ = occ.copy()
            self._padded = cv2.copyMakeBorder(
                occ.view(np.uint8), k, k, k, k, cv2.BORDER_CONSTANT, value=1
            )
            self._grown = cv2.dilate(self._padded, self._kernel)[k:-k, k:-k] > 0
            self._grown.setflags(write=False)
            return self._grown
        assert self._padded is not None and self._grown is not None
        diff = occ != self._occ
        rows_hit = np.flatnonzero(diff.any(axis=1))
        if len(rows_hit) == 0:
            return self._grown
        cols_hit = np.flatnonzero(diff.any(axis=0))
        rows, cols = occ.shape
        r0, r1 = max(int(rows_hit[0]) - k, 0), min(int(rows_hit[-1]) + 1 + k, rows)
        c0, c1 = max(int(cols_hit[0]) - k, 0), min(int(cols_hit[-1]) + 1 + k, cols)
        self._occ = occ.copy()
        self._padded[k:-k, k:-k] = occ
        # output cells [r0, r1) x [c0, c1) need padded rows [r0, r1 + 2k), cols [c0, c1 + 2k)
        grown = cv2.dilate(self._padded[r0 : r1 + 2 * k, c0 : c1 + 2 * k], self._kernel)
        out = self._grown.copy()
        out[r0:r1, c0:c1] = grown[k:-k, k:-k] > 0
        out.setflags(write=False)
        self._grown = out
        return out
