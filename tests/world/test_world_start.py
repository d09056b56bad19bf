"""Start poses: a deterministic lattice in the start area."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.distance import pdist

from bullet_search.errors import InputError
from bullet_search.world import load_world, start_poses
from bullet_search.world.model import StartArea, World
from bullet_search.world.start import start_capacity


def _world(size_m: tuple[float, float], center_m=(5.0, 5.0)) -> World:
    return World(
        name="w",
        width_m=10.0,
        height_m=10.0,
        cell_m=0.05,
        start_area=StartArea(center_m=center_m, size_m=size_m),
    )


@pytest.mark.parametrize("n", [1, 2, 3, 7, 10, 16])
def test_poses_are_spaced_inside_the_area_facing_outward(n):
    world = load_world("world2")
    poses = start_poses(world, n)
    assert poses.shape == (n, 3)
    xmin, ymin, xmax, ymax = world.start_area.bounds_m
    assert (poses[:, 0] >= xmin + 0.2 - 1e-9).all() and (poses[:, 0] <= xmax - 0.2 + 1e-9).all()
    assert (poses[:, 1] >= ymin + 0.2 - 1e-9).all() and (poses[:, 1] <= ymax - 0.2 + 1e-9).all()
    if n > 1:
        assert pdist(poses[:, :2]).min() >= 0.45 - 1e-9
    cx, cy = world.start_area.center_m
    off = np.hypot(poses[:, 0] - cx, poses[:, 1] - cy) > 1e-9
    outward = np.arctan2(poses[:, 1] - cy, poses[:, 0] - cx)
    assert np.allclose(poses[off, 2], outward[off]) and (poses[~off, 2] == 0.0).all()


def test_one_robot_starts_at_the_centre_of_an_odd_lattice():
    poses = start_poses(_world((1.3, 1.3)), 1)  # 0.9 m usable: 3 x 3 lattice
    assert poses[0] == pytest.approx([5.0, 5.0, 0.0])


def test_small_teams_take_the_points_nearest_the_centre():
    poses = start_poses(_world((2.0, 2.0)), 4)  # 4 x 4 lattice, offsets +-0.225, +-0.675
    assert np.abs(poses[:, :2] - 5.0) == pytest.approx(np.full((4, 2), 0.225))


def test_poses_are_deterministic():
    world = load_world("world1")
    assert np.array_equal(start_poses(world, 8), start_poses(world, 8))
    assert np.array_equal(start_poses(world, 8)[:5], start_poses(world, 5))


def test_capacity_of_the_shipped_2m_area_is_16():
    assert start_capacity(load_world("world2")) == 16
    assert start_capacity(_world((0.4, 0.4))) == 1
    assert start_capacity(_world((0.85, 0.4))) == 2


def test_too_many_robots_is_an_input_error():
    with pytest.raises(
        InputError, match=r"^--robots 17: the start area of world2 holds at most 16"
    ):
        start_poses(load_world("world2"), 17)


@pytest.mark.parametrize("n", [0, -3])
def test_fewer_than_one_robot_is_an_input_error(n):
    with pytest.raises(InputError, match=f"--robots {n}: need at least 1 robot"):
        start_poses(load_world("world2"), n)


def test_seeded_starts_differ_per_seed_stay_spaced_and_inside():
    world = load_world("world2")
    a = start_poses(world, 8, np.random.default_rng(1))
    b = start_poses(world, 8, np.random.default_rng(1))
    c = start_poses(world, 8, np.random.default_rng(2))
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    for poses in (a, c):
        assert pdist(poses[:, :2]).min() >= 0.35 - 1e-9
        xmin, ymin, xmax, ymax = world.start_bounds_m  # world2 declares a start zone
        assert (poses[:, 0] > xmin).all() and (poses[:, 0] < xmax).all()
        assert (poses[:, 1] > ymin).all() and (poses[:, 1] < ymax).all()
        assert (np.abs(poses[:, 2]) <= np.pi).all()
