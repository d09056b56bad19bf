"""Path planning pieces of an SOS robot: its cached masks, escapes, shortcuts, world clipping.

What the robot plans on (its own map only):

* **hard obstacles** -- known OCCUPIED cells inflated by ``ctx.inflate_cells`` (the bullet
  robot's body radius; 0 for the grid backend's point robots): no path handed to the backend
  enters them. Straight shortcuts, zigzag lanes and detours keep ``CLEAR_EXTRA_CELLS`` more on
  bullet (``AgentMasks.clear``), since pure pursuit cuts corners. Unknown cells are passable
  (optimistic, as in Distance Bug). Both masks are updated incrementally per obstacle revision.
* **soft obstacles** -- the interference region Z (eq. 6: regions known to be assigned to
  others) as a mask (``AgentMasks.z``): Distance Bug avoids it in travel
  (``travel.Navigator``), crossing it only when trapped; the variant ``travel="dijkstra"``
  prices it instead (``dijkstra_travel.Traveller``).

Robots need not know the world's extent, but every waypoint must lie in the world: waypoints
are clipped into the world rectangle inset by the inflation (``clip_to_world``).
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from bullet_search.maps.cells import OCCUPIED
from bullet_search.navigation.cell_walks import inflate, segment_blocked_m, xy_to_cell
from bullet_search.navigation.planner import NavGrid
from bullet_search.strategies.base import StrategyContext
from bullet_search.strategies.sos.region import Region, regions_mask

CLEAR_EXTRA_CELLS = 2  # bullet: shortcuts and lanes keep this much more than the body radius


def world_inset_m(ctx: StrategyContext) -> float:
    """How far inside the world rectangle waypoints stay: the inflation plus half a cell."""
    return (ctx.inflate_cells + 0.5) * ctx.cell_m


_SHORT_CLIP = 32  # up to this many points clip_to_world works on Python floats


def clip_to_world(
    points_m: np.ndarray,
    shape: tuple[int, int],
    cell_m: float,
    inset_m: float,
    sides: tuple[bool, bool, bool, bool] = (True, True, True, True),
) -> np.ndarray:
    """(k, 2) points clipped into [inset, W - inset] x [inset, H - inset] (a new array), along
    the ``sides`` (south, north, west, east) the robot knows only: a boundary is known where
    it was sensed (issue 34), so a point beyond an unsensed side is left as it is."""
    pts = np.asarray(points_m, dtype=float).reshape(-1, 2)
    width_m, height_m = shape[1] * cell_m, shape[0] * cell_m
    south, north, west, east = sides
    inf = float("inf")
    x_lo, x_hi = (inset_m if west else -inf), (width_m - inset_m if east else inf)
    y_lo, y_hi = (inset_m if south else -inf), (height_m - inset_m if north else inf)
    if len(pts) <= _SHORT_CLIP:
        # min(max(.)) is np.clip's maximum-then-minimum on Python floats: the same values,
        # without two numpy calls (measured faster on short paths: benchmarks/results-timings.md)
        return np.array(
            [(min(max(x, x_lo), x_hi), min(max(y, y_lo), y_hi)) for x, y in pts.tolist()],
            dtype=float,
        ).reshape(-1, 2)
    out = np.empty_like(pts)
    out[:, 0] = np.clip(pts[:, 0], x_lo, x_hi)
    out[:, 1] = np.clip(pts[:, 1], y_lo, y_hi)
    return out


def drop_passed(
    path_m: np.ndarray,
    xy_m: np.ndarray,
    near_m: float = 0.3,
    blocked: np.ndarray | None = None,
    cell_m: float = 0.0,
    soft: np.ndarray | None = None,
) -> np.ndarray:
    """The path without the leading waypoints the robot has already passed.

    A body that cuts corners (bullet: pure pursuit, lookahead 0.3 m) never gets within the
    waypoint tolerance of some corners; w0 counts as passed when the robot is within ``near_m``
    of the next leg w0-w1 and projects onto it past w0. Keeps re-plan checks looking ahead.
    With ``blocked`` (cells, ``cell_m``) a corner is kept when the straight line from the robot
    to w1 is blocked: a robot 0.29 m below the end of a wall, its path turning round that end,
    had the corner dropped and was handed a leg straight into the wall -- on the grid backend it
    stood still for 25 % of A(tau) (world2, N = 8, seed 7, robot 6; issue #15). With ``soft``
    (others' regions, Z) a corner is kept, too, when that line enters them and the robot does
    not stand in them: a path round the corner of another robot's region had its corner dropped
    0.25 m short, and the cut ran 0.2 m inside the region for 73 steps (world3, N = 8, seed 31,
    robot 7: ``intrusion_steps``).
    """
    pos = np.asarray(xy_m, dtype=float)
    if soft is not None:
        row, col = xy_to_cell(pos, cell_m)
        inside = 0 <= row < soft.shape[0] and 0 <= col < soft.shape[1]
        if (inside and soft[row, col]) or not soft.any():
            soft = None  # leaving a region it stands in, or no region known: no soft check
    k = 0
    while k + 1 < len(path_m):
        a, b = path_m[k], path_m[k + 1]
        ab = b - a
        denom = float(ab @ ab)
        if denom <= 1e-12:
            k += 1
            continue
        t = float((pos - a) @ ab) / denom
        if t <= 0.0 or np.hypot(*(pos - (a + min(t, 1.0) * ab))) > near_m:
            break
        if blocked is not None and segment_blocked_m(pos, b, blocked, cell_m):
            break
        if soft is not None and segment_blocked_m(pos, b, soft, cell_m):
            break
        k += 1
    return path_m[k:]


def nearest_unblocked_m(
    point_m: np.ndarray, blocked: np.ndarray, cell_m: float, max_radius_cells: int = 30
) -> np.ndarray | None:
    """The point itself if its cell is free, else the nearest free cell centre within reach."""
    row, col = xy_to_cell(point_m, cell_m)
    rows, cols = blocked.shape
    row, col = min(max(row, 0), rows - 1), min(max(col, 0), cols - 1)
    if not blocked[row, col]:
        return np.asarray(point_m, dtype=float).copy()
    r0, r1 = max(row - max_radius_cells, 0), min(row + max_radius_cells + 1, rows)
    c0, c1 = max(col - max_radius_cells, 0), min(col + max_radius_cells + 1, cols)
    free = np.argwhere(~blocked[r0:r1, c0:c1])
    if len(free) == 0:
        return None
    d = np.hypot(free[:, 0] + r0 - row, free[:, 1] + c0 - col)
    fr, fc = free[int(np.argmin(d))]
    return np.array([(fc + c0 + 0.5) * cell_m, (fr + r0 + 0.5) * cell_m])


class AgentMasks:
    """Masks derived from one robot's map and interference region, cached on revisions."""

    def __init__(self, ctx: StrategyContext) -> None:
        self.ctx = ctx
        self.shape = ctx.grid_shape
        self._hard_key: int | None = None
        self._hard: np.ndarray | None = None
        self._labels: np.ndarray | None = None
        self._clear: np.ndarray | None = None
        self._occ: np.ndarray | None = None
        self._focus: tuple[int, int] | None = None  # the robot's cell: where sensing adds
        self._z_key: int | None = None
        self._z: np.ndarray = np.zeros(self.shape, dtype=bool)

    def focus(self, xy_m: np.ndarray | None) -> None:
        """Where the map can have changed since the last call: around the robot (its own
        sensing), or anywhere (None: after a meeting replaced the map)."""
        self._focus = None if xy_m is None else xy_to_cell(xy_m, self.ctx.cell_m)

    def _update(self, cells: np.ndarray, obstacle_revision: int) -> None:
        """Bring both inflated masks to the map's obstacle revision, incrementally.

        Known obstacles only ever grow (a map never clears an obstacle, fusion takes the
        maximum), so only the new obstacle cells are dilated, in their bounding window; they
        are looked for within the sensing range of the ``focus`` (the whole map without one).
        A changed mask is a new array, so identity-based caches downstream see the change.
        """
        if self._hard is not None and self._hard_key == obstacle_revision:
            return
        radii = (self.ctx.inflate_cells, self.ctx.inflate_cells + CLEAR_EXTRA_CELLS)
        if self._occ is None or self._hard is None or self._clear is None:
            self._occ = cells == OCCUPIED
            self._hard = inflate(self._occ, radii[0])
            # without a body (grid) ``clear`` is ``hard``: no second full-size mask per agent
            self._clear = inflate(self._occ, radii[1]) if self.ctx.inflate_cells > 0 else self._hard
        else:
            rows_all, cols_all = cells.shape
            if self._focus is None:
                w0, w1, v0, v1 = 0, rows_all, 0, cols_all
            else:
                reach = int(np.ceil(self.ctx.r_cells)) + 2
                w0, w1 = max(self._focus[0] - reach, 0), min(self._focus[0] + reach + 1, rows_all)
                v0, v1 = max(self._focus[1] - reach, 0), min(self._focus[1] + reach + 1, cols_all)
            occ = cells[w0:w1, v0:v1] == OCCUPIED
            new = occ & ~self._occ[w0:w1, v0:v1]
            rows, cols = np.flatnonzero(new.any(axis=1)), np.flatnonzero(new.any(axis=0))
            if len(rows):
                self._occ[w0:w1, v0:v1] |= occ  # private: updated in place
                pad = radii[1]
                r0, r1 = max(rows[0] + w0 - pad, 0), min(rows[-1] + w0 + pad + 1, rows_all)
                c0, c1 = max(cols[0] + v0 - pad, 0), min(cols[-1] + v0 + pad + 1, cols_all)
                window = np.zeros((r1 - r0, c1 - c0), dtype=bool)
                wr0, wc0 = max(w0, r0), max(v0, c0)
                wr1, wc1 = min(w1, r1), min(v1, c1)
                window[wr0 - r0 : wr1 - r0, wc0 - c0 : wc1 - c0] = new[
                    wr0 - w0 : wr1 - w0, wc0 - v0 : wc1 - v0
                ]
                self._hard = self._hard.copy()
                self._hard[r0:r1, c0:c1] |= inflate(window, radii[0])
                if self.ctx.inflate_cells > 0:  # else ``clear`` and ``labels`` read ``_hard``
                    self._clear = self._clear.copy()
                    self._clear[r0:r1, c0:c1] |= inflate(window, radii[1])
                else:
                    self._clear = self._hard
                self._labels = None
        self._hard_key = obstacle_revision

    def clear(self, cells: np.ndarray, obstacle_revision: int) -> np.ndarray:
        """Obstacles inflated by the body radius plus ``CLEAR_EXTRA_CELLS`` when the robot has
        a body (bullet): what straight shortcuts, lanes and detours keep clear of, so a body
        that cuts corners (pure pursuit) does not graze them. Equals ``hard`` on the grid."""
        if self.ctx.inflate_cells <= 0:
            return self.hard(cells, obstacle_revision)
        self._update(cells, obstacle_revision)
        assert self._clear is not None
        return self._clear

    def hard(self, cells: np.ndarray, obstacle_revision: int) -> np.ndarray:
        """Known obstacles inflated by the body radius (bool grid)."""
        self._update(cells, obstacle_revision)
        assert self._hard is not None
        return self._hard

    def labels(self) -> np.ndarray:
        """8-connected components of the free part of the last ``clear`` mask."""
        mask = self._clear if self.ctx.inflate_cells > 0 else self._hard
        assert mask is not None
        if self._labels is None:
            _, self._labels = cv2.connectedComponents((~mask).astype(np.uint8), connectivity=8)
        return self._labels

    def set_interference(self, regions: list[Region], version: int) -> None:
        """Rebuild Z's masks when the interference region changed."""
        if self._z_key == version:
            return
        self._z_key = version
        self._z = regions_mask(regions, self.shape, self.ctx.cell_m)

    @property
    def z(self) -> np.ndarray:
        """Z, eq. 6, as a cell mask."""
        return self._z


def escape_point(
    start_m: np.ndarray,
    grid: NavGrid | None,
    occupied: np.ndarray,
    hard: np.ndarray,
    cell_m: float,
    radius_cells: int = 16,
    min_m: float = 0.0,
    heading_rad: float | None = None,
) -> np.ndarray | None:
    """The nearest cell centre, within ``radius_cells``, that is clear of ``hard`` (and lies in
    an unblocked block of ``grid`` when given) and is reachable on a straight line that touches
    no ``occupied`` cell: where a robot standing against an obstacle steps to first. Points
    nearer than ``min_m`` come last (a follower would count them as reached at once).

    With ``heading_rad`` the points ahead of the robot (within 90 degrees of its heading) come
    before those behind it. A body that cut a corner of a detour into the clearance was sent
    to the nearest clear cell, mostly behind it: it turned round, stepped back, turned again
    and cut the same corner (bullet, SOS, world1-3, N = 8, seeds 0-4: `turning` 2.7 -> 1.4 %
    of A(tau), coverage 57.6 -> 58.9 %; ``docs/physics.md``)."""
    row, col = xy_to_cell(start_m, cell_m)
    rows, cols = hard.shape
    r0, r1 = max(row - radius_cells, 0), min(row + radius_cells + 1, rows)
    c0, c1 = max(col - radius_cells, 0), min(col + radius_cells + 1, cols)
    ok = ~hard[r0:r1, c0:c1]
    if grid is not None:
        rr, cc = np.mgrid[r0:r1, c0:c1]
        ok &= ~grid.blocked[rr // grid.block, cc // grid.block]
    cand = np.argwhere(ok)
    if len(cand) == 0:
        return None
    pts = np.stack([(cand[:, 1] + c0 + 0.5) * cell_m, (cand[:, 0] + r0 + 0.5) * cell_m], axis=1)
    offsets = pts - start_m
    dist = np.hypot(*offsets.T)
    cost = np.where(dist >= min_m, dist, dist + 1e3)
    if heading_rad is not None:
        ahead = offsets @ np.array([math.cos(heading_rad), math.sin(heading_rad)]) >= 0.0
        cost = cost + np.where(ahead, 0.0, 1e4)
    order = np.argsort(cost, kind="stable")
    for k in order[:200]:
        if not segment_blocked_m(start_m, pts[k], occupied, cell_m):
            return pts[k]
    return None


def string_pull(
    start_m: np.ndarray, pts: np.ndarray, avoid: np.ndarray, cell_m: float
) -> np.ndarray:
    """Line-of-sight shortcut of a path: from each kept point, go straight to the last point of
    the run of following points visible from it through no ``avoid`` cell (a segment of the
    original path that already crosses ``avoid`` is kept as it is)."""
    n = len(pts)
    if n and not segment_blocked_m(start_m, pts[-1], avoid, cell_m):
        return pts[-1:].copy()  # the common case: the goal is in sight
    out: list[np.ndarray] = []
    here = start_m
    i = 0
    while i < n:
        j = i
        while j + 1 < n and not segment_blocked_m(here, pts[j + 1], avoid, cell_m):
            j += 1
        out.append(pts[j])
        here = pts[j]
        i = j + 1
    return np.array(out)
