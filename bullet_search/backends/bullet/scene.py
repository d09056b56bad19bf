"""The static scene: ground, boundary and interior walls, boxes, cylinders (worlds/README.md).

Every obstacle is a static (mass 0, fixed base) URDF body instantiated from the templates in
``urdf/``. One file is written per distinct size into a temporary folder that the scene owns and
removes on ``close()``. Obstacles are ``world.obstacle_height_m`` tall and stand on the ground.
The four boundary walls stand just outside [0, W] x [0, H], ``boundary_wall_thickness_m`` thick,
overlapping at the corners.
"""

from __future__ import annotations

import math
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from string import Template

from bullet_search.backends.bullet.client import PhysicsClient
from bullet_search.paths import URDF_DIR, asset
from bullet_search.world.geometry import wall_corners_m
from bullet_search.world.model import World

BOX_TEMPLATE = URDF_DIR / "box.urdf.template"
CYLINDER_TEMPLATE = URDF_DIR / "cylinder.urdf.template"

WALL_RGBA = "0.55 0.5 0.45 1"
BOX_RGBA = "0.45 0.45 0.5 1"
CYLINDER_RGBA = "0.5 0.4 0.35 1"


@dataclass
class SceneBodies:
    """Body ids of the static scene, by kind (for cameras, contact queries and tests)."""

    plane: int = -1
    boundary_walls: list[int] = field(default_factory=list)
    walls: list[int] = field(default_factory=list)
    boxes: list[int] = field(default_factory=list)
    cylinders: list[int] = field(default_factory=list)

    @property
    def static(self) -> list[int]:
        """Every obstacle body (not the plane)."""
        return [*self.boundary_walls, *self.walls, *self.boxes, *self.cylinders]


def _num(value: float) -> str:
    """A float as URDF text, exact enough to round-trip (repr of a Python float)."""
    return repr(float(value))


def _yaw_quaternion(yaw_rad: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation by ``yaw_rad`` about z."""
    return (0.0, 0.0, math.sin(0.5 * yaw_rad), math.cos(0.5 * yaw_rad))


def boundary_wall_boxes(world: World) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """(centre_xy, size_xy) of the four boundary walls just outside the search area."""
    w, h, t = world.width_m, world.height_m, world.boundary_wall_thickness_m
    return [
        ((-0.5 * t, 0.5 * h), (t, h + 2.0 * t)),  # left, with the corners
        ((w + 0.5 * t, 0.5 * h), (t, h + 2.0 * t)),  # right, with the corners
        ((0.5 * w, -0.5 * t), (w, t)),  # bottom
        ((0.5 * w, h + 0.5 * t), (w, t)),  # top
    ]


class StaticScene:
    """Loads a World's static bodies into one physics client; owns the instantiated URDFs."""

    def __init__(self, client: PhysicsClient) -> None:
        self.client = client
        self._tmp = tempfile.TemporaryDirectory(prefix="bullet-search-urdf-")
        self._files: dict[tuple, Path] = {}
        self._box_template = Template(asset(BOX_TEMPLATE).read_text())
        self._cylinder_template = Template(asset(CYLINDER_TEMPLATE).read_text())
        self.bodies = SceneBodies()

    # --- URDF files ---------------------------------------------------------------------------
    def _instantiate(self, key: tuple, template: Template, values: dict[str, str]) -> str:
        path = self._files.get(key)
        if path is None:
            path = Path(self._tmp.name) / f"{key[0]}_{len(self._files)}.urdf"
            path.write_text(template.substitute(values))
            self._files[key] = path
        return os.fspath(path)

    def box_urdf(self, size_xyz_m: tuple[float, float, float], rgba: str = BOX_RGBA) -> str:
        """Path of a static box URDF of full size ``size_xyz_m`` (one file per distinct size)."""
        sx, sy, sz = (_num(v) for v in size_xyz_m)
        values = {"size_x": sx, "size_y": sy, "size_z": sz, "rgba": rgba}
        return self._instantiate(("box", sx, sy, sz, rgba), self._box_template, values)

    def cylinder_urdf(self, radius_m: float, height_m: float, rgba: str = CYLINDER_RGBA) -> str:
        """Path of a static cylinder URDF (one file per distinct radius and height)."""
        r, h = _num(radius_m), _num(height_m)
        values = {"radius": r, "height": h, "rgba": rgba}
        return self._instantiate(("cylinder", r, h, rgba), self._cylinder_template, values)

    @property
    def urdf_files(self) -> list[Path]:
        """The instantiated URDF files (one per distinct obstacle size)."""
        return list(self._files.values())

    @property
    def urdf_dir(self) -> Path:
        """The temporary folder holding them (removed by ``close``)."""
        return Path(self._tmp.name)

    # --- loading ------------------------------------------------------------------------------
    def _load_static(
        self, urdf: str, center_xy: tuple[float, float], z_m: float, yaw_rad: float, flags: int
    ) -> int:
        pb = self.client.pb
        return pb.loadURDF(
            urdf,
            basePosition=(float(center_xy[0]), float(center_xy[1]), z_m),
            baseOrientation=_yaw_quaternion(yaw_rad),
            useFixedBase=True,
            flags=flags,
            physicsClientId=self.client.id,
        )

    def load(self, world: World) -> SceneBodies:
        """Load the plane and every obstacle of ``world``; returns their body ids."""
        pb = self.client.pb
        height = world.obstacle_height_m
        z = 0.5 * height
        merge = pb.URDF_MERGE_FIXED_LINKS
        bodies = SceneBodies()
        with self.client.silenced():
            bodies.plane = pb.loadURDF(
                os.path.join(self.client.data_path(), "plane.urdf"),
                useFixedBase=True,
                physicsClientId=self.client.id,
            )
            for center, size in boundary_wall_boxes(world):
                urdf = self.box_urdf((size[0], size[1], height), WALL_RGBA)
                bodies.boundary_walls.append(self._load_static(urdf, center, z, 0.0, merge))
            for wall in world.walls:
                (x0, y0), (x1, y1) = wall.start_m, wall.end_m
                wall_corners_m(wall)  # validates the segment (two distinct end points)
                length = math.hypot(x1 - x0, y1 - y0)
                urdf = self.box_urdf((length, wall.thickness_m, height), WALL_RGBA)
                center = (0.5 * (x0 + x1), 0.5 * (y0 + y1))
                yaw = math.atan2(y1 - y0, x1 - x0)
                bodies.walls.append(self._load_static(urdf, center, z, yaw, merge))
            for box in world.boxes:
                urdf = self.box_urdf((box.size_m[0], box.size_m[1], height))
                bodies.boxes.append(self._load_static(urdf, box.center_m, z, box.yaw_rad, merge))
            implicit = merge | pb.URDF_USE_IMPLICIT_CYLINDER  # a true cylinder, not a hull
            for cylinder in world.cylinders:
                urdf = self.cylinder_urdf(cylinder.radius_m, height)
                bodies.cylinders.append(
                    self._load_static(urdf, cylinder.center_m, z, 0.0, implicit)
                )
        self.bodies = bodies
        return bodies

    def close(self) -> None:
        """Remove the instantiated URDF files (the bodies go with the physics client)."""
        self._tmp.cleanup()
        self._files.clear()
