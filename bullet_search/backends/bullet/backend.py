"""The PyBullet backend (docs/design.md): wheeled robots in a static URDF scene, lidar sensing.

One control step (``drive``) sets every robot's wheel rates from its waypoints (pure pursuit)
and runs ``params.physics_substeps`` physics steps of ``dt_s / physics_substeps`` each, so the
physics rate is a whole multiple of the control rate (default 6 x 10 Hz = 60 Hz, the cheapest rate
at which the robot still drives true). ``sense`` casts all robots' beams in one batched call.
"""

from __future__ import annotations

import contextlib
from collections.abc import Sequence

import numpy as np

from bullet_search.backends.base import (
    BACKEND_OPTIONS,
    BackendCapabilities,
    BackendParams,
    Footprint,
    body_inflation_cells,
)
from bullet_search.backends.bullet.avoidance import AvoidanceParams, RobotAvoidance
from bullet_search.backends.bullet.camera import TopDownCamera
from bullet_search.backends.bullet.client import PhysicsClient
from bullet_search.backends.bullet.gui_window import LiveView
from bullet_search.backends.bullet.lidar import BatchedLidar, min_beams
from bullet_search.backends.bullet.pursuit import PursuitParams, pursuit_command
from bullet_search.backends.bullet.robot_body import DiffDriveGeometry, DiffDriveRobot
from bullet_search.backends.bullet.scan_footprint import scan_footprints
from bullet_search.backends.bullet.scene import SceneBodies, StaticScene
from bullet_search.errors import InputError
from bullet_search.world.model import World

LIDAR_START_FRACTION = 0.5
"""Rays start at this fraction of the robot radius from its centre (see ``lidar`` module)."""

ROBOT_CLEARANCE_M = 0.1
"""Gap the avoidance filter keeps between two robots' radii where it can (``avoidance``)."""

ROBOT_CONTACT_MARGIN_M = 0.03
"""Gap between two robots' radii the avoidance filter never closes (``avoidance``)."""


def _check_params(params: BackendParams, world: World, geometry: DiffDriveGeometry) -> None:
    """Reject settings the physics model cannot honour (one-line InputError each)."""
    substeps = params.physics_substeps
    if isinstance(substeps, bool) or not isinstance(substeps, int) or substeps < 1:
        raise InputError(f"physics_substeps must be an integer >= 1, got {substeps!r}")
    if not params.dt_s > 0.0:
        raise InputError(f"dt_s must be > 0, got {params.dt_s!r}")
    if not params.sensing_range_m > 0.0:
        raise InputError(f"sensing range must be > 0 m, got {params.sensing_range_m!r}")
    needed = min_beams(params.sensing_range_m, world.cell_m)
    if params.lidar_beams < needed:
        raise InputError(
            f"lidar_beams {params.lidar_beams} leaves gaps wider than a cell at "
            f"{params.sensing_range_m:g} m: need at least {needed}"
        )
    if world.obstacle_height_m <= geometry.lidar_height_m:
        raise InputError(
            f"obstacle_height_m {world.obstacle_height_m:g} of {world.name} is not above the "
            f"lidar's {geometry.lidar_height_m:g} m scan plane: the lidar would not see obstacles"
        )
    if params.robot_radius_m < geometry.chassis_radius_m - 1e-9:
        raise InputError(
            f"robot_radius_m {params.robot_radius_m:g} is smaller than the bullet robot's "
            f"chassis radius {geometry.chassis_radius_m:g} m (urdf/robot.urdf)"
        )


class BulletBackend:
    """Backend protocol on PyBullet; owns one ``PhysicsClient`` between ``reset`` and ``close``."""

    name = "bullet"
    sensing_centre = "exact"  # the lidar scans from the robot's position
    has_camera = True
    config_options: tuple[str, ...] = BACKEND_OPTIONS  # the physics and the lidar read them
    sensing_slack_cells = 1.0  # the lidar polygon marks the cells its rim touches

    def __init__(self, gui: bool = False, geometry: DiffDriveGeometry | None = None) -> None:
        self.gui = gui
        self.geometry = geometry or DiffDriveGeometry()
        self.client: PhysicsClient | None = None
        self.scene: StaticScene | None = None
        self.robots: list[DiffDriveRobot] = []
        self._poses: np.ndarray | None = None
        self.last_commands = np.zeros((0, 2))
        self._yielded = np.zeros(0, dtype=bool)

    # --- Backend protocol ---------------------------------------------------------------------
    @classmethod
    def capabilities(cls, params: BackendParams, cell_m: float) -> BackendCapabilities:
        """Bodies of ``robot_radius_m`` (planners inflate obstacles), a top-down camera, robots
        that yield to one another (``avoidance``)."""
        return BackendCapabilities(
            inflate_cells=body_inflation_cells(params.robot_radius_m, cell_m),
            waypoint_tolerance_m=max(params.robot_radius_m * 0.5, 0.06),
            camera=cls.has_camera,
            robots_yield=True,
        )

    def make_camera(self, size_px: tuple[int, int]) -> TopDownCamera:
        """The offscreen top-down camera over this (reset) scene, with a plain floor."""
        if self.client is None:
            raise RuntimeError("BulletBackend.reset() has not been called (or close() was)")
        camera = TopDownCamera(self.client, self.world.width_m, self.world.height_m, size_px)
        camera.plain_floor(self.scene_bodies.plane)
        return camera

    def make_window(
        self,
        robot_rgb01: Sequence[tuple[float, float, float]],
        explored_shape: tuple[int, int] | None,
    ) -> LiveView:
        """The ``--gui`` window's live view of this (reset) scene (``bullet.gui_window``)."""
        client = self._client()
        if not client.gui:
            raise RuntimeError("make_window needs a backend made with gui=True")
        return LiveView(
            client,
            self.world.width_m,
            self.world.height_m,
            [r.body_id for r in self.robots],
            robot_rgb01,
            plane_body=self.scene_bodies.plane,
            texture_shape=explored_shape,
        )

    def reset(
        self, world: World, truth_occupied: np.ndarray, starts: np.ndarray, params: BackendParams
    ) -> None:
        """Build a fresh physics client, the static scene and one robot per start pose.

        ``truth_occupied`` is not used: here the physics scene itself is the ground truth.
        """
        _check_params(params, world, self.geometry)
        starts = np.asarray(starts, dtype=float)
        if starts.ndim != 2 or starts.shape[1] != 3 or len(starts) == 0:
            raise ValueError(f"starts must be (N, 3) with N >= 1, got shape {starts.shape}")
        self.close()
        self.world = world
        self.params = params
        self.substeps = params.physics_substeps
        client = PhysicsClient(gui=self.gui or params.gui)
        self.client = client
        if client.gui:
            client.pb.configureDebugVisualizer(
                client.pb.COV_ENABLE_RENDERING, 0, physicsClientId=client.id
            )
        client.configure_physics(params.dt_s / self.substeps)
        self.scene = StaticScene(client)
        self.scene.load(world)
        self.robots = [DiffDriveRobot(client, pose, self.geometry) for pose in starts]
        if client.gui:
            client.pb.configureDebugVisualizer(
                client.pb.COV_ENABLE_RENDERING, 1, physicsClientId=client.id
            )
        self.lidar = BatchedLidar(
            client,
            beams=params.lidar_beams,
            range_m=params.sensing_range_m,
            start_radius_m=LIDAR_START_FRACTION * self.geometry.chassis_radius_m,
            height_m=self.geometry.lidar_height_m,
        )
        self.pursuit = PursuitParams(
            max_speed_mps=params.max_speed_mps,
            max_turn_rps=params.max_turn_rps,
            approach_gain_per_s=1.0 / params.dt_s,  # full speed until the last step (pursuit.py)
        )
        self.avoidance = RobotAvoidance(
            len(self.robots),
            AvoidanceParams(
                touch_m=2.0 * params.robot_radius_m + ROBOT_CONTACT_MARGIN_M,
                keep_apart_m=2.0 * params.robot_radius_m + ROBOT_CLEARANCE_M,
                max_speed_mps=params.max_speed_mps,
                max_turn_rps=params.max_turn_rps,
                dt_s=params.dt_s,
            ),
        )
        self.last_commands = np.zeros((len(self.robots), 2))
        self._yielded = np.zeros(len(self.robots), dtype=bool)
        self._poses = None

    def drive(self, paths: list[np.ndarray | None]) -> None:
        """One control step: wheel rates from each robot's waypoints, then the physics substeps.

        ``paths[i]`` None or empty stops robot i's wheels (they brake to zero rate).
        """
        if len(paths) != len(self.robots):
            raise ValueError(f"drive needs {len(self.robots)} paths, got {len(paths)}")
        poses = self.poses()
        wanted = np.zeros((len(self.robots), 2))
        for i, (robot, path) in enumerate(zip(self.robots, paths, strict=True)):
            if path is not None and len(path) > 0:
                wanted[i] = pursuit_command(poses[i], path, self.pursuit, self._touching(robot))
        self.last_commands = self.avoidance.filter(poses, wanted)  # robots keep apart
        self._yielded = np.any(self.last_commands != wanted, axis=1)
        for robot, (v, omega) in zip(self.robots, self.last_commands, strict=True):
            robot.command(float(v), float(omega))
        self._step_physics()

    def yielded(self) -> np.ndarray:
        """(N,) bool: the robots whose command the avoidance filter changed in the last drive."""
        return self._yielded.copy()

    def _touching(self, robot: DiffDriveRobot) -> bool:
        """Whether the robot's body is in contact with anything but the floor (after the last
        physics step): the follower then turns in place rather than push on along an arc."""
        client = self._client()
        plane = self.scene_bodies.plane
        contacts = client.pb.getContactPoints(bodyA=robot.body_id, physicsClientId=client.id)
        return any(c[2] != plane for c in contacts)

    def command_velocities(self, commands: np.ndarray) -> None:
        """One control step with raw (v, ω) per robot, (N, 2): for tests and benchmarks."""
        commands = np.asarray(commands, dtype=float).reshape(len(self.robots), 2)
        for robot, (v, omega) in zip(self.robots, commands, strict=True):
            robot.command(float(v), float(omega))
        self.last_commands = commands.copy()
        self._step_physics()

    def _step_physics(self) -> None:
        pb, cid = self._client().pb, self._client().id
        for _ in range(self.substeps):
            pb.stepSimulation(physicsClientId=cid)
        self._poses = None

    def poses(self) -> np.ndarray:
        """(N, 3) x_m, y_m, yaw_rad of every robot (read once per control step)."""
        if self._poses is None:
            self._poses = np.array([robot.pose() for robot in self.robots], dtype=float)
        return self._poses.copy()

    def sense(self) -> list[Footprint]:
        """Every robot's lidar footprint at the current poses (one batched ray call)."""
        scan = self.lidar.scan(self.poses())
        return scan_footprints(
            scan.centers_xy_m,
            scan.directions,
            scan.reach_m,
            scan.hits,
            self.params.sensing_range_m,
            self.world.cell_m,
            self.world.shape,
        )

    def close(self) -> None:
        """Disconnect the physics client and delete the instantiated URDFs; idempotent."""
        if self.scene is not None:
            self.scene.close()
            self.scene = None
        if self.client is not None:
            self.client.close()
            self.client = None
        self.robots = []
        self._poses = None

    # --- extras for cameras, tests and benchmarks ----------------------------------------------
    def _client(self) -> PhysicsClient:
        if self.client is None:
            raise RuntimeError("BulletBackend.reset() has not been called (or close() was)")
        return self.client

    @property
    def robot_body_ids(self) -> list[int]:
        """PyBullet body id of every robot, in robot order."""
        return [robot.body_id for robot in self.robots]

    @property
    def scene_bodies(self) -> SceneBodies:
        """Body ids of the plane and the static obstacles."""
        if self.scene is None:
            raise RuntimeError("BulletBackend.reset() has not been called (or close() was)")
        return self.scene.bodies

    def robot_tilt_rad(self) -> float:
        """Largest tilt from upright over all robots (radians; >= max |roll|, |pitch|)."""
        return max((robot.tilt_rad() for robot in self.robots), default=0.0)

    def velocities(self) -> np.ndarray:
        """(N, 3) vx_mps, vy_mps, yaw_rate_rps of every robot, world frame."""
        return np.array([robot.velocity() for robot in self.robots], dtype=float)

    @property
    def physics_dt_s(self) -> float:
        """Length of one physics step."""
        return self.params.dt_s / self.substeps

    def __del__(self) -> None:  # a forgotten close() must not leak a physics server
        with contextlib.suppress(Exception):
            self.close()
