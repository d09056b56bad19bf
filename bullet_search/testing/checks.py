"""The conformance kit's rules, checked on a run's snapshots (``testing/conformance.py`` lists
them and runs them: ``check_strategy``).

``StepChecker`` sees the snapshot after construction and after every step and raises
``ConformanceError`` naming the rule, the step and the robot; ``check_losses`` checks the loss
books of a finished run. ``TOLERANCES`` holds each backend's stated slack.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely
from shapely.geometry import LineString, Point

from bullet_search.metrics.budget import max_area_cells
from bullet_search.simulation.snapshot import StepSnapshot
from bullet_search.strategies.base import FollowPath, Idle
from bullet_search.world.geometry import obstacle_union


class ConformanceError(AssertionError):
    """A strategy broke a rule of the conformance kit."""


@dataclass(frozen=True)
class Tolerances:
    """Per-backend slack of the kit's checks (metres; sensed slack relative and in disks)."""

    frozen_step_m: float
    brake_m: float
    penetration_m: float
    sensed_rel: float
    sensed_disks: float
    point_bodies: bool = False  # kinematic point robots: every point of each move is checked
    still_steps: int = 5


TOLERANCES = {
    "grid": Tolerances(
        frozen_step_m=1e-6,
        brake_m=1e-6,
        penetration_m=0.0,
        sensed_rel=0.025,
        sensed_disks=0.0,
        point_bodies=True,
    ),
    "bullet": Tolerances(
        frozen_step_m=0.005, brake_m=0.03, penetration_m=0.01, sensed_rel=0.025, sensed_disks=0.5
    ),
}


def fail(rule: str, step: int, robot: int | None, detail: str) -> ConformanceError:
    who = "" if robot is None else f" robot {robot}"
    return ConformanceError(f"[{rule}] step {step}{who}: {detail}")


class StepChecker:
    """Per-step checks on the run's snapshots, after construction and after every step."""

    def __init__(self, snap: StepSnapshot, tol: Tolerances) -> None:
        self.snap = snap
        self.tol = tol
        self.backend = snap.config.backend
        w = snap.world
        self.width_m, self.height_m, self.cell_m = w.width_m, w.height_m, w.cell_m
        self.obstacles = obstacle_union(w)
        shapely.prepare(self.obstacles)
        self.radius_m = snap.config.robot_radius_m
        self.r_cells = snap.config.sensing_range_cells
        self.gamma = snap.config.motion_scale
        n = snap.n_robots
        self.prev_pose = snap.poses.copy()
        self.frozen_next = list(snap.frozen)
        self.was_frozen = [False] * n
        self.frozen_from = snap.poses[:, :2].copy()  # where each frozen stretch began
        self.prev_meeting_count = [0] * n
        self.callbacks = 0
        self.frozen_robot_steps = 0
        self.follow = 0
        self.idle = 0
        self.max_ratio = 0.0
        self.still = [0] * n
        self.max_still = 0
        self.min_gap_m = math.inf  # closest two robot centres seen (bodies, not points)
        self.on_spot = [0] * n  # steps with a path and without moving, turning or not
        self.max_on_spot = 0
        # a robot with a path may stay on the spot for a half turn, plus ``still_steps``
        cfg = snap.config
        self.on_spot_limit = math.ceil(math.pi / (cfg.max_turn_rps * cfg.dt_s)) + tol.still_steps
        self.check_state(0)

    # --- actions ------------------------------------------------------------------------------
    def check_actions(self, step: int) -> None:
        actions = self.snap.actions
        n = self.snap.n_robots
        if sorted(actions) != list(range(n)):
            raise fail(
                "actions", step, None, f"actions for robots {sorted(actions)}, need 0..{n - 1}"
            )
        for i in range(n):
            a = actions[i]
            if type(a) not in (Idle, FollowPath):
                raise fail("actions", step, i, f"action {a!r} is neither Idle nor FollowPath")
            if isinstance(a, Idle):
                self.idle += 1
                continue
            self.follow += 1
            wp = a.waypoints_m
            if not isinstance(wp, np.ndarray) or wp.ndim != 2 or wp.shape[1] != 2 or len(wp) == 0:
                raise fail(
                    "actions",
                    step,
                    i,
                    f"waypoints must be a non-empty (k, 2) array, "
                    f"got {getattr(wp, 'shape', type(wp))}",
                )
            if not np.all(np.isfinite(wp)):
                raise fail("actions", step, i, "waypoints are not finite")
            outside = (
                (wp[:, 0] < 0)
                | (wp[:, 0] > self.width_m)
                | (wp[:, 1] < 0)
                | (wp[:, 1] > self.height_m)
            )
            if outside.any():
                raise fail(
                    "actions", step, i, f"waypoint {wp[outside][0].tolist()} outside the world"
                )

    # --- meetings -----------------------------------------------------------------------------
    def check_frozen(self, step: int, poses: np.ndarray) -> None:
        snap = self.snap
        for i, frozen in enumerate(self.frozen_next):
            meeting_count = snap.breakdown[i].get("meeting", 0)
            if not frozen:
                if meeting_count != self.prev_meeting_count[i]:
                    raise fail("meeting", step, i, "counted as meeting time while not frozen")
                self.was_frozen[i] = False
                continue
            self.frozen_robot_steps += 1
            a = snap.actions[i]
            if not (isinstance(a, Idle) and a.interrupted):
                raise fail("meeting", step, i, f"frozen in a meeting but commanded {a!r}")
            if meeting_count != self.prev_meeting_count[i] + 1:
                raise fail("meeting", step, i, "a frozen step was not counted as meeting time")
            if not snap.interrupted_series[step + 1, i]:
                raise fail("meeting", step, i, "a frozen step is not flagged interrupted")
            if not self.was_frozen[i]:
                self.frozen_from[i] = self.prev_pose[i, :2]
            moved = float(np.hypot(*(poses[i, :2] - self.prev_pose[i, :2])))
            limit = self.tol.frozen_step_m if self.was_frozen[i] else self.tol.brake_m
            if moved > limit:
                raise fail(
                    "meeting", step, i, f"moved {moved:.6f} m while frozen (limit {limit} m)"
                )
            drift = float(np.hypot(*(poses[i, :2] - self.frozen_from[i])))
            if drift > self.tol.brake_m:
                raise fail(
                    "meeting",
                    step,
                    i,
                    f"moved {drift:.6f} m since it froze (limit {self.tol.brake_m} m)",
                )
            self.was_frozen[i] = True
        self.prev_meeting_count = [b.get("meeting", 0) for b in snap.breakdown]

    # --- progress -----------------------------------------------------------------------------
    def check_progress(self, step: int, poses: np.ndarray) -> None:
        snap = self.snap
        cfg = snap.config
        move_limit_m = 0.05 * self.gamma * self.cell_m
        turn_limit = 0.5 * cfg.max_turn_rps * cfg.dt_s
        for i in range(snap.n_robots):
            a = snap.actions[i]
            moved = float(np.hypot(*(poses[i, :2] - self.prev_pose[i, :2])))
            turn = abs((poses[i, 2] - self.prev_pose[i, 2] + math.pi) % (2 * math.pi) - math.pi)
            # an interrupted FollowPath (e.g. PRS driving back to the rendezvous point) has a
            # goal too: a robot stuck on its way there must not hide in the interrupted time
            has_goal = isinstance(a, FollowPath)
            if has_goal and moved < move_limit_m and turn < turn_limit:
                self.still[i] += 1
            else:
                self.still[i] = 0
            self.max_still = max(self.max_still, self.still[i])
            if self.still[i] > self.tol.still_steps:
                raise fail(
                    "progress",
                    step,
                    i,
                    f"stood still {self.still[i]} steps at {poses[i, :2].round(3).tolist()} "
                    f"while commanded a path (limit {self.tol.still_steps})",
                )
            self.on_spot[i] = self.on_spot[i] + 1 if has_goal and moved < move_limit_m else 0
            self.max_on_spot = max(self.max_on_spot, self.on_spot[i])
            if self.on_spot[i] > self.on_spot_limit:
                raise fail(
                    "progress",
                    step,
                    i,
                    f"stayed on the spot {self.on_spot[i]} steps at "
                    f"{poses[i, :2].round(3).tolist()} while commanded a path, turning or not "
                    f"(limit {self.on_spot_limit}: a half turn plus {self.tol.still_steps})",
                )

    # --- invariants ---------------------------------------------------------------------------
    def _cell_free(self, xy: np.ndarray) -> bool:
        truth = self.snap.truth_occupied
        rows, cols = truth.shape
        col, row = int(math.floor(xy[0] / self.cell_m)), int(math.floor(xy[1] / self.cell_m))
        return 0 <= row < rows and 0 <= col < cols and not truth[row, col]

    def check_bodies(self, step: int, poses: np.ndarray) -> None:
        for i, pose in enumerate(poses):
            xy = pose[:2]
            if not np.all(np.isfinite(pose)):
                raise fail("world", step, i, f"pose {pose.tolist()} is not finite")
            if self.tol.point_bodies:
                prev = self.prev_pose[i, :2]
                n_sub = max(2, int(math.ceil(np.hypot(*(xy - prev)) / (0.25 * self.cell_m))) + 1)
                for s in np.linspace(0.0, 1.0, n_sub):
                    p = prev + s * (xy - prev)
                    if not self._cell_free(p):
                        raise fail(
                            "world",
                            step,
                            i,
                            f"at/through {p.tolist()}: outside the world or in an obstacle",
                        )
                continue
            slack = self.tol.penetration_m
            r = self.radius_m - slack
            if (
                xy[0] - r < 0
                or xy[1] - r < 0
                or xy[0] + r > self.width_m
                or xy[1] + r > self.height_m
            ):
                raise fail("world", step, i, f"body at {xy.tolist()} leaves the world")
            move = LineString([self.prev_pose[i, :2], xy]) if step > 0 else Point(xy)
            if move.length == 0:
                move = Point(xy)
            clearance = float(self.obstacles.distance(move)) if not self.obstacles.is_empty else 1e9
            if clearance < r:
                raise fail(
                    "world",
                    step,
                    i,
                    f"body passes {clearance:.4f} m from an obstacle (radius "
                    f"{self.radius_m} m, slack {slack} m)",
                )
        if not self.tol.point_bodies and len(poses) > 1:
            self.check_apart(step, poses)

    def check_apart(self, step: int, poses: np.ndarray) -> None:
        """Bodies do not overlap: centres at least two radii apart, less the contact slop of
        both (robots that drive into one another, or a backend that lets them pass)."""
        xy = poses[:, :2]
        gap = np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1))
        np.fill_diagonal(gap, np.inf)
        i, j = np.unravel_index(int(np.argmin(gap)), gap.shape)
        closest = float(gap[i, j])
        self.min_gap_m = min(self.min_gap_m, closest)
        limit = 2.0 * (self.radius_m - self.tol.penetration_m)
        if closest < limit:
            lo, hi = sorted((int(i), int(j)))
            raise fail(
                "world",
                step,
                lo,
                f"body overlaps robot {hi}'s: centres {closest:.4f} m apart (radius "
                f"{self.radius_m} m, slack {self.tol.penetration_m} m each)",
            )

    def check_state(self, step: int) -> None:
        snap = self.snap
        poses = snap.poses
        self.check_bodies(step, poses)
        r = self.r_cells
        bound = (
            max_area_cells(r, self.gamma, step) * (1.0 + self.tol.sensed_rel)
            + self.tol.sensed_disks * math.pi * r * r
        )
        sensed = snap.sensed_cells
        self.max_ratio = max(self.max_ratio, float(sensed.max()) / bound)
        worst = int(np.argmax(sensed))
        if sensed[worst] > bound:
            raise fail(
                "sensed",
                step,
                worst,
                f"sensed {int(sensed[worst])} cells > bound {bound:.0f} (A(t) = "
                f"{max_area_cells(r, self.gamma, step)})",
            )
        union = snap.union_cells
        if union > snap.free_cells:
            raise fail("union", step, None, f"union {union} > free cells {snap.free_cells}")
        if int(snap.coverage_cells.sum()) != union:
            raise fail("union", step, None, "coverage credits do not add up to the union")
        if np.any(snap.coverage_cells > sensed):
            raise fail("union", step, None, "a robot is credited more cells than it sensed")

    def after_step(self, t: int, total: int, snap: StepSnapshot) -> None:
        """``on_step`` callback with the run's snapshot: the step with index t - 1 has just run."""
        self.snap = snap
        step = t - 1
        self.callbacks += 1
        if t != snap.step or total != snap.steps_total:
            raise fail(
                "loop",
                step,
                None,
                f"progress {t}/{total} but the simulation is at {snap.step}/{snap.steps_total}",
            )
        poses = snap.poses
        self.check_actions(step)
        self.check_frozen(step, poses)
        self.check_progress(step, poses)
        self.check_state(t)
        self.prev_pose = poses.copy()
        self.frozen_next = list(snap.frozen)


SIGNED_BUCKETS = ("shadow", "slack")


def check_losses(result_dict: dict[str, Any], step: int) -> None:
    """Rule 6: every robot's loss buckets add up to A(τ) and agree with its metrics."""
    area = result_dict["area_max_cells"]
    for robot in result_dict["robots"]:
        i = robot["id"]
        cells = robot["losses"]["cells"]
        total = sum(cells.values())
        if abs(total - area) > 1e-6 * max(1, len(cells)):
            raise fail("losses", step, i, f"buckets add up to {total}, A(tau) = {area}")
        if cells["covered"] != robot["coverage_cells"]:
            raise fail("losses", step, i, "covered differs from the robot's coverage")
        if cells["covered"] + cells["obstacle"] != robot["explored_cells"]:
            raise fail("losses", step, i, "covered + obstacle differs from explored")
        negative = [k for k, v in cells.items() if k not in SIGNED_BUCKETS and v < -1e-6]
        if negative:
            raise fail("losses", step, i, f"negative buckets {negative}: {cells}")
