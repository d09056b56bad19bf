"""Robots keep apart: a velocity filter between the follower and the wheels (no physics engine).

The planners see walls and obstacles but not the other robots: the lidar's rays pass above the
robots' bodies, and on the grid backend robots share cells as in the paper's gridworld. Without
this filter two wheeled robots whose paths cross simply collide, and a robot standing in a
meeting is shoved by those that drive into it (world2, 8 PRS robots, seed 0: robots touched
another robot in 13 % of their steps, and a robot frozen in a meeting was pushed 3.5 cm).

Each control step, every robot that is to drive forward checks its command against the others
in the manner of the dynamic window approach (Fox, Burgard and Thrun, "The dynamic window
approach to collision avoidance", IEEE RAM 1997): candidate (v, ω) pairs round the follower's
command are rolled out as exact unicycle arcs, and the cheapest safe one is driven. Safe: no
centre distance falls below ``touch_m`` (two radii and a contact margin; a pair already closer
may not close further) — over ``horizon_s`` against a robot that drives, over the
``safety_horizon_s`` it takes to stop against one that stands. Cost: slowing down, steering
away from the command (a right turn a little less than a left one, so robots meeting head on
both swerve right), and coming within ``keep_apart_m`` of another over ``horizon_s``.

Robots decide one after another, the longest held up first; each checks against the commands
already chosen and against the undecided standing where they are. Every pair is so checked by
its later robot against the earlier one's real command: the team stays apart, and no two
robots freeze because each expects the other to drive into it (seen with 1 s checks against
the wanted commands: two frontier robots with one goal stood face to face for 20 steps).

A robot with no safe candidate turns right in place (always safe) and then steps aside,
straight on at ``sidestep_mps`` for ``sidestep_steps`` steps, before its follower takes over
again: the follower would steer it straight back at a robot standing on its path, and turning
alone left it rocking to and fro on the spot (world2, 8 PRS robots, seed 0: 22 steps after a
rendezvous). Measured on world1-3, 8 robots, seeds 0 and 1, every strategy: robots touched
(centre distance < 2 r + 5 mm) in 4 of 100,224 robot-steps, against 7,667 without the filter
(``benchmarks/robot_contacts.py``).

Neighbours come from all pairs below ``KD_TREE_MIN_ROBOTS`` robots and from a k-d tree
(``scipy.spatial.cKDTree``) above, so a step costs O(N log N + E), not N².
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

KD_TREE_MIN_ROBOTS = 16
"""From this many robots on, neighbour pairs come from a k-d tree rather than all pairs."""


@dataclass(frozen=True)
class AvoidanceParams:
    """Limits of the filter (metres, seconds, radians)."""

    touch_m: float  # centre distance never entered: two radii and a contact margin
    keep_apart_m: float  # centre distance kept when it costs little: two radii and a clearance
    max_speed_mps: float
    max_turn_rps: float
    dt_s: float
    horizon_s: float = 1.0  # crowding is costed over this look-ahead
    safety_horizon_s: float = 0.3  # touch_m is enforced over this one: a robot stops in a step
    speed_fractions: tuple[float, ...] = (1.0, 0.6, 0.3)  # of the command; stopping is not one
    turn_offsets: tuple[float, ...] = (0.0, -0.5, 0.5, -1.0, 1.0)  # × max_turn_rps
    slow_cost: float = 2.0  # per unit of speed fraction given up
    turn_cost: float = 1.0  # per max_turn_rps of steering away from the command
    left_cost: float = 0.1  # steering left rather than right
    crowd_cost: float = 2.0  # at touch_m; falls linearly to 0 at keep_apart_m
    sidestep_mps: float = 0.15  # a held robot, once turned right, drives on straight ...
    sidestep_steps: int = 4  # ... for this many steps, unless held again

    @property
    def reach_m(self) -> float:
        """Centre distance beyond which two robots cannot come within ``keep_apart_m``."""
        return self.keep_apart_m + 2.0 * self.max_speed_mps * self.horizon_s


def unicycle_rollout(
    pose: np.ndarray, v_mps: np.ndarray, omega_rps: np.ndarray, times_s: np.ndarray
) -> np.ndarray:
    """(C, K, 2) positions of a unicycle at ``pose`` driving each (v, ω) for each time.

    Exact arcs, as chords: after t the unicycle is v t sinc(ω t / 2) away in the direction
    θ0 + ω t / 2 (the same as x0 + v/ω (sin(θ0 + ωt) − sin θ0), y0 − v/ω (cos(θ0 + ωt) −
    cos θ0), and the straight line where ω = 0, without a branch).
    """
    v = np.asarray(v_mps, dtype=float)[:, None]
    half = 0.5 * np.asarray(omega_rps, dtype=float)[:, None] * times_s
    sinc = np.divide(np.sin(half), half, out=np.ones_like(half), where=half != 0.0)
    reach = v * times_s * sinc
    heading = pose[2] + half
    out = np.empty(reach.shape + (2,))
    out[..., 0] = pose[0] + reach * np.cos(heading)
    out[..., 1] = pose[1] + reach * np.sin(heading)
    return out


def neighbour_lists(
    positions_m: np.ndarray,
    reach_m: float,
    all_pairs: tuple[np.ndarray, np.ndarray] | None = None,
) -> list[list[int]]:
    """For every robot, the others within ``reach_m`` (centre distance).

    ``all_pairs``: ``np.triu_indices(n, 1)``, when the caller keeps it (it costs more than the
    distances for a few robots).
    """
    n = len(positions_m)
    out: list[list[int]] = [[] for _ in range(n)]
    if n < 2:
        return out
    if n < KD_TREE_MIN_ROBOTS:
        if all_pairs is not None and len(all_pairs[0]) == n * (n - 1) // 2:
            rows, cols = all_pairs
        else:
            rows, cols = np.triu_indices(n, 1)
        gap = positions_m[rows] - positions_m[cols]
        close = np.einsum("ij,ij->i", gap, gap) <= reach_m * reach_m
        if not close.any():
            return out  # most steps: nobody near anybody
        pairs = np.stack([rows[close], cols[close]], axis=1)
    else:
        from scipy.spatial import cKDTree  # lazy: only teams this large need it

        pairs = cKDTree(positions_m).query_pairs(reach_m, output_type="ndarray")
    for i, j in pairs.tolist():
        out[i].append(j)
        out[j].append(i)
    return out


class RobotAvoidance:
    """The filter and its state: how long each robot has been held up, what is left of its
    side step, and where the robots were at the last call (the speeds they drove)."""

    def __init__(self, n_robots: int, params: AvoidanceParams) -> None:
        self.params = params
        self.held_steps = np.zeros(n_robots, dtype=np.int64)
        self.sidestep_steps = np.zeros(n_robots, dtype=np.int64)  # left of the current sidestep
        self.prev_xy: np.ndarray | None = None  # positions at the last call: speeds driven
        steps = max(int(round(params.horizon_s / params.dt_s)), 1)
        self.times_s = params.dt_s * np.arange(1, steps + 1)
        self._safety_steps = min(max(int(round(params.safety_horizon_s / params.dt_s)), 1), steps)
        fractions = np.asarray(params.speed_fractions, dtype=float)
        offsets = np.asarray(params.turn_offsets, dtype=float)
        self._fractions = np.repeat(fractions, len(offsets))
        self._offsets = np.tile(offsets, len(fractions))
        self._all_pairs = np.triu_indices(n_robots, 1)

    def filter(self, poses: np.ndarray, commands: np.ndarray) -> np.ndarray:
        """(N, 2) commands to drive, from the follower's (N, 2) (v, ω) at ``poses`` (N, 3)."""
        p = self.params
        poses = np.asarray(poses, dtype=float)
        wanted = np.asarray(commands, dtype=float)
        out = wanted.copy()
        xy = poses[:, :2]
        neighbours = neighbour_lists(xy, p.reach_m, self._all_pairs)
        # the wheels take a few steps to reach a commanded speed: another robot is predicted at
        # the lesser of its command and the speed it drove last step (8 frontier robots,
        # world3, seed 0: a robot behind one that sped up from 0.15 m/s closed to 0.299 m)
        if self.prev_xy is None or len(self.prev_xy) != len(xy):
            speed_mps = np.full(len(xy), np.inf)
        else:
            speed_mps = np.hypot(*(xy - self.prev_xy).T) / p.dt_s
        self.prev_xy = xy.copy()
        if not any(neighbours):
            idle = (wanted[:, 0] == 0.0) & (wanted[:, 1] == 0.0)
            self.held_steps[idle] = self.sidestep_steps[idle] = 0  # no path: nothing held up
            return out  # nobody near anybody: every robot as its follower wants
        # robots decide one after another, the longest held first; each checks its candidates
        # against those already decided along their chosen commands and against the rest
        # standing where they are. Every pair is then checked by its later robot against the
        # earlier one's real command, so the team stays apart and no pair deadlocks by each
        # expecting the other to drive into it.
        order = np.argsort(-self.held_steps, kind="stable")
        k = len(self.times_s)
        paths = np.repeat(xy[:, None, :], k, axis=1)  # (N, K, 2): undecided robots stand
        driving = np.zeros(len(xy), dtype=bool)
        pred_speed = np.zeros(len(xy))  # the speed each decided robot is predicted at
        stale = np.zeros(len(xy), dtype=bool)  # decided to drive, prediction not rolled out yet
        horizon_s = float(self.times_s[-1])
        for i in order.tolist():
            near = neighbours[i]
            v_i, w_i = float(wanted[i, 0]), float(wanted[i, 1])
            if v_i == 0.0 and w_i == 0.0:
                self.held_steps[i] = self.sidestep_steps[i] = 0  # no path: nothing to hold up
                continue
            if not near:
                continue  # nobody near: as the follower wants
            if self.sidestep_steps[i] > 0:  # held, turned right: now step aside
                self.sidestep_steps[i] -= 1
                v_i, w_i = p.sidestep_mps, 0.0
            if v_i > 0.0:
                gaps = np.hypot(*(xy[near] - xy[i]).T)
                if np.all(gaps - (v_i + pred_speed[near]) * horizon_s >= p.keep_apart_m):
                    # no arc of either can close the gap to keep_apart_m within the horizon
                    # (a chord is no longer than its arc): the command is the free choice
                    chosen: tuple[float, float] | None = (v_i, w_i)
                else:
                    for j in (j for j in near if stale[j]):
                        paths[j] = unicycle_rollout(
                            poses[j], pred_speed[j : j + 1], out[j : j + 1, 1], self.times_s
                        )[0]
                        stale[j] = False
                    chosen = self._choose(poses[i], v_i, w_i, xy[near], paths[near], driving[near])
                if chosen is None:  # nothing safe moves: turn right in place (always safe)
                    self.held_steps[i] += 1
                    self.sidestep_steps[i] = p.sidestep_steps
                    out[i] = (0.0, -p.max_turn_rps)
                else:
                    self.held_steps[i] = 0
                    out[i] = chosen
            if out[i, 0] != 0.0:  # those deciding later see this command
                driving[i] = True
                pred_speed[i] = min(float(out[i, 0]), float(speed_mps[i]))
                stale[i] = True
        return out

    def _choose(
        self,
        pose: np.ndarray,
        v_mps: float,
        omega_rps: float,
        others_xy: np.ndarray,
        others_paths: np.ndarray,
        others_driving: np.ndarray,
    ) -> tuple[float, float] | None:
        """The cheapest safe moving candidate, or None (see the module docstring).

        ``others_paths`` (M, K, 2): the others' predicted positions at ``times_s``. The
        follower's own command (candidate 0) costs nothing when it keeps clear of
        ``keep_apart_m``, so it is then taken at once.
        """
        p = self.params
        fractions = self._fractions
        v = v_mps * fractions  # v_mps > 0: every candidate moves
        w = np.clip(omega_rps + p.max_turn_rps * self._offsets, -p.max_turn_rps, p.max_turn_rps)
        dist_k = self._distances(pose, v, w, others_paths)  # (C, M, K)
        dist = dist_k.min(axis=2)  # (C, M)
        if dist[0].min() >= p.keep_apart_m:
            return v_mps, omega_rps
        now = np.hypot(*(others_xy - pose[:2]).T)  # (M,)
        allowed = np.where(now >= p.touch_m, p.touch_m, now - 1e-3)  # closer: no closer
        # clear of a driving robot over the whole horizon, of a standing one over the next steps
        near_now = np.where(
            others_driving[None, :], dist, dist_k[:, :, : self._safety_steps].min(axis=2)
        )
        safe = np.all(near_now >= allowed[None, :], axis=1)
        if not safe.any():
            return None
        crowding = np.clip((p.keep_apart_m - dist) / (p.keep_apart_m - p.touch_m), 0.0, 1.0)
        cost = (
            p.slow_cost * (1.0 - fractions)
            + p.turn_cost * np.abs(w - omega_rps) / p.max_turn_rps
            + p.left_cost * (w > omega_rps)
            + p.crowd_cost * crowding.max(axis=1)
        )
        cost[~safe] = np.inf
        k = int(np.argmin(cost))
        return float(v[k]), float(w[k])

    def _distances(
        self, pose: np.ndarray, v_mps: np.ndarray, omega_rps: np.ndarray, others_paths: np.ndarray
    ) -> np.ndarray:
        """(C, M, K) centre distances between candidate arcs and the others' predictions."""
        mine = unicycle_rollout(pose, v_mps, omega_rps, self.times_s)  # (C, K, 2)
        gap = mine[:, None, :, :] - others_paths[None, :, :, :]
        return np.hypot(gap[..., 0], gap[..., 1])
