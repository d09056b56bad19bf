"""The optional ``start_zone``: the start area's centre drawn per seed, validated at load."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.distance import pdist

from bullet_search.errors import InputError
from bullet_search.world import start_poses
from bullet_search.world.loader import world_from_dict
from bullet_search.world.writer import world_to_dict

BASE = {
    "size_m": [24.0, 30.0],
    "cell_m": 0.05,
    "start_area": {"center_m": [12.0, 15.0], "size_m": [2.0, 2.0]},
    "boxes": [{"center_m": [5.0, 5.0], "size_m": [1.0, 2.0]}],
}


def _world(zone: dict | None):
    data = dict(BASE)
    if zone is not None:
        data["start_zone"] = zone
    return world_from_dict(data, "zoned")


def test_without_a_zone_the_start_area_stays_put():
    world = _world(None)
    assert world.start_zone is None and world.start_bounds_m == world.start_area.bounds_m
    for seed in range(5):
        poses = start_poses(world, 8, np.random.default_rng(seed))
        # the 8 lattice points nearest (12, 15) move only by the 5 cm jitter
        assert np.abs(poses[:, :2].mean(axis=0) - [12.0, 15.0]).max() < 0.3


def test_with_a_zone_each_seed_draws_the_centre_in_it():
    world = _world({"center_m": [12.0, 15.0], "size_m": [8.0, 6.0]})
    assert world.start_bounds_m == pytest.approx((7.0, 11.0, 17.0, 19.0))
    centres = []
    for seed in range(20):
        poses = start_poses(world, 8, np.random.default_rng(seed))
        assert pdist(poses[:, :2]).min() >= 0.35 - 1e-9  # still a tight, valid cluster
        assert np.ptp(poses[:, 0]) < 2.0 and np.ptp(poses[:, 1]) < 2.0
        centres.append(poses[:, :2].mean(axis=0))
    centres = np.array(centres)
    # centre of 8 lattice points nearest the drawn centre: within a lattice step of it, so
    # the centres spread over the zone [8, 16] x [12, 18]
    assert centres[:, 0].min() >= 8.0 - 0.5 and centres[:, 0].max() <= 16.0 + 0.5
    assert centres[:, 1].min() >= 12.0 - 0.5 and centres[:, 1].max() <= 18.0 + 0.5
    assert np.ptp(centres[:, 0]) > 4.0 and np.ptp(centres[:, 1]) > 3.0
    again = start_poses(world, 8, np.random.default_rng(3))
    assert np.array_equal(again, start_poses(world, 8, np.random.default_rng(3)))


def test_a_zone_round_trips_through_the_file_schema():
    world = _world({"center_m": [12.0, 15.0], "size_m": [4.0, 2.0]})
    data = world_to_dict(world)
    assert data["start_zone"] == {"center_m": [12.0, 15.0], "size_m": [4.0, 2.0]}
    assert world_from_dict(data, "x") == world
    assert "start_zone" not in world_to_dict(_world(None))


@pytest.mark.parametrize(
    ("zone", "message"),
    [
        ({"center_m": [2.0, 15.0], "size_m": [4.0, 2.0]}, r"start_zone: lies outside"),
        ({"center_m": [6.0, 6.0], "size_m": [2.0, 2.0]}, r"start_zone: overlaps boxes\[0\]"),
        ({"center_m": [12.0, 15.0], "size_m": [0.0, 2.0]}, r"start_zone\.size_m"),
        ({"center_m": [12.0, 15.0]}, r"start_zone"),
        ({"center_m": [12.0, 15.0], "size_m": [1.0, 1.0], "yaw": 3}, r"start_zone"),
    ],
)
def test_bad_zones_are_rejected_naming_the_field(zone, message):
    with pytest.raises(InputError, match=message):
        _world(zone)
