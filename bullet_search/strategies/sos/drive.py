"""Driving an SOS robot through a region's zigzag (or a margin strip's), one step at a time.

Away from the region (farther than r from it, with hysteresis) the robot *travels* to the
pattern's next point on the soft-aware path of ``travel.Navigator`` (Distance Bug round
obstacles and B = C U Z, crossed only when trapped); near it, it follows the coverer's lane
runs and detours (``coverer.SOSCoverer``), clipped into the world's inset band. A robot inside
the clearance of an obstacle (bullet) first steps out of it.
"""

from __future__ import annotations

import math

import numpy as np

from bullet_search.navigation.cell_walks import polyline_blocked_m
from bullet_search.strategies.base import Action, FollowPath, Idle, RobotView, StrategyContext
from bullet_search.strategies.sos.coverer import SOSCoverer
from bullet_search.strategies.sos.planning import AgentMasks, clip_to_world
from bullet_search.strategies.sos.travel import Navigator


class PatternDriver:
    """The next path through a coverer's pattern (module docstring); shares the agent's
    navigator and masks."""

    def __init__(
        self, ctx: StrategyContext, nav: Navigator, masks: AgentMasks, inset_m: float
    ) -> None:
        self.ctx = ctx
        self.nav = nav
        self.masks = masks
        self.inset_m = inset_m

    def path(
        self,
        view: RobotView,
        cov: SOSCoverer,
        sides: tuple[bool, bool, bool, bool],
        extent: tuple[bool, bool, bool, bool] | None = None,
    ) -> Action | None:
        """The zigzag's next path; None when the pattern is finished.

        Away from the region (farther than r from it) the robot travels to the pattern's next
        point on a soft-aware path; near it, it follows the coverer's lane runs and detours.
        ``sides``: the world's sides sensed; ``extent``: those the robot plans with (lane
        points are clipped into the world along these only; default ``sides``).
        """
        extent = sides if extent is None else extent
        pos = view.xy_m
        cov.use(view.map.cells, view.map.obstacle_revision, sides, pos)
        reach = cov.reach_tol_m
        escape = self.nav.step_out(view)
        if escape is not None:  # inside the clearance of an obstacle: out of it first
            return FollowPath(escape.reshape(1, 2))
        # hysteresis: switch to the coverer within r/2 of the region, back beyond 2r
        gap = cov.region.distance_to_m(pos)
        if gap <= self.ctx.r_m / 2.0:
            cov.near = True
        elif gap > 2.0 * self.ctx.r_m:
            cov.near = False
        away = not cov.near
        for _ in range(64):
            if away:
                target = cov.next_target(pos, view.map.cells)
                if target is None:
                    return None
                waypoints = self.nav.follow(view, target)
                if waypoints is not None:
                    return FollowPath(waypoints)
                cov.skip_current()  # no path known to that point
                continue
            self.nav.forget_goal()
            path = cov.next_path(pos, view.map.cells)
            if path is None:
                return None
            clipped = clip_to_world(
                path, self.ctx.grid_shape, self.ctx.cell_m, self.inset_m, extent
            )
            # a lane point beyond the inset band cannot be reached: the clipped one stands in
            if math.dist(clipped[0], pos) <= reach and math.dist(path[0], pos) > reach:
                cov.skip_current()
                continue
            # a detour planned round an obstacle through cells beyond the world's edge (edges
            # not yet sensed), once clipped into the world, runs through that obstacle: the
            # robot would push against it until stuck_steps (seen: world1, N = 2, seed 0, an
            # obstacle touching the south edge held a robot still for 47 % of tau)
            if not _allclose(clipped, path) and polyline_blocked_m(
                clipped,
                self.masks.hard(view.map.cells, view.map.obstacle_revision),
                self.ctx.cell_m,
            ):
                cov.skip_current()
                continue
            return FollowPath(clipped)
        return Idle()


def _allclose(a: np.ndarray, b: np.ndarray) -> bool:
    """``np.allclose(a, b)`` for two small (k, 2) arrays of finite floats, on Python floats:
    ``|a - b| <= 1e-8 + 1e-5 |b|`` everywhere (numpy's default tolerances and formula; the
    numpy call, measured slow here for its generality, would run on every coverer step;
    benchmarks/results-timings.md)."""
    if a.shape != b.shape:
        return bool(np.allclose(a, b))
    return all(
        abs(x - y) <= 1e-8 + 1e-5 * abs(y)
        for x, y in zip(a.ravel().tolist(), b.ravel().tolist(), strict=True)
    )
