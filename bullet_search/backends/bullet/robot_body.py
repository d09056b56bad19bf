"""The differential-drive robot body (``urdf/robot.urdf``) and its wheel velocity control.

(v, ω) commands become wheel target rates (``pursuit.wheel_rates_rps``), applied with
VELOCITY_CONTROL after the default joint motors are disabled, with the wheel torque limit from
docs/physics.md (2 N m): commanded 0.5 m/s and 1 rad/s are then reached within 1%.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bullet_search.backends.bullet.client import PhysicsClient
from bullet_search.backends.bullet.pursuit import wheel_rates_rps
from bullet_search.paths import URDF_DIR, asset

ROBOT_URDF = URDF_DIR / "robot.urdf"


@dataclass(frozen=True)
class DiffDriveGeometry:
    """Dimensions of ``urdf/robot.urdf`` that the controller and the lidar rely on."""

    chassis_radius_m: float = 0.15
    track_m: float = 0.32
    wheel_radius_m: float = 0.04
    max_wheel_torque_nm: float = 2.0
    lidar_height_m: float = 0.25
    """Above every robot body (chassis top 0.11 m): rays neither start in nor hit a robot."""
    left_joint: str = "left_wheel_joint"
    right_joint: str = "right_wheel_joint"


def yaw_from_quaternion(q: tuple[float, float, float, float]) -> float:
    """Yaw (rotation about z) of an (x, y, z, w) quaternion."""
    x, y, z, w = q
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def tilt_from_quaternion(q: tuple[float, float, float, float]) -> float:
    """Angle between the body's z axis and the world's z axis (combined roll and pitch)."""
    x, y, _, _ = q
    cos_tilt = 1.0 - 2.0 * (x * x + y * y)  # z component of the body's z axis
    return math.acos(max(-1.0, min(1.0, cos_tilt)))


class DiffDriveRobot:
    """One robot body in a physics client: spawn, command (v, ω), read its pose."""

    def __init__(
        self,
        client: PhysicsClient,
        pose: np.ndarray,
        geometry: DiffDriveGeometry | None = None,
    ) -> None:
        self.client = client
        self.geometry = geometry or DiffDriveGeometry()
        pb = client.pb
        x, y, yaw = (float(v) for v in pose[:3])
        with client.silenced():
            self.body_id: int = pb.loadURDF(
                str(asset(ROBOT_URDF)),
                basePosition=(x, y, self.geometry.wheel_radius_m),
                baseOrientation=(0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw)),
                flags=pb.URDF_MERGE_FIXED_LINKS
                | pb.URDF_USE_IMPLICIT_CYLINDER
                | pb.URDF_USE_INERTIA_FROM_FILE,
                physicsClientId=client.id,
            )
        names = {
            pb.getJointInfo(self.body_id, j, physicsClientId=client.id)[1].decode(): j
            for j in range(pb.getNumJoints(self.body_id, physicsClientId=client.id))
        }
        self.wheel_joints = [names[self.geometry.left_joint], names[self.geometry.right_joint]]
        pb.setJointMotorControlArray(  # disable the default velocity motors first
            self.body_id,
            self.wheel_joints,
            pb.VELOCITY_CONTROL,
            targetVelocities=[0.0, 0.0],
            forces=[0.0, 0.0],
            physicsClientId=client.id,
        )
        self._forces = [self.geometry.max_wheel_torque_nm] * 2
        self.command(0.0, 0.0)

    def command(self, v_mps: float, omega_rps: float) -> None:
        """Set the wheel target rates for body speed ``v_mps`` and turn rate ``omega_rps``."""
        g = self.geometry
        left, right = wheel_rates_rps(v_mps, omega_rps, g.track_m, g.wheel_radius_m)
        self.client.pb.setJointMotorControlArray(
            self.body_id,
            self.wheel_joints,
            self.client.pb.VELOCITY_CONTROL,
            targetVelocities=[left, right],
            forces=self._forces,
            physicsClientId=self.client.id,
        )

    def pose(self) -> tuple[float, float, float]:
        """(x_m, y_m, yaw_rad) of the base.

        PyBullet reports the base's centre of mass, 3 cm above the axle centre: the same x, y
        up to 0.5 mm at the robot's resting tilt.
        """
        pos, orn = self.client.pb.getBasePositionAndOrientation(
            self.body_id, physicsClientId=self.client.id
        )
        return pos[0], pos[1], yaw_from_quaternion(orn)

    def tilt_rad(self) -> float:
        """Current tilt of the chassis from upright (radians)."""
        _, orn = self.client.pb.getBasePositionAndOrientation(
            self.body_id, physicsClientId=self.client.id
        )
        return tilt_from_quaternion(orn)

    def velocity(self) -> tuple[float, float, float]:
        """(vx_mps, vy_mps, yaw_rate_rps) of the base in the world frame."""
        lin, ang = self.client.pb.getBaseVelocity(self.body_id, physicsClientId=self.client.id)
        return lin[0], lin[1], ang[2]
