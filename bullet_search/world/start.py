"""Start poses: robots begin close together in the world's start area (worlds/README.md).

The start area holds a square lattice with spacing ``START_SPACING_M`` (0.45 m between robot
centres), centred in the area and kept ``START_MARGIN_M`` (0.2 m) inside its border. ``n``
robots take the ``n`` lattice points nearest the area's centre (ties: lower y, then lower x),
so a small team starts as a tight cluster. Each robot faces away from the area's centre (a
robot exactly at the centre faces +x), so that robots which start together do not all leave in
the same direction; the layout is deterministic, the same for every run and both backends.

A world with a ``start_zone`` moves the whole start area per run: with the run's generator its
centre is drawn uniformly in the zone first (the paper's robots "start from random locations in
close proximity to each other"), then the lattice is laid out there as above.
"""

from __future__ import annotations

import math

import numpy as np

from bullet_search.errors import InputError
from bullet_search.world.model import World
from bullet_search.world.robot import START_MARGIN_M, START_SPACING_M

START_JITTER_M = 0.05


def _lattice_count(side_m: float) -> int:
    """Lattice points along one side: as many as fit with the margin at both ends."""
    usable_m = side_m - 2.0 * START_MARGIN_M
    if usable_m < -1e-9:
        return 0
    return int(math.floor(usable_m / START_SPACING_M + 1e-9)) + 1


def _central_indices(count: int, n: int) -> np.ndarray:
    """The lattice indices along one side that can hold one of the ``n`` points nearest the
    centre: those within ``n // 2 + 1`` steps of it (along one axis alone there are already
    ``n`` points that close), so a start area of a kilometre costs what one of metres does."""
    half = (count - 1) / 2.0
    reach = n // 2 + 1
    low, high = max(0, math.floor(half - reach)), min(count - 1, math.ceil(half + reach))
    return np.arange(low, high + 1)


def start_capacity(world: World) -> int:
    """How many robots the start area holds."""
    sx, sy = world.start_area.size_m
    return _lattice_count(sx) * _lattice_count(sy)


def start_poses(world: World, n: int, rng: np.random.Generator | None = None) -> np.ndarray:
    """``(n, 3)`` array of start poses ``x, y, yaw`` (metres, radians) for ``n`` robots.

    The robots take the ``n`` lattice points nearest the centre: they start "in the same
    vicinity" (the paper), neighbours 0.45 m apart, so a team starts within communication range
    of each other. Without ``rng`` they face outward (below). With the run's generator (what a
    run uses, so that seeds give different runs, as the paper's 50 runs per world) each is
    jittered by up to ``START_JITTER_M`` in x and y (centres stay >= 0.35 m apart, bodies
    0.3 m wide) and its heading is uniform in [-pi, pi).
    """
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise InputError(f"--robots {n}: need at least 1 robot")
    sx, sy = world.start_area.size_m
    nx, ny = _lattice_count(sx), _lattice_count(sy)
    if n > nx * ny:
        raise InputError(
            f"--robots {n}: the start area of {world.name} holds at most {nx * ny} robots"
        )
    cx, cy = world.start_area.center_m
    if world.start_zone is not None and rng is not None:
        x0, y0, x1, y1 = world.start_zone.bounds_m
        cx, cy = float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1))
    xs = cx + (_central_indices(nx, n) - (nx - 1) / 2.0) * START_SPACING_M
    ys = cy + (_central_indices(ny, n) - (ny - 1) / 2.0) * START_SPACING_M
    grid_x, grid_y = np.meshgrid(xs, ys)  # row-major: y outer, x inner
    points = np.column_stack([grid_x.ravel(), grid_y.ravel()])
    distance = np.hypot(points[:, 0] - cx, points[:, 1] - cy)
    order = np.lexsort((points[:, 0], points[:, 1], np.round(distance, 9)))
    chosen = points[order[:n]]
    if rng is not None:
        chosen = chosen + rng.uniform(-START_JITTER_M, START_JITTER_M, size=(n, 2))
        return np.column_stack([chosen, rng.uniform(-np.pi, np.pi, size=n)])
    dx, dy = chosen[:, 0] - cx, chosen[:, 1] - cy
    at_centre = np.hypot(dx, dy) < 1e-9
    yaw = np.where(at_centre, 0.0, np.arctan2(dy, dx))
    return np.column_stack([chosen, yaw])
