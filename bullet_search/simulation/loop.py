"""One run's tick loop, in explicit phases (docs/design.md, "The tick").

Each control step runs the five phases of ``PHASES``, each a method timed by ``step``: (1)
decide -- agents decide from what they know, (2) drive -- their waypoints go to the backend,
which drives every robot one control step, (3) sense -- every robot senses, (4) update -- the
robots take their new poses, interrupted steps are counted, maps and ground-truth metrics
update, (5) coordinate -- meetings are detected and coordinations run
(``simulation.coordinator``). Nothing here knows which backend it drives: what differs is
declared by the backend's ``capabilities``.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, ParamSpec, TypeVar, cast

import numpy as np

from bullet_search.backends.base import Backend, BackendParams, YieldingBackend
from bullet_search.config import RunConfig
from bullet_search.errors import InputError
from bullet_search.maps.occupancy import OccupancyMap
from bullet_search.metrics.budget import max_area_cells, search_time_steps
from bullet_search.metrics.coverage import CoverageTracker
from bullet_search.metrics.losses import LossLedger, step_motions
from bullet_search.simulation.coordinator import Coordinator
from bullet_search.simulation.robot_state import RobotState
from bullet_search.simulation.snapshot import StepSnapshot, read_only
from bullet_search.strategies.base import Action, FollowPath, Idle, RobotView, StrategyContext
from bullet_search.strategies.registry import StrategyRegistry
from bullet_search.world.footprint import Footprint
from bullet_search.world.model import World
from bullet_search.world.raster import rasterize_obstacles
from bullet_search.world.start import start_poses

PHASES = ("decide", "drive", "sense", "update", "coordinate")
P = ParamSpec("P")
T = TypeVar("T")


@dataclass(frozen=True)
class Moved:
    """What the drive phase did: every robot's pose after it, and who yielded (or None)."""

    poses: np.ndarray
    yielded: np.ndarray | None


class Simulation:
    """Owns one run's state; ``step()`` advances one control step."""

    def __init__(
        self,
        config: RunConfig,
        world: World,
        backend: Backend,
        registry: StrategyRegistry,
        params: Any = None,
    ) -> None:
        """``params``: the strategy's parameters as ``check_run`` parsed them (``prepare``);
        None parses ``config.strategy_params`` here (a Simulation built by hand)."""
        self.config = config
        self.world = world
        self.backend = backend
        n = config.robots
        self.truth_occupied = rasterize_obstacles(world)
        self.truth_free = ~self.truth_occupied
        self.free_cells = int(np.count_nonzero(self.truth_free))
        self.rng = np.random.default_rng(config.seed)
        starts = start_poses(world, n, self.rng)  # the generator's first draws
        r_cells = config.sensing_range_cells
        gamma = config.motion_scale
        self.tau = search_time_steps(world.cols, world.rows, r_cells, gamma, n, config.k)
        if self.tau < 1:
            raise InputError(
                f"the time budget is empty: tau = {self.tau} steps for {n} robots, k = {config.k}"
            )
        self.area_max = max_area_cells(r_cells, gamma, self.tau)
        self.steps_total = self.tau if config.steps is None else min(config.steps, self.tau)
        cell_m = world.cell_m
        max_speed = gamma * cell_m / config.dt_s
        self.params = BackendParams(
            dt_s=config.dt_s,
            max_speed_mps=max_speed,
            max_turn_rps=config.max_turn_rps,
            sensing_range_m=r_cells * cell_m,
            robot_radius_m=config.robot_radius_m,
            physics_substeps=config.physics_substeps,
            lidar_beams=config.lidar_beams,
        )
        self.capabilities = backend.capabilities(self.params, cell_m)
        strategy_cls = registry.get(config.strategy)
        self.ctx = StrategyContext(
            n_robots=n,
            cell_m=cell_m,
            grid_shape=world.shape,
            r_cells=r_cells,
            gamma=gamma,
            tau_steps=self.tau,
            area_max_cells=self.area_max,
            dt_s=config.dt_s,
            max_speed_mps=max_speed,
            robot_radius_m=config.robot_radius_m,
            inflate_cells=self.capabilities.inflate_cells,
            waypoint_tolerance_m=self.capabilities.waypoint_tolerance_m,
            meeting_steps=config.meeting_steps,
            comm_range_m=config.comm_range * cell_m,
            params=(
                strategy_cls.parse_params(config.strategy_params) if params is None else params
            ),
        )
        self.strategy = strategy_cls(self.ctx, self.rng)
        self.agents = {i: self.strategy.make_agent(i) for i in range(n)}
        self.robots = [
            RobotState(i, starts[i].copy(), OccupancyMap(world.shape, cell_m)) for i in range(n)
        ]
        self.breakdown: list[dict[str, int]] = [{} for _ in range(n)]
        self.coordinator: Coordinator | None = None
        if self.strategy.coordinates:
            self.coordinator = Coordinator(
                self.strategy,
                self.agents,
                self.robots,
                self.views,
                self.ctx.comm_range_m,
                self.ctx.meeting_steps,
                self.steps_total,
            )
        self.tracker = CoverageTracker(self.truth_free, n)
        self.ledger = LossLedger(n, r_cells, gamma, world.shape)  # where A(τ) goes (metrics/)
        self.phase_s = dict.fromkeys(PHASES, 0.0)
        self.step_index = 0
        T = self.steps_total
        self.coverage_series = np.zeros((T + 1, n), dtype=np.int64)
        self.sensed_series = np.zeros((T + 1, n), dtype=np.int64)
        self.union_series = np.zeros(T + 1, dtype=np.int64)
        self.pose_series = np.zeros((T + 1, n, 3))
        self.interrupted_series = np.zeros((T + 1, n), dtype=bool)
        self.last_actions: dict[int, Action] = {}
        t0 = time.perf_counter()
        self.backend.reset(world, self.truth_occupied, starts, self.params)
        # step 0's sensing: its phase time is part of setup_s
        footprints = self._timed("sense", self.backend.sense)
        self._timed("update", self._update_maps, footprints, None, {}, None)
        self.setup_s = time.perf_counter() - t0
        self._record(0)

    # --- the step ----------------------------------------------------------------------------
    def views(self) -> dict[int, RobotView]:
        """What each robot knows now: its pose, its own map, the step."""
        return {
            r.robot_id: RobotView(r.robot_id, self.step_index, r.pose.copy(), r.map)
            for r in self.robots
        }

    def step(self, external: Mapping[int, Action] | None = None) -> None:
        """Advance one control step through the five phases (``PHASES``), each timed here.

        ``external`` (robot id -> Idle/FollowPath) replaces those robots' own decisions in the
        decide phase (the PettingZoo env, ``bullet_search.env``); frozen robots still idle.
        """
        actions = self._timed("decide", self._decide, external)
        moved = self._timed("drive", self._drive, actions)
        footprints = self._timed("sense", self.backend.sense)
        self._timed("update", self._update, actions, moved, footprints)
        self._timed("coordinate", self._coordinate)
        self.step_index += 1
        self._record(self.step_index)

    def _timed(self, phase: str, run: Callable[P, T], *args: P.args, **kwargs: P.kwargs) -> T:
        """``run(*args)``, its seconds added to ``phase_s[phase]``."""
        t0 = time.perf_counter()
        out = run(*args, **kwargs)
        self.phase_s[phase] += time.perf_counter() - t0
        return out

    # --- the phases ---------------------------------------------------------------------------
    def _decide(self, external: Mapping[int, Action] | None = None) -> dict[int, Action]:
        """Each robot's action: Idle while frozen in a meeting, else ``external``'s or its
        agent's (which must be an Action: the closed union)."""
        actions: dict[int, Action] = {}
        views = self.views()
        for robot in self.robots:
            i = robot.robot_id
            if robot.frozen(self.step_index):
                actions[i] = Idle(interrupted=True)
            elif external is not None and i in external:
                actions[i] = external[i]  # supplied from outside (bullet_search.env)
            else:
                action = self.agents[i].act(views[i])
                if not isinstance(action, Idle | FollowPath):  # the closed Action union
                    raise TypeError(
                        f"strategy '{self.config.strategy}': robot {i}'s act() at step "
                        f"{self.step_index} returned {action!r:.60} ({type(action).__name__}), "
                        "not an Action (Idle or FollowPath)"
                    )
                actions[i] = action
        self.last_actions = actions
        return actions

    def _drive(self, actions: dict[int, Action]) -> Moved:
        """The backend drives every robot one control step along its FollowPath's waypoints."""
        paths = [
            a.waypoints_m if isinstance(a, FollowPath) else None
            for a in (actions[i] for i in range(len(self.robots)))
        ]
        self.backend.drive(paths)
        poses = self.backend.poses()
        yielded = (
            cast(YieldingBackend, self.backend).yielded()
            if self.capabilities.robots_yield
            else None
        )
        return Moved(poses, yielded)

    def _update(
        self, actions: dict[int, Action], moved: Moved, footprints: list[Footprint]
    ) -> None:
        """The robots take their new poses (and distances), interrupted steps are counted,
        then maps and metrics take the step's footprints."""
        previous_poses = np.stack([r.pose for r in self.robots])
        for robot, pose in zip(self.robots, moved.poses, strict=True):
            robot.distance_m += float(np.hypot(*(pose[:2] - robot.pose[:2])))
            robot.pose = pose.copy()
        reasons: dict[int, str] = {}
        for i, action in actions.items():
            # getattr: a malformed action reaches the conformance kit, which names it
            if getattr(action, "interrupted", False):
                reason = "meeting" if self.robots[i].frozen(self.step_index) else action.reason
                self.count_interruption(i, reason)
                reasons[i] = reason
        self._update_maps(footprints, previous_poses, reasons, moved.yielded)

    def _update_maps(
        self,
        footprints: list[Footprint],
        previous_poses: np.ndarray | None,
        reasons: dict[int, str],
        yielded: np.ndarray | None,
    ) -> None:
        """Each robot's map, the ground-truth coverage and the loss ledger (``metrics``)."""
        for robot, fp in zip(self.robots, footprints, strict=True):
            robot.map.integrate(fp)
        poses = np.stack([r.pose for r in self.robots])
        snap = self.backend.sensing_centre == "cell"
        motions = step_motions(previous_poses, poses, reasons, self.world.cell_m, snap, yielded)
        max_turn_rad = self.params.max_turn_rps * self.params.dt_s
        self.ledger.observe(
            motions, footprints, self.tracker.sensed_bits, max_turn_rad, previous_poses is None
        )
        self.tracker.update(footprints)
        self.ledger.credit(self.tracker.last_split)

    def _coordinate(self) -> None:
        """Meetings detected and coordinations run (``simulation.coordinator``)."""
        if self.coordinator is not None:
            self.coordinator.after_step(self.step_index)

    # --- bookkeeping ------------------------------------------------------------------------
    def _record(self, t: int) -> None:
        self.coverage_series[t] = self.tracker.coverage_cells
        self.sensed_series[t] = self.tracker.sensed_cells
        self.union_series[t] = self.tracker.union_cells
        self.pose_series[t] = np.stack([r.pose for r in self.robots])

    def count_interruption(self, robot_id: int, reason: str) -> None:
        """Count the current step as interrupted for ``reason`` (coordination, rendezvous...)."""
        robot = self.robots[robot_id]
        robot.interrupted_steps += 1
        b = self.breakdown[robot_id]
        b[reason] = b.get(reason, 0) + 1
        self.interrupted_series[self.step_index + 1, robot_id] = True

    def snapshot(self) -> StepSnapshot:
        """A read-only view of the run as of now (for observers; see ``StepSnapshot``)."""
        t = self.step_index
        tracker = self.tracker
        coordinator = self.coordinator
        camera = self.backend.make_camera if self.capabilities.camera else None
        return StepSnapshot(
            step=t,
            steps_total=self.steps_total,
            tau=self.tau,
            config=self.config,
            world=self.world,
            truth_occupied=read_only(self.truth_occupied),
            free_cells=self.free_cells,
            area_max_cells=self.area_max,
            poses=np.stack([r.pose for r in self.robots]),
            frozen=tuple(r.frozen(t) for r in self.robots),
            actions=dict(self.last_actions),
            breakdown=tuple(dict(b) for b in self.breakdown),
            coverage_cells=tracker.coverage_cells.copy(),
            sensed_cells=tracker.sensed_cells.copy(),
            union_cells=int(tracker.union_cells),
            owner=read_only(tracker.first_by),
            coverage_series=read_only(self.coverage_series[: t + 1]),
            sensed_series=read_only(self.sensed_series[: t + 1]),
            union_series=read_only(self.union_series[: t + 1]),
            pose_series=read_only(self.pose_series[: t + 1]),
            interrupted_series=read_only(self.interrupted_series[: t + 1]),
            make_camera=camera,
            _outputs=lambda: self.strategy.outputs(self.agents),
            _meetings=coordinator.meetings_dicts if coordinator is not None else list,
        )

    def run(self, on_step: Callable[[int, int], None] | None = None) -> None:
        """Step until τ (or the configured step cap)."""
        while self.step_index < self.steps_total:
            self.step()
            if on_step is not None:
                on_step(self.step_index, self.steps_total)
