"""backends.bullet.camera: the top-down TINY-renderer view lines up with the map and stays exact
when only the windows around the robots are re-rendered."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest

from bullet_search.backends.base import BackendParams
from bullet_search.world.raster import rasterize_obstacles
from bullet_search.world.start import start_poses

SIZE = (320, 240)  # the tiny world (8 m x 6 m) at 40 px/m


@pytest.fixture
def backend(tiny_world) -> Iterator[object]:
    from bullet_search.backends.bullet import BulletBackend

    b = BulletBackend()
    params = BackendParams(
        dt_s=0.1,
        max_speed_mps=0.5,
        max_turn_rps=2.0,
        sensing_range_m=1.0,
        robot_radius_m=0.15,
        physics_substeps=6,
        lidar_beams=144,
    )
    b.reset(tiny_world, rasterize_obstacles(tiny_world), start_poses(tiny_world, 3), params)
    yield b
    b.close()


def px(xy_m, size=SIZE, world_m=(8.0, 6.0)):
    """World metres -> (row, col) of the camera image (north up)."""
    col = int(xy_m[0] / world_m[0] * size[0])
    row = int((world_m[1] - xy_m[1]) / world_m[1] * size[1])
    return row, col


def test_camera_frames_the_world_north_up(backend):
    from bullet_search.backends.bullet.camera import FLOOR_RGBA

    cam = backend.make_camera(SIZE)
    img = cam.render().astype(int)
    assert img.shape == (240, 320, 3)
    floor = img[px((7.0, 1.0))]
    assert np.abs(floor - np.array(FLOOR_RGBA[:3]) * 255).max() < 40  # lit plain floor
    for obstacle in ((4.0, 3.0), (6.5, 4.5)):  # the box and the cylinder centres
        assert np.abs(img[px(obstacle)] - floor).max() > 40
    for x, y, _ in backend.poses():  # each robot shows where it is
        assert np.abs(img[px((x, y))] - floor).max() > 40
    # below the box (its lowest corner is at y = 1.9 m) there is floor again
    assert np.abs(img[px((4.0, 0.6))] - floor).max() < 5


def test_windowed_frames_equal_full_renders_as_robots_move(backend):

    cam = backend.make_camera(SIZE)
    first = cam.frame(backend.poses()[:, :2])
    assert cam.full_renders == 1
    for _ in range(8):
        backend.command_velocities(np.array([[0.5, 0.4], [0.5, -0.3], [0.3, 0.0]]))
    frame = cam.frame(backend.poses()[:, :2])
    assert cam.full_renders == 1 and cam.window_renders >= 3
    np.testing.assert_array_equal(frame, cam.render())  # no pixel differs
    assert np.abs(frame.astype(int) - first.astype(int)).max() > 40  # and the robots moved
