"""Path planning pieces of an SOS robot: its cached masks, soft-aware travel, world clipping.

What the robot plans on (its own map only):

* **hard obstacles** -- known OCCUPIED cells inflated by ``ctx.inflate_cells`` (the bullet
  robot's body radius; 0 for the grid backend's point robots). Every path handed to the
  backend keeps clear of them; unknown cells are passable (optimistic, as in Distance Bug).
* **soft obstacles** -- the interference region Z (eq. 6: regions known to be assigned to
  others). Travel treats them as obstacles unless trapped, through a cost: a metre inside Z
  costs ``soft_cost`` metres of detour (default 40, so a robot crosses Z only when going round
  would be that much longer -- trapped), and a metre within r of Z, where the robot's sensor
  reaches into Z, costs up to a quarter of that, falling linearly to 0 at distance r (so a
  margin of width m = 2r is travelled along its middle line, sensing nothing of the
  neighbours' regions). The explored part C of B = C U Z (eq. 5) is not a travel obstacle:
  the robot always stands in C, and crossing C costs only time, which shortest paths minimise.
* **travel** (section III-B: "straight lines ... while avoiding obstacles or soft obstacles") is
  the shortest path on the coarse planning grid (``navigation.planner``, Dijkstra on 0.2 m
  blocks) under those costs, string-pulled into straight segments that stay clear of hard
  obstacles and of Z. The paper's Distance Bug is local (it only knows the obstacle it
  follows); for soft obstacles, which the robot knows exactly, Distance Bug follows the
  boundary of the union of 7-13 m rectangles and measured detours of tens of metres, so
  Distance Bug is kept where obstacles are met unexpectedly: the zigzag's detours
  (``ZigzagCoverer``).

Robots do not know the world's extent, but every waypoint must lie in the world: waypoints are
clipped into the world rectangle inset by the inflation (``clip_to_world``).
"""

from __future__ import annotations

import cv2
import numpy as np

from bullet_search.maps.cells import OCCUPIED, UNKNOWN
from bullet_search.navigation.distance_bug import distance_bug_path, path_crosses
from bullet_search.navigation.grid import inflate, segment_blocked_m, xy_to_cell
from bullet_search.navigation.planner import Lattice, NavGrid, shortest_paths, simplify_path
from bullet_search.navigation.zigzag import ZigzagCoverer, _progress
from bullet_search.strategies.base import StrategyContext
from bullet_search.strategies.sos.regions import Region, regions_mask


def world_inset_m(ctx: StrategyContext) -> float:
    """How far inside the world rectangle waypoints stay: the inflation plus half a cell."""
    return (ctx.inflate_cells + 0.5) * ctx.cell_m


def clip_to_world(points_m: np.ndarray, shape: tuple[int, int], cell_m: float,
                  inset_m: float) -> np.ndarray:
    """(k, 2) points clipped into [inset, W - inset] x [inset, H - inset] (a new array)."""
    pts = np.asarray(points_m, dtype=float).reshape(-1, 2)
    width_m, height_m = shape[1] * cell_m, shape[0] * cell_m
    out = np.empty_like(pts)
    out[:, 0] = np.clip(pts[:, 0], inset_m, width_m - inset_m)
    out[:, 1] = np.clip(pts[:, 1], inset_m, height_m - inset_m)
    return out


def drop_passed(path_m: np.ndarray, xy_m: np.ndarray) -> np.ndarray:
    """The path without the leading waypoints the robot has already passed.

    A body that cuts corners (bullet: pure pursuit) never gets within the waypoint tolerance
    of some corners; w0 counts as passed when the robot projects past it onto the leg w0-w1
    and is nearer that leg than w0. Keeps re-plan checks looking ahead of the robot.
    """
    pos = np.asarray(xy_m, dtype=float)
    k = 0
    while k + 1 < len(path_m):
        a, b = path_m[k], path_m[k + 1]
        ab = b - a
        denom = float(ab @ ab)
        if denom <= 1e-12:
            k += 1
            continue
        t = float((pos - a) @ ab) / denom
        if t <= 0.0:
            break
        foot = a + min(t, 1.0) * ab
        if np.hypot(*(pos - foot)) >= np.hypot(*(pos - a)):
            break
        k += 1
    return path_m[k:]


def nearest_unblocked_m(point_m: np.ndarray, blocked: np.ndarray, cell_m: float,
                        max_radius_cells: int = 30) -> np.ndarray | None:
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


def polyline_blocked(start_m: np.ndarray, path_m: np.ndarray, blocked: np.ndarray,
                     cell_m: float) -> bool:
    """True when the polyline start -> path[0] -> path[1] ... passes a blocked cell."""
    pts = np.vstack([np.asarray(start_m, dtype=float).reshape(1, 2), path_m])
    return any(segment_blocked_m(a, b, blocked, cell_m) for a, b in zip(pts[:-1], pts[1:],
                                                                        strict=False))


class AgentMasks:
    """Masks derived from one robot's map and interference region, cached on revisions."""

    def __init__(self, ctx: StrategyContext) -> None:
        self.ctx = ctx
        self.shape = ctx.grid_shape
        self._hard_key: int | None = None
        self._hard: np.ndarray | None = None
        self._labels: np.ndarray | None = None
        self._clear_key: int | None = None
        self._clear: np.ndarray | None = None
        self._z_key: int | None = None
        self._z: np.ndarray = np.zeros(self.shape, dtype=bool)

    def clear(self, cells: np.ndarray, obstacle_revision: int) -> np.ndarray:
        """Obstacles inflated by the body radius plus ``CLEAR_EXTRA_CELLS`` when the robot has
        a body (bullet): what straight shortcuts, lanes and detours keep clear of, so a body
        that cuts corners (pure pursuit) does not graze them. Equals ``hard`` on the grid."""
        hard = self.hard(cells, obstacle_revision)
        if self.ctx.inflate_cells <= 0:
            return hard
        if self._clear is None or self._clear_key != obstacle_revision:
            self._clear = inflate(cells == OCCUPIED, self.ctx.inflate_cells + CLEAR_EXTRA_CELLS)
            self._clear_key = obstacle_revision
            self._labels = None
        return self._clear

    def hard(self, cells: np.ndarray, obstacle_revision: int) -> np.ndarray:
        """Known obstacles inflated by the body radius (bool grid)."""
        if self._hard is None or self._hard_key != obstacle_revision:
            self._hard = inflate(cells == OCCUPIED, self.ctx.inflate_cells)
            self._hard_key = obstacle_revision
            self._labels = None
        return self._hard

    def labels(self) -> np.ndarray:
        """8-connected components of the free part of the last ``clear`` mask."""
        mask = self._clear if self.ctx.inflate_cells > 0 else self._hard
        assert mask is not None
        if self._labels is None:
            _, self._labels = cv2.connectedComponents((~mask).astype(np.uint8),
                                                      connectivity=8)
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


class CachedCoverer(ZigzagCoverer):
    """ZigzagCoverer that plans on the agent's cached hard-obstacle mask.

    The base class inflates the whole map on every call; here the agent hands in the mask it
    already keeps per obstacle revision (``use``), which also carries the body clearance.
    """

    near = False  # the robot is at the region: the coverer's own paths (else travel)
    _detour_mask: np.ndarray | None = None  # the obstacle mask the cached detour was checked on
    _side_for: dict = {}  # Distance Bug side chosen for the current target (replaced, not mutated)

    def use(self, masks: AgentMasks, cells: np.ndarray, obstacle_revision: int,
            sides: tuple[bool, bool, bool, bool]) -> None:
        self._masks = masks
        self._hard = masks.clear(cells, obstacle_revision)
        self._sides = sides

    def next_path(self, position_m: np.ndarray | tuple[float, float],
                  known_map: np.ndarray) -> np.ndarray | None:
        """The base class's next path, with its straight lane runs cached: a run is rebuilt
        only when the pending lane point or the known obstacles change."""
        pos = np.asarray(position_m, dtype=float).reshape(2)
        target = self._next_target(pos, known_map, self._hard)
        if target is None:
            return None
        key = (id(self._hard), self.lane_index, self.point_index)
        if key == getattr(self, "_run_key", None):
            return self._run
        path = super().next_path(pos, known_map)
        is_run = (path is not None and self._detour is None
                  and key == (id(self._hard), self.lane_index, self.point_index))
        self._run_key, self._run = (key, path) if is_run else (None, None)
        return path

    def _outside_seen(self, point: np.ndarray, known_map: np.ndarray) -> bool | None:
        """None inside the grid; outside, whether the robot has sensed that side (any part)."""
        row, col = xy_to_cell(point, self.cell_m)
        rows, cols = known_map.shape
        if 0 <= row < rows and 0 <= col < cols:
            return None
        south, north, west, east = self._sides
        return (row < 0 and south) or (row >= rows and north) or (col < 0 and west) or (
            col >= cols and east)

    def _blocked(self, known_map: np.ndarray) -> np.ndarray:
        return self._hard

    def _detour_path(self, pos: np.ndarray, target: np.ndarray,
                     blocked: np.ndarray) -> np.ndarray | None:
        """The base class's cached Distance Bug detour, with the following side kept per target.

        For a new target both sides are traced and the shorter path wins; re-plans for the same
        target (newly sensed obstacle cells) keep that side, so the robot does not dither
        between going round an obstacle one way and the other. Paths are pulled straight.
        """
        key = (self.lane_index, self.point_index)
        if self._detour is not None and self._detour_target == key:
            self._detour_from = _progress(self._detour, pos, self._detour_from)
            rest = self._detour[self._detour_from + 1 :]
            # kept while the leg being driven is clear: a later leg is checked when it
            # becomes the current one (obstacles are sensed on the way)
            if len(rest) and (self._detour_mask is blocked
                              or not segment_blocked_m(pos, rest[0], blocked, self.cell_m)):
                self._detour_mask = blocked
                return rest
        sides = [self._side_for[key]] if key in self._side_for else ["left", "right"]
        best: tuple[float, str, np.ndarray] | None = None
        for side in sides:
            result = distance_bug_path(pos, target, blocked, self.cell_m, self.bug_max_steps,
                                       side=side)
            if result.reached and (best is None or result.length_m < best[0]):
                best = (result.length_m, side, result.path_m)
        if best is None:
            self._detour, self._detour_target = None, None
            return None
        self._side_for = {key: best[1]}
        path = best[2]
        if len(path) > 2:  # boundary tracing moves cell by cell: pull it straight
            path = np.vstack([path[:1], string_pull(path[0], path[1:], blocked, self.cell_m)])
        self._detour, self._detour_target, self._detour_from = path, key, 0
        self._detour_mask = blocked
        return path[1:] if len(path) > 1 else path

    def _reachable(self, position: np.ndarray, point: np.ndarray, blocked: np.ndarray) -> bool:
        prow, pcol = xy_to_cell(position, self.cell_m)
        trow, tcol = xy_to_cell(point, self.cell_m)
        rows, cols = blocked.shape
        if not (0 <= prow < rows and 0 <= pcol < cols) or blocked[prow, pcol]:
            return True
        labels = self._masks.labels()
        return bool(labels[prow, pcol] == labels[trow, tcol])


def _within(path: np.ndarray, length_m: float) -> np.ndarray:
    """The leading waypoints of a polyline up to (and including the first beyond) a length."""
    if len(path) < 2:
        return path
    reach = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(path, axis=0).T))])
    return path[: int(np.searchsorted(reach, length_m)) + 1]


def unknown_fraction(region: Region, cells: np.ndarray, cell_m: float) -> float:
    """Share of the region's in-grid cells that are still unknown (0 if none is in the grid)."""
    mask = region.mask(cells.shape, cell_m)
    n = int(mask.sum())
    return float(np.count_nonzero(cells[mask] == UNKNOWN)) / n if n else 0.0


def crosses(path_m: np.ndarray, mask: np.ndarray, cell_m: float) -> bool:
    """Whether a polyline passes through the mask."""
    return path_crosses(path_m, mask, cell_m)


def _pool_mean(field: np.ndarray, block: int) -> np.ndarray:
    rows, cols = field.shape
    pr, pc = -rows % block, -cols % block
    f = np.pad(field.astype(np.float32), ((0, pr), (0, pc)), mode="edge") if pr or pc else field
    r, c = f.shape
    return f.reshape(r // block, block, c // block, block).mean(axis=(1, 3))


def soft_cost_field(z: np.ndarray, r_cells: float, soft_cost: float) -> np.ndarray:
    """Extra cost per metre (fine cells): ``soft_cost`` in Z, a quarter of it falling to 0 at r."""
    if not z.any():
        return np.zeros(z.shape, dtype=np.float32)
    d = cv2.distanceTransform((~z).astype(np.uint8), cv2.DIST_L2, 5)
    near = 0.25 * soft_cost * np.clip(1.0 - d / r_cells, 0.0, 1.0)
    return np.where(z, soft_cost, near).astype(np.float32)


class Traveller:
    """Shortest soft-aware paths for one robot (module docstring), one Lattice kept.

    Trapped rule: the path avoiding Z (``soft_cost`` per metre inside it) is taken unless it is
    longer than ``trap_factor`` times the shortest path ignoring Z plus ``trap_slack_m``; then
    the robot is trapped and takes the path that crosses Z least at ``trap_cost`` per metre.
    """

    def __init__(self, ctx: StrategyContext, block: int, soft_cost: float, trap_cost: float,
                 trap_factor: float, trap_slack_m: float) -> None:
        self.ctx = ctx
        self.block = block
        self.costs = (float(soft_cost), float(trap_cost))
        self.trap_factor = float(trap_factor)
        self.trap_slack_m = float(trap_slack_m)
        self._lattice: Lattice | None = None
        self._cost_key: int | None = None
        self._cost: dict[float, np.ndarray] = {}
        self.last_trapped = False

    def block_cost(self, masks: AgentMasks, z_version: int, soft_cost: float) -> np.ndarray:
        if self._cost_key != z_version:
            self._cost = {}
            self._cost_key = z_version
        if soft_cost not in self._cost:
            fine = soft_cost_field(masks.z, self.ctx.r_cells, soft_cost)
            self._cost[soft_cost] = _pool_mean(fine, self.block)
        return self._cost[soft_cost]

    def _route(self, grid: NavGrid, start: np.ndarray, node: int) -> np.ndarray | None:
        assert self._lattice is not None
        paths = shortest_paths(grid, start, self._lattice)
        if not np.isfinite(paths.dist[node]):
            return None
        pts = paths.path_m(node)
        return pts if len(pts) else np.zeros((0, 2))

    def path(self, start_m: np.ndarray, goal_m: np.ndarray, cells: np.ndarray, hard: np.ndarray,
             masks: AgentMasks, z_version: int) -> np.ndarray | None:
        """Waypoints from start to goal (start excluded), or None when no path is known."""
        c = self.ctx
        grid = NavGrid.from_map(cells, c.cell_m, self.block, c.inflate_cells)
        if self._lattice is None or self._lattice.shape != grid.shape:
            self._lattice = Lattice(grid.shape)
        start = np.asarray(start_m, dtype=float).reshape(2)
        goal = np.asarray(goal_m, dtype=float).reshape(1, 2)
        lead: list[np.ndarray] = []
        if grid.blocked[grid.node_of(start)]:  # next to an obstacle: first step out of it
            escape = escape_point(start, grid, cells == OCCUPIED, hard, c.cell_m)
            if escape is None:
                return None
            lead = [escape]
            start = escape
        row, col = grid.node_of(goal[0])
        if grid.blocked[row, col]:
            return None
        node = row * grid.shape[1] + col
        self.last_trapped = False
        if masks.z.any():
            grid.extra_cost = self.block_cost(masks, z_version, self.costs[0])
        pts = self._route(grid, start, node)
        if pts is None:
            return None
        length = _length(np.vstack([start, pts, goal]))
        straight = float(np.hypot(*(goal[0] - start)))
        if masks.z.any() and length > self.trap_factor * straight + self.trap_slack_m:
            grid.extra_cost = None
            free = self._route(grid, start, node)
            shortest = _length(np.vstack([start, *([free] if free is not None else []), goal]))
            if length > self.trap_factor * shortest + self.trap_slack_m:
                grid.extra_cost = self.block_cost(masks, z_version, self.costs[1])
                trapped = self._route(grid, start, node)
                if trapped is not None:
                    pts, self.last_trapped = trapped, True
        route = np.vstack([simplify_path(pts), goal]) if len(pts) else goal
        pulled = string_pull(start, route, hard | masks.z, c.cell_m)
        return np.vstack([*lead, pulled]) if lead else pulled


def _length(points: np.ndarray) -> float:
    return float(np.hypot(*np.diff(points, axis=0).T).sum()) if len(points) > 1 else 0.0


def escape_point(start_m: np.ndarray, grid: NavGrid, occupied: np.ndarray, hard: np.ndarray,
                 cell_m: float, radius_cells: int = 16) -> np.ndarray | None:
    """The nearest cell centre, within ``radius_cells``, that lies in an unblocked planning
    block, is clear of the inflated obstacles and is reachable on a straight line that touches
    no obstacle cell: where a robot standing against an obstacle steps to before planning."""
    row, col = xy_to_cell(start_m, cell_m)
    rows, cols = hard.shape
    r0, r1 = max(row - radius_cells, 0), min(row + radius_cells + 1, rows)
    c0, c1 = max(col - radius_cells, 0), min(col + radius_cells + 1, cols)
    rr, cc = np.mgrid[r0:r1, c0:c1]
    ok = ~hard[r0:r1, c0:c1] & ~grid.blocked[rr // grid.block, cc // grid.block]
    cand = np.argwhere(ok)
    if len(cand) == 0:
        return None
    pts = np.stack([(cand[:, 1] + c0 + 0.5) * cell_m, (cand[:, 0] + r0 + 0.5) * cell_m], axis=1)
    order = np.argsort(np.hypot(*(pts - start_m).T), kind="stable")
    for k in order[:200]:
        if not segment_blocked_m(start_m, pts[k], occupied, cell_m):
            return pts[k]
    return None


def string_pull(start_m: np.ndarray, pts: np.ndarray, avoid: np.ndarray,
                cell_m: float) -> np.ndarray:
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


# --- the world's boundary as far as the robot has seen it --------------------------------------


def known_sides(known: np.ndarray) -> tuple[bool, bool, bool, bool]:
    """(south, north, west, east): whether any cell of that edge of the grid is known.

    The paper's environment is bounded ("boundaries can be detected when encountered") by
    straight walls; a robot that has sensed a piece of one knows the line it lies on, so from
    then on everything beyond that line is outside the world. Sides never sensed stay unknown.
    """
    return (bool(known[0, :].any()), bool(known[-1, :].any()),
            bool(known[:, 0].any()), bool(known[:, -1].any()))


def sides_of(cells: np.ndarray) -> tuple[bool, bool, bool, bool]:
    """``known_sides`` of a map (uint8 cells), reading only its four edges."""
    return (bool((cells[0, :] != UNKNOWN).any()), bool((cells[-1, :] != UNKNOWN).any()),
            bool((cells[:, 0] != UNKNOWN).any()), bool((cells[:, -1] != UNKNOWN).any()))


def side_known_mask(known: np.ndarray, extent_known: bool = False) -> np.ndarray:
    """``known`` with every edge cell of a known side set (for ``regions``' outside rule).

    ``extent_known``: all four sides count as sensed (robots told the world's rectangle).
    """
    south, north, west, east = (True,) * 4 if extent_known else known_sides(known)
    if not (south or north or west or east):
        return known
    out = known.copy()
    if south:
        out[0, :] = True
    if north:
        out[-1, :] = True
    if west:
        out[:, 0] = True
    if east:
        out[:, -1] = True
    return out


def open_share(region: Region, cells: np.ndarray, cell_m: float,
               sides: tuple[bool, bool, bool, bool]) -> float:
    """Share of the region's area still worth covering: unknown cells in the grid, plus the
    parts outside the grid beyond sides the robot has not sensed (it cannot know they are
    outside). Known cells, and whatever lies beyond a known side, are not."""
    south, north, west, east = sides
    width_m, height_m = cells.shape[1] * cell_m, cells.shape[0] * cell_m
    xs = [(region.x_m, min(region.x2_m, 0.0), west), (max(region.x_m, 0.0),
          min(region.x2_m, width_m), None), (max(region.x_m, width_m), region.x2_m, east)]
    ys = [(region.y_m, min(region.y2_m, 0.0), south), (max(region.y_m, 0.0),
          min(region.y2_m, height_m), None), (max(region.y_m, height_m), region.y2_m, north)]
    open_m2 = 0.0
    for x0, x1, xside in xs:
        for y0, y1, yside in ys:
            if x1 <= x0 or y1 <= y0 or (xside is None and yside is None):
                continue
            if not xside and not yside:  # beyond unknown sides only (None counts as inside)
                open_m2 += (x1 - x0) * (y1 - y0)
    inside = Region(max(region.x_m, 0.0), max(region.y_m, 0.0),
                    max(min(region.x2_m, width_m) - max(region.x_m, 0.0), 1e-9),
                    max(min(region.y2_m, height_m) - max(region.y_m, 0.0), 1e-9))
    mask = inside.mask(cells.shape, cell_m)
    open_m2 += float(np.count_nonzero(cells[mask] == UNKNOWN)) * cell_m**2
    return open_m2 / region.area_m2
