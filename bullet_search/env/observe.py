"""What each robot is told after every step: its observation and its infos (docs/env.md).

``Observer`` follows one episode's ``Simulation``: the meetings held (for the ``meeting``
entries), each robot's map crop (pooled maps kept current, ``bullet_search.env.crops``),
and builds the observation dicts of ``bullet_search.env.spaces`` and the per-robot
result.json entries of the infos.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from bullet_search.env.crops import PooledMap, covered_crop, paste, refresh_near_many
from bullet_search.env.options import EnvOptions
from bullet_search.env.spaces import pose_values
from bullet_search.maps.cells import OCCUPIED
from bullet_search.simulation.loop import Simulation
from bullet_search.simulation.result import robot_metrics


class Observer:
    """Observations and infos of one episode (call ``after_step`` after every step)."""

    def __init__(
        self,
        sim: Simulation,
        options: EnvOptions,
        agent_index: dict[str, int],
        n_actions: int | None = None,
    ) -> None:
        self.sim = sim
        self.options = options
        self.agent_index = agent_index
        self.n_actions = n_actions  # heading mode with action_mask: the Discrete space's size
        self._masks: tuple[int, np.ndarray] | None = None  # (step, masks) made this step
        world = sim.world
        n = len(sim.robots)
        self.width_m, self.height_m = world.width_m, world.height_m
        self._grid = (world.rows, world.cols, world.cell_m)
        self.comm_range_m = sim.ctx.comm_range_m
        self._meeting_of: list[tuple[int, tuple[int, ...]] | None] = [None] * n
        self._seen_meetings = 0
        self._pooled: list[PooledMap] = []
        # (cells array, revision) each pooled map was built from; the array itself, not its id():
        # a freed array's id is reused by the next one, and a stale pool would go unnoticed
        self._pooled_of: list[tuple[np.ndarray | None, int]] = []
        scale = options.crop_scale
        if scale > 1:  # scale 1 crops come straight from the maps
            reach = int(math.ceil(sim.config.sensing_range_cells)) + 2  # what a step can change
            pad = options.crop_cells // 2 + 1  # crops are single slices
            self._pooled = [PooledMap(world.shape, scale, reach, pad) for _ in range(n)]
            self._pooled_of = [(None, -1)] * n
            self._refresh_pooled(set(range(n)))

    def after_step(self) -> None:
        """Take note of the step just simulated (meetings, changed maps)."""
        self._refresh_pooled(self._note_meetings())

    def _note_meetings(self) -> set[int]:
        """Record the meetings held in the last step; return their members."""
        coordinator = self.sim.coordinator
        met: set[int] = set()
        if coordinator is None:
            return met
        for meeting, _ in coordinator.meetings[self._seen_meetings :]:
            for i in meeting.members:
                self._meeting_of[i] = (int(meeting.step), tuple(int(j) for j in meeting.members))
                met.add(int(i))
        self._seen_meetings = len(coordinator.meetings)
        return met

    def _cell(self, pose: np.ndarray) -> tuple[int, int]:
        """(row, col) of a pose, as ``OccupancyMap.cell_of`` (clipped), without numpy calls."""
        rows, cols, cell_m = self._grid
        row = min(max(math.floor(float(pose[1]) / cell_m), 0), rows - 1)
        col = min(max(math.floor(float(pose[0]) / cell_m), 0), cols - 1)
        return row, col

    def _refresh_pooled(self, rebuild: set[int]) -> None:
        """Keep each robot's pooled map current: whole after a meeting, else near the robot."""
        if self.options.crop_scale == 1:
            return  # crops come straight from the maps
        near: list[tuple[PooledMap, np.ndarray, tuple[int, int]]] = []
        for robot in self.sim.robots:
            i, m = robot.robot_id, robot.map
            key = (m.cells, m.revision)
            if i in rebuild or key[0] is not self._pooled_of[i][0]:
                self._pooled[i].rebuild(m.cells)
            elif key[1] != self._pooled_of[i][1]:
                near.append((self._pooled[i], m.cells, self._cell(robot.pose)))
            self._pooled_of[i] = key
        if near:
            maps, cells, where = zip(*near, strict=True)
            refresh_near_many(list(maps), list(cells), list(where))

    def observations(self) -> dict[str, dict[str, np.ndarray]]:
        """Every robot's observation now (each entry a row of one array made per step)."""
        batch = self.arrays()
        return {
            agent: {key: array[i] for key, array in batch.items()}
            for agent, i in self.agent_index.items()
        }

    def arrays(self) -> dict[str, np.ndarray]:
        """The observations of all robots now, by key: one array each, a row per robot."""
        sim = self.sim
        opts = self.options
        t = sim.step_index
        n = len(sim.robots)
        scale, size = opts.crop_scale, opts.crop_cells
        channels = 2 if opts.covered_channel else 1
        maps = np.full((n, channels, size, size), OCCUPIED, dtype=np.uint8)
        poses = np.empty((n, 3), dtype=np.float32)
        meeting = np.zeros((n, n), dtype=np.int8)
        held = np.zeros((n, 1), dtype=np.int64)
        for i, robot in enumerate(sim.robots):
            row, col = self._cell(robot.pose)
            if scale == 1:
                paste(maps[i, 0], robot.map.cells, row - size // 2, col - size // 2)
            else:
                maps[i, 0] = self._pooled[i].crop(row, col, size)
            if opts.covered_channel:
                maps[i, 1] = covered_crop(sim.tracker.first_by, i, row, col, size, scale)
            poses[i] = pose_values(robot.pose, self.width_m, self.height_m)
            record = self._meeting_of[i]
            if record is not None and (robot.frozen(t) or record[0] == t):
                meeting[i, list(record[1])] = 1
                meeting[i, i] = 0
            held[i, 0] = max(robot.frozen_until_step - t, 0)
        near = self._neighbours()
        steps_left = np.full((n, 1), sim.steps_total - t, dtype=np.int64)
        time_left = np.full((n, 1), (sim.tau - t) / sim.tau, dtype=np.float32)
        out: dict[str, np.ndarray] = {
            "pose": poses,
            "steps_left": steps_left,
            "time_left": time_left,
            "map": maps,
            "meeting": meeting,
            "meeting_steps_left": held,
            "neighbours": near,
        }
        if self.n_actions is not None and self.options.observation == "dict":
            out["action_mask"] = self.action_masks(held[:, 0] > 0)
        return out

    def action_masks(self, frozen: np.ndarray | None = None) -> np.ndarray:
        """(N, n_actions) int8: 1 for the actions carried out (only "stay" while meeting).

        Made once per step: the observations' and the infos' masks are the same rows.
        """
        assert self.n_actions is not None
        sim = self.sim
        if self._masks is not None and self._masks[0] == sim.step_index:
            return self._masks[1]
        if frozen is None:
            frozen = np.array([r.frozen(sim.step_index) for r in sim.robots], dtype=bool)
        masks = np.ones((len(sim.robots), self.n_actions), dtype=np.int8)
        masks[frozen, :-1] = 0
        self._masks = (sim.step_index, masks)
        return masks

    def _neighbours(self) -> np.ndarray:
        """(N, N) int8: 1 for robots i != j within communication range (``proximity_graph``)."""
        robots = self.sim.robots
        n = len(robots)
        near = np.zeros((n, n), dtype=np.int8)
        r2 = self.comm_range_m**2
        xy = [(float(r.pose[0]), float(r.pose[1])) for r in robots]
        for i in range(n):
            for j in range(i + 1, n):
                dx, dy = xy[i][0] - xy[j][0], xy[i][1] - xy[j][1]
                if dx * dx + dy * dy <= r2:
                    near[i, j] = near[j, i] = 1
        return near

    def infos(self, full: bool = True) -> dict[str, dict[str, Any]]:
        """Per robot: its entry of result.json as it stands now and the step (``full``), and
        the action mask (heading mode with ``action_mask``)."""
        if self.n_actions is not None:
            masks = self.action_masks()
            mask_of = {agent: {"action_mask": masks[i]} for agent, i in self.agent_index.items()}
        else:
            mask_of = {agent: {} for agent in self.agent_index}
        if not full:
            return mask_of
        infos = self.metrics()
        for agent, extra in mask_of.items():
            infos[agent].update(extra)
        return infos

    def metrics(self) -> dict[str, dict[str, Any]]:
        """Per robot: its entry of result.json as it stands now, plus the step."""
        sim = self.sim
        coverage = sim.tracker.coverage_cells.tolist()
        sensed = sim.tracker.sensed_cells.tolist()
        explored = sim.tracker.explored_cells.tolist()
        losses = sim.ledger.finish(sim.tau, sim.area_max)  # as of now; steps not run: unrun
        infos = {}
        for agent, i in self.agent_index.items():
            r = sim.robots[i]
            info = robot_metrics(
                i,
                coverage[i],
                sensed[i],
                r.interrupted_steps,
                r.distance_m,
                sim.area_max,
                sim.tau,
                sim.breakdown[i],
                explored=explored[i],
                losses=losses[i],
            ).to_dict()
            info["step"] = sim.step_index
            infos[agent] = info
        return infos
