"""BulletBackend as the simulation sees it: protocol, determinism, silence, bad input."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys

import numpy as np
import pytest

from bullet_search.backends.bullet import BulletBackend
from bullet_search.backends.bullet.client import PhysicsClient
from bullet_search.errors import InputError
from bullet_search.paths import REPO_ROOT
from bullet_search.world.model import Box, Cylinder, Wall

from .helpers import make_params, make_world, reset

STARTS = [(1.0, 1.0, 0.0), (1.0, 2.0, math.pi / 2), (2.0, 1.0, -math.pi / 4)]
WORLD = make_world(
    boxes=(Box((4.0, 3.0), (1.0, 0.5), 0.4), Box((6.0, 1.5), (1.0, 0.5), 0.0)),
    cylinders=(Cylinder((2.5, 4.5), 0.3),),
    walls=(Wall((5.0, 4.0), (7.0, 4.0), 0.1),),
)
PATHS = [np.array([[3.0, 1.0], [3.0, 2.0]]), np.array([[1.0, 4.0]]), None]


def run_steps(backend, steps: int = 20):
    reset(backend, WORLD, STARTS)
    for _ in range(steps):
        backend.drive(PATHS)
    return backend.poses(), backend.sense()


def test_protocol_shapes_and_start_poses(backend):
    assert backend.name == "bullet"
    reset(backend, WORLD, STARTS)
    poses = backend.poses()
    assert poses.shape == (3, 3)
    assert poses[:, :2] == pytest.approx(np.array(STARTS)[:, :2], abs=1e-3)
    assert poses[:, 2] == pytest.approx(np.array(STARTS)[:, 2], abs=1e-3)
    footprints = backend.sense()
    assert len(footprints) == 3
    for fp, (x, y, _) in zip(footprints, STARTS, strict=True):
        assert fp.free.shape == fp.occupied.shape
        assert fp.free[int(y / 0.05) - fp.row0, int(x / 0.05) - fp.col0]
    backend.drive(PATHS)
    moved = np.hypot(*(backend.poses()[:, :2] - poses[:, :2]).T)
    assert moved[0] > 0.01 and moved[2] < 1e-3  # robot 2 had no path: it stands still
    with pytest.raises(ValueError, match="3 paths"):
        backend.drive(PATHS[:2])


def test_scene_holds_every_obstacle_and_its_files_go_on_close(backend):
    reset(backend, WORLD, STARTS)
    bodies = backend.scene_bodies
    assert len(bodies.boundary_walls) == 4
    assert (len(bodies.boxes), len(bodies.cylinders), len(bodies.walls)) == (2, 1, 1)
    # one URDF per distinct size: 2 boundary-wall sizes, 1 box size, 1 wall, 1 cylinder
    assert len(backend.scene.urdf_files) == 5
    pb, cid = backend.client.pb, backend.client.id
    pos, orn = pb.getBasePositionAndOrientation(bodies.boxes[0], physicsClientId=cid)
    assert pos == pytest.approx((4.0, 3.0, 0.25))
    assert pb.getEulerFromQuaternion(orn)[2] == pytest.approx(0.4)
    folder = backend.scene.urdf_dir
    assert folder.is_dir()
    backend.close()
    assert not folder.exists()
    backend.close()  # closing twice is fine


def test_identical_runs_give_identical_poses():
    a, b = BulletBackend(), BulletBackend()
    try:
        poses_a, fps_a = run_steps(a)
        poses_b, fps_b = run_steps(b)
        assert np.array_equal(poses_a, poses_b)
        for fa, fb in zip(fps_a, fps_b, strict=True):
            assert (fa.row0, fa.col0) == (fb.row0, fb.col0)
            assert np.array_equal(fa.free, fb.free) and np.array_equal(fa.occupied, fb.occupied)
        again, _ = run_steps(a)  # a second reset on the same object starts afresh
        assert np.array_equal(again, poses_a)
    finally:
        a.close()
        b.close()


SILENT_RUN = """
import numpy as np
from bullet_search.backends.base import BackendParams
from bullet_search.backends.bullet import BulletBackend
from bullet_search.world.model import Box, StartArea, World

world = World(name="t", width_m=4.0, height_m=4.0, cell_m=0.05,
              start_area=StartArea((1.0, 1.0), (1.0, 1.0)), boxes=(Box((3.0, 3.0), (0.5, 0.5)),))
params = BackendParams(dt_s=0.1, max_speed_mps=0.5, max_turn_rps=2.0, sensing_range_m=1.0,
                       robot_radius_m=0.15)
backend = BulletBackend()
backend.reset(world, np.zeros(world.shape, bool), np.array([[1.0, 1.0, 0.0]]), params)
for _ in range(3):
    backend.drive([np.array([[3.0, 1.0]])])
    backend.sense()
backend.close()
"""


def test_no_c_level_output_reaches_the_terminal():
    proc = subprocess.run(
        [sys.executable, "-c", SILENT_RUN],
        cwd=REPO_ROOT,
        capture_output=True,
        text=True,
        timeout=60,
        check=True,
    )
    assert proc.stdout == ""
    assert proc.stderr == ""


def test_gui_without_a_display_is_an_input_error(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    if not sys.platform.startswith("linux"):
        pytest.skip("the DISPLAY check applies to X11 platforms")
    with pytest.raises(InputError, match="--gui needs a display"):
        PhysicsClient(gui=True)
    backend = BulletBackend(gui=True)
    with pytest.raises(InputError, match="--gui needs a display"):
        reset(backend, WORLD, STARTS)
    with pytest.raises(InputError, match="--gui needs a display"):
        BulletBackend().reset(
            WORLD, np.zeros(WORLD.shape, bool), np.array(STARTS), make_params(gui=True)
        )


@pytest.mark.parametrize(
    "overrides, message",
    [
        ({"physics_substeps": 0}, "physics_substeps"),
        ({"robot_radius_m": 0.1}, "chassis radius"),
        ({"sensing_range_m": 0.0}, "sensing range"),
    ],
)
def test_settings_the_robot_cannot_honour_are_input_errors(backend, overrides, message):
    with pytest.raises(InputError, match=message):
        reset(backend, WORLD, STARTS, **overrides)


def test_obstacles_lower_than_the_lidar_are_an_input_error(backend):
    low = dataclasses.replace(WORLD, obstacle_height_m=0.2)
    with pytest.raises(InputError, match="obstacle_height_m 0.2"):
        reset(backend, low, STARTS)
