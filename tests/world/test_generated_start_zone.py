"""A generated world whose start is drawn gets a start_zone, as every shipped world has."""

from __future__ import annotations

import pytest
from shapely.geometry import box
from shapely.ops import unary_union

from bullet_search.world.generate import generate_world
from bullet_search.world.loader import world_from_dict
from bullet_search.world.raster import obstacle_polygons
from bullet_search.world.robot import ROBOT_RADIUS_M
from bullet_search.world.writer import world_to_dict


@pytest.mark.parametrize("seed", range(8))
def test_a_drawn_start_gets_the_largest_clear_zone_around_it(seed):
    world = generate_world(seed)
    zone = world.start_zone
    assert zone is not None and zone.center_m == world.start_area.center_m
    assert 0.0 < zone.size_m[0] == zone.size_m[1] <= world.start_area.size_m[0]
    obstacles = unary_union(obstacle_polygons(world))
    assert box(*world.start_bounds_m).distance(obstacles) >= ROBOT_RADIUS_M  # the loader's rule
    if zone.size_m[0] < world.start_area.size_m[0]:  # one step larger would not be clear
        grown = 0.05
        x0, y0, x1, y1 = world.start_bounds_m
        larger = box(x0 - grown, y0 - grown, x1 + grown, y1 + grown)
        inside = x0 - grown >= 0.5 and y0 - grown >= 0.5
        inside = inside and x1 + grown <= world.width_m - 0.5 and y1 + grown <= world.height_m - 0.5
        assert not inside or larger.distance(obstacles) < ROBOT_RADIUS_M + 0.01
    assert world_from_dict(world_to_dict(world), world.name) == world  # a valid world file


def test_a_fixed_start_centre_keeps_its_world_as_before():
    world = generate_world(13, "world1", start_center_m=(12.0, 15.0))
    assert world.start_zone is None  # how world1 was made, before its zone was frozen by hand
