"""ARS sectors: partition of the plane, Hungarian assignment, offset choice."""

import math

import numpy as np
import pytest

from bullet_search.coordination.sectors import (
    angular_difference,
    assign_sectors,
    choose_offset,
    make_sectors,
    plan_sectors,
    wrap_angle,
)

APEX = (2.0, 3.0)


def at_bearings(deg, radius=1.0):
    rad = np.radians(deg)
    return np.column_stack([APEX[0] + radius * np.cos(rad), APEX[1] + radius * np.sin(rad)])


def test_sectors_partition_the_plane():
    rng = np.random.default_rng(0)
    pts = rng.normal(APEX, 5.0, size=(5000, 2))
    pts = np.vstack([pts, [APEX]])
    for P in (1, 2, 3, 4, 7, 10):
        for offset in (0.0, 0.3, -2.0, 7.0):
            sectors = make_sectors(APEX, P, offset)
            inside = np.stack([s.contains(pts) for s in sectors])
            np.testing.assert_array_equal(inside.sum(axis=0), 1)


def test_sector_geometry():
    s = make_sectors(APEX, 4, offset_rad=-math.pi / 4)
    assert math.isclose(s[0].start_angle, 7 * math.pi / 4)
    assert angular_difference(s[0].bisector(), 0.0) < 1e-12
    assert s[0].contains(at_bearings([0, 44, 316])).all()
    assert not s[0].contains(at_bearings([46, 180, 314])).any()
    assert math.isclose(s[1].bisector(), math.pi / 2)
    assert s[1].to_dict()["apex"] == [2.0, 3.0]


def test_assign_two_robots():
    sectors = make_sectors(APEX, 2)  # bisectors 90 and 270 degrees
    order = assign_sectors(APEX, sectors, at_bearings([-80, 100]), np.zeros(2))
    assert order == [1, 0]


def test_assign_three_robots_one_at_apex_uses_heading():
    sectors = make_sectors(APEX, 3)  # bisectors 60, 180, 300
    pos = np.vstack([at_bearings([170, 290]), [APEX]])
    headings = np.radians([0.0, 0.0, 50.0])
    assert assign_sectors(APEX, sectors, pos, headings) == [1, 2, 0]


def test_assign_four_robots_contested_sector():
    sectors = make_sectors(APEX, 4)  # bisectors 45, 135, 225, 315
    # 30 and 80 both prefer 45; the optimum gives 80 the 135 sector (15+55+25+15)
    order = assign_sectors(APEX, sectors, at_bearings([30, 80, 200, 300]), np.zeros(4))
    assert order == [0, 1, 2, 3]
    order = assign_sectors(APEX, sectors, at_bearings([315, 135, 225, 45]), np.zeros(4))
    assert order == [3, 1, 2, 0]


def test_offset_puts_boundary_between_two_close_robots():
    offset = choose_offset(APEX, 2, at_bearings([0, 10]), np.zeros(2))
    assert math.isclose(math.degrees(offset), 5.0)
    plan = plan_sectors(APEX, [4, 9], at_bearings([0, 10]), np.zeros(2), step=12)
    assert plan[4].owner == 4 and plan[9].owner == 9 and plan[4].step == 12
    assert plan[4].contains(at_bearings([0]))[0] and plan[9].contains(at_bearings([10]))[0]
    assert plan[4].start_angle != plan[9].start_angle


def test_offset_centres_sectors_on_spread_robots():
    offset = choose_offset(APEX, 3, at_bearings([0, 120, 240]), np.zeros(3))
    assert math.isclose(math.degrees(offset), 60.0)  # boundaries at 60, 180, 300
    offset = choose_offset(APEX, 2, at_bearings([0, 180]), np.zeros(2))
    assert math.isclose(math.degrees(offset), 90.0)


def test_plan_gives_each_robot_its_own_direction():
    bearings = [10, 100, 170, 260, 300]
    plan = plan_sectors(APEX, [0, 1, 2, 3, 4], at_bearings(bearings, 0.3), np.zeros(5), step=0)
    for rid, b in enumerate(bearings):
        assert plan[rid].contains(at_bearings([b]))[0]
    entry = plan[2].history_entry()
    assert entry.kind == "sector" and entry.robot_id == 2 and entry.centroid_m == APEX


def test_wrap_angle_maps_a_rounding_to_two_pi_onto_zero():
    assert wrap_angle(-1e-17) == 0.0  # np.mod(-1e-17, 2π) rounds to 2π itself
    np.testing.assert_array_equal(wrap_angle(np.array([-1e-17, 0.5])), [0.0, 0.5])


def test_sector_input_errors_name_the_problem():
    (sector,) = make_sectors((0.0, 0.0), 1)
    with pytest.raises(ValueError, match=r"points must be \(M, 2\), got shape \(1, 3\)"):
        sector.contains(np.zeros((1, 3)))
    with pytest.raises(ValueError, match="sector has no owner to record in a history"):
        sector.history_entry()
    with pytest.raises(ValueError, match="2 robots but only 1 sectors"):
        assign_sectors((0.0, 0.0), [sector], np.array([[1.0, 0.0], [0.0, 1.0]]), np.zeros(2))
