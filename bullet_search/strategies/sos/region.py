"""The exploration region X_i of the soft obstacle strategy (paper section III-D).

An axis-aligned rectangle in metres of the world frame (lower-left corner, width, height, "an
exploration region of a robot is characterised by a width, a height, and its left lower
corner"), its cell mask, and its one conversion to and from the interaction history H (eq. 8:
``coordination.fusion.HistoryEntry`` of kind "region"): ``region_entry`` / ``region_from_entry``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import shapely.geometry

from bullet_search.coordination.fusion import HistoryEntry

_EPS = 1e-9


@dataclass(frozen=True)
class Region:
    """An axis-aligned exploration region: lower-left corner, width (x), height (y), in metres.

    ``owner`` is the robot id it is assigned to (None while unassigned) and ``assigned_step``
    the step at which it was assigned.
    """

    x_m: float
    y_m: float
    width_m: float
    height_m: float
    owner: int | None = None
    assigned_step: int | None = None

    def __post_init__(self) -> None:
        for name in ("x_m", "y_m"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"region {name} must be finite, got {getattr(self, name)!r}")
        for name in ("width_m", "height_m"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"region {name} must be positive, got {value!r}")

    # geometry -------------------------------------------------------------
    @property
    def x2_m(self) -> float:
        return self.x_m + self.width_m

    @property
    def y2_m(self) -> float:
        return self.y_m + self.height_m

    @property
    def bounds_m(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax)."""
        return (self.x_m, self.y_m, self.x2_m, self.y2_m)

    @property
    def area_m2(self) -> float:
        return self.width_m * self.height_m

    @property
    def area(self) -> float:
        """Alias of ``area_m2``."""
        return self.area_m2

    @property
    def centroid(self) -> tuple[float, float]:
        """Centre (x, y) in metres."""
        return (self.x_m + self.width_m / 2.0, self.y_m + self.height_m / 2.0)

    @property
    def long_side_m(self) -> float:
        return max(self.width_m, self.height_m)

    @property
    def short_side_m(self) -> float:
        return min(self.width_m, self.height_m)

    @property
    def polygon(self) -> shapely.geometry.Polygon:
        """The rectangle as a shapely polygon."""
        return shapely.geometry.box(self.x_m, self.y_m, self.x2_m, self.y2_m)

    def corners_m(self) -> np.ndarray:
        """(4, 2) corners, counter-clockwise from the lower-left one."""
        return np.array(
            [
                [self.x_m, self.y_m],
                [self.x2_m, self.y_m],
                [self.x2_m, self.y2_m],
                [self.x_m, self.y2_m],
            ]
        )

    def contains(self, point_m: Sequence[float] | np.ndarray, tol_m: float = 1e-9) -> bool:
        """True when the point lies in the closed rectangle (within ``tol_m``)."""
        x, y = float(point_m[0]), float(point_m[1])
        return (
            self.x_m - tol_m <= x <= self.x2_m + tol_m
            and self.y_m - tol_m <= y <= self.y2_m + tol_m
        )

    def distance_to_m(self, point_m: Sequence[float] | np.ndarray) -> float:
        """Euclidean distance from a point to the rectangle (0 inside)."""
        x, y = float(point_m[0]), float(point_m[1])
        dx = max(self.x_m - x, 0.0, x - self.x2_m)
        dy = max(self.y_m - y, 0.0, y - self.y2_m)
        return math.hypot(dx, dy)

    def separation_m(self, other: Region) -> float:
        """Chebyshev separation: how far ``other`` is outside this rectangle along x or y.

        Negative when the interiors overlap. ``separation_m(o) >= m`` means that ``o`` does not
        enter this region grown by m on every side (its augmented region, eq. 10).
        """
        sx = max(other.x_m - self.x2_m, self.x_m - other.x2_m)
        sy = max(other.y_m - self.y2_m, self.y_m - other.y2_m)
        return max(sx, sy)

    def overlaps(self, other: Region, margin_m: float = 0.0) -> bool:
        """True when ``other``'s interior meets this region grown by ``margin_m`` on every side.

        With ``margin_m = 0`` that is interior overlap (touching edges do not overlap); with the
        margin width m it means the two regions are closer than the margin.
        """
        return self.separation_m(other) < margin_m - _EPS

    def expanded(self, margin_m: float) -> Region:
        """The region grown by ``margin_m`` on every side (M_i U X_i for margin_m = m)."""
        return replace(
            self,
            x_m=self.x_m - margin_m,
            y_m=self.y_m - margin_m,
            width_m=self.width_m + 2 * margin_m,
            height_m=self.height_m + 2 * margin_m,
        )

    def assigned(self, owner: int, step: int) -> Region:
        """A copy owned by ``owner`` from ``step``."""
        return replace(self, owner=owner, assigned_step=step)

    def mask(self, shape: tuple[int, int], cell_m: float) -> np.ndarray:
        """Bool grid of the cells whose centres lie in the rectangle (clipped to the grid)."""
        out = np.zeros(shape, dtype=bool)
        r0, r1, c0, c1 = _cell_span(self.x_m, self.y_m, self.x2_m, self.y2_m, cell_m)
        r0, c0 = max(r0, 0), max(c0, 0)
        r1, c1 = min(r1, shape[0]), min(c1, shape[1])
        if r0 < r1 and c0 < c1:
            out[r0:r1, c0:c1] = True
        return out

    # records ---------------------------------------------------------------
    def to_dict(self) -> dict[str, float | int | None]:
        return {
            "x_m": self.x_m,
            "y_m": self.y_m,
            "width_m": self.width_m,
            "height_m": self.height_m,
            "owner": self.owner,
            "assigned_step": self.assigned_step,
        }

    @classmethod
    def from_dict(cls, data: dict) -> Region:
        return cls(
            float(data["x_m"]),
            float(data["y_m"]),
            float(data["width_m"]),
            float(data["height_m"]),
            data.get("owner"),
            data.get("assigned_step"),
        )


def regions_mask(regions: Sequence[Region], shape: tuple[int, int], cell_m: float) -> np.ndarray:
    """Union of the regions' cell masks (e.g. the interference region Z, eq. 6)."""
    out = np.zeros(shape, dtype=bool)
    for region in regions:
        out |= region.mask(shape, cell_m)
    return out


def _cell_span(
    x1: float, y1: float, x2: float, y2: float, cell_m: float
) -> tuple[int, int, int, int]:
    """Half-open (row0, row1, col0, col1) of the cells whose centres lie in the rectangle."""
    c0 = math.ceil(x1 / cell_m - 0.5 - _EPS)
    c1 = math.floor(x2 / cell_m - 0.5 + _EPS) + 1
    r0 = math.ceil(y1 / cell_m - 0.5 - _EPS)
    r1 = math.floor(y2 / cell_m - 0.5 + _EPS) + 1
    return r0, r1, c0, c1


def region_key(region: Region) -> tuple:
    """Identity of a region in Z (owner, step and rounded bounds)."""
    return (
        region.owner,
        region.assigned_step,
        *(round(v, 6) for v in (region.x_m, region.y_m, region.width_m, region.height_m)),
    )


def region_entry(region: Region, step: int, kind: str) -> HistoryEntry:
    """Eq. 8's record (R_j, l_j, h_j, a_j) of a region, kind "meeting", "kept" or "fresh"."""
    assert region.owner is not None
    return HistoryEntry.region(
        int(region.owner),
        (region.x_m, region.y_m),
        region.width_m,
        region.height_m,
        int(step),
        kind=kind,
    )


def region_from_entry(entry: HistoryEntry) -> Region | None:
    """The Region of a history entry of kind "region" (None for other kinds)."""
    if entry.kind != "region" or "lower_left_m" not in entry.data:
        return None
    x, y = entry.data["lower_left_m"]
    return Region(float(x), float(y), entry.length_m, entry.height_m, entry.robot_id, entry.step)
