"""SOS region formulas (eqs. 7, 9, 10) and region geometry/placement."""

import math

import numpy as np
import pytest

from bullet_search.strategies.sos.candidates import shared_way_m
from bullet_search.strategies.sos.formulas import (
    augmented_area_cells,
    margin_time_steps,
    region_area_cells,
)
from bullet_search.strategies.sos.placement import (
    PlacementRequest,
    assign_regions,
    candidate_regions,
    fresh_region,
    fresh_region_direction,
)
from bullet_search.strategies.sos.region import (
    Region,
    region_entry,
    region_from_entry,
    regions_mask,
)
from bullet_search.strategies.sos.shapes import initial_region, region_dims_m

CELL = 0.05
R_CELLS, GAMMA, TAU_N8 = 20, 1, 521  # paper: r = 20 cells, gamma = 1, N = 8 -> tau = 521


# ----------------------------------------------------------------------------- formulas


def test_region_area_paper_numbers():
    # t = 0, dT = 0: A(tau) of Table II, pi*400 + 2*1*20*521 = 1256.637 + 20840 = 22096.637
    assert region_area_cells(R_CELLS, GAMMA, TAU_N8, 0, 0) == pytest.approx(22096.637, abs=1e-3)
    # t = 0, dT = 10: pi*400 + 40*511 = 1256.637 + 20440 = 21696.637
    assert region_area_cells(R_CELLS, GAMMA, TAU_N8, 0, 10) == pytest.approx(21696.637, abs=1e-3)
    # t = 200, dT = 10: 1256.637 + 40*311 = 13696.637
    assert region_area_cells(R_CELLS, GAMMA, TAU_N8, 200, 10) == pytest.approx(13696.637, abs=1e-3)
    # no time left: one sensor disk, never less
    assert region_area_cells(R_CELLS, GAMMA, TAU_N8, 600, 10) == pytest.approx(400 * math.pi)


def test_margin_time_and_augmented_area_paper_numbers():
    # m = 40 cells (2r), t = 0, dT = 10: sqrt(21696.637) = 147.29778
    # tau0 = 2/(20*1) * (40^2 + 40*147.29778) = 0.1 * (1600 + 5891.9113) = 749.19113
    tau0 = margin_time_steps(40, R_CELLS, GAMMA, TAU_N8, 0, 10)
    assert tau0 == pytest.approx(749.19113, abs=1e-4)
    # eq. 10: 1256.637 + 40 * (511 + 749.19113) = 51664.282
    aug = augmented_area_cells(40, R_CELLS, GAMMA, TAU_N8, 0, 10)
    assert aug == pytest.approx(51664.282, abs=1e-2)
    # and that is the region's square grown by m on every side: (147.29778 + 80)^2
    assert aug == pytest.approx((147.29778 + 80) ** 2, abs=1e-2)
    assert margin_time_steps(0, R_CELLS, GAMMA, TAU_N8, 0, 10) == 0.0


def test_formulas_reject_bad_parameters():
    with pytest.raises(ValueError):
        region_area_cells(0, GAMMA, TAU_N8, 0, 10)
    with pytest.raises(ValueError):
        margin_time_steps(-1, R_CELLS, GAMMA, TAU_N8, 0, 10)


# ----------------------------------------------------------------------------- Region


def test_region_geometry():
    reg = Region(1.0, 2.0, 4.0, 3.0, owner=3, assigned_step=7)
    assert reg.area == 12.0
    assert reg.centroid == (3.0, 3.5)
    assert reg.polygon.area == pytest.approx(12.0)
    assert reg.polygon.bounds == (1.0, 2.0, 5.0, 5.0)
    assert reg.contains((1.0, 2.0)) and reg.contains((5.0, 5.0)) and reg.contains((3, 3))
    assert not reg.contains((5.01, 3.0))
    entry = region_entry(reg, 7, "meeting")  # eq. 8: (R_j, l_j, h_j, a_j)
    assert (entry.robot_id, entry.length_m, entry.height_m) == (3, 4.0, 3.0)
    assert entry.centroid_m == pytest.approx((3.0, 3.5))
    assert region_from_entry(entry) == reg
    assert Region.from_dict(reg.to_dict()) == reg
    assert reg.distance_to_m((8.0, 9.0)) == pytest.approx(5.0)  # (3, 4) from corner (5, 5)


def test_region_overlap_and_margins():
    a = Region(0, 0, 2, 2)
    touching = Region(2, 0, 2, 2)
    assert not a.overlaps(touching)
    assert a.overlaps(Region(1.9, 0, 2, 2))
    gap = Region(4, 0, 2, 2)  # 2 m gap along x
    assert not a.overlaps(gap, margin_m=2.0)
    assert a.overlaps(gap, margin_m=2.01)
    diagonal = Region(3, 3, 1, 1)  # 1 m away along both axes: inside a 2 m square margin
    assert a.overlaps(diagonal, margin_m=2.0)
    assert a.separation_m(diagonal) == pytest.approx(1.0)
    assert a.expanded(1.0).bounds_m == (-1, -1, 3, 3)


def test_region_mask_counts_cells_whose_centres_are_inside():
    reg = Region(0.0, 0.0, 1.0, 0.5)
    mask = reg.mask((40, 40), CELL)
    assert mask.sum() == 20 * 10
    assert mask[:10, :20].all()
    outside = Region(-1.0, -1.0, 1.5, 1.5).mask((40, 40), CELL)  # clipped to the grid
    assert outside.sum() == 10 * 10
    both = regions_mask([reg, Region(1.5, 1.5, 0.25, 0.25)], (40, 40), CELL)
    assert both.sum() == 200 + 25


def test_bad_region_rejected():
    with pytest.raises(ValueError):
        Region(0, 0, 0.0, 1.0)
    with pytest.raises(ValueError):
        Region(float("nan"), 0, 1.0, 1.0)


# ----------------------------------------------------------------------------- shapes


def test_region_dims_snap_short_side_to_lanes():
    area = region_area_cells(R_CELLS, GAMMA, TAU_N8, 0, 10) * CELL**2  # 54.2416 m^2
    assert region_dims_m(area) == pytest.approx((math.sqrt(area),) * 2)
    long, short = region_dims_m(area, 1.0, 2.0)
    assert short == 6.0  # floor(7.365 / 2) = 3 lanes of 2 m
    assert long * short == pytest.approx(area)
    with pytest.raises(ValueError):
        region_dims_m(area, 0.5)


@pytest.mark.parametrize("heading", [None, 0.0, math.pi / 2, math.pi, -2.3, math.pi / 4])
def test_initial_region_contains_start_with_required_area(heading):
    start = (3.0, 4.0)
    area = 54.2416
    reg = initial_region(start, area, heading, lane_spacing_m=2.0, start_inset_m=0.5)
    assert reg.contains(start)
    assert reg.area_m2 == pytest.approx(area)
    if heading is None:
        assert reg.centroid == pytest.approx(start)
    else:
        # the region lies ahead of the robot: its centre is along the heading
        c = np.array(reg.centroid) - start
        assert c @ np.array([math.cos(heading), math.sin(heading)]) > 0.9 * np.hypot(*c)


def test_initial_region_heading_east_puts_start_on_rear_edge():
    reg = initial_region((3.0, 4.0), 36.0, 0.0)
    assert reg.bounds_m == pytest.approx((3.0, 1.0, 9.0, 7.0))


# ----------------------------------------------------------------------------- placement


def _random_setting(seed):
    rng = np.random.default_rng(seed)
    shape = (600, 480)
    soft = np.zeros(shape, bool)
    obstacles = np.zeros(shape, bool)
    for _ in range(6):
        r0, c0 = rng.integers(0, 560), rng.integers(0, 440)
        soft[r0 : r0 + rng.integers(20, 120), c0 : c0 + rng.integers(20, 120)] = True
        r0, c0 = rng.integers(0, 580), rng.integers(0, 460)
        obstacles[r0 : r0 + 20, c0 : c0 + 20] = True
    forbidden = []
    for _ in range(int(rng.integers(1, 5))):
        x, y = rng.uniform(0, 24), rng.uniform(0, 30)
        forbidden.append(Region(x, y, rng.uniform(3, 8), rng.uniform(3, 8), owner=9))
    soft |= regions_mask(forbidden, shape, CELL)
    meeting = rng.uniform([2, 2], [22, 28])
    return meeting, soft, obstacles, forbidden


@pytest.mark.parametrize("way_overlap", [0.0, 1.0])
@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4])
def test_candidate_regions_never_overlap_each_other_or_history(seed, way_overlap):
    meeting, soft, obstacles, forbidden = _random_setting(seed)
    area = 21696.637 * CELL**2
    margin = 2.0
    ask = PlacementRequest(meeting, area, margin, 1.0, soft, obstacles, forbidden, CELL)
    regions = candidate_regions(ask, 8, way_overlap=way_overlap)
    assert len(regions) == 8
    for i, a in enumerate(regions):
        assert a.area_m2 == pytest.approx(area)
        assert a.owner is None
        for b in regions[i + 1 :] + forbidden:
            assert not a.overlaps(b, margin_m=margin)
            assert a.separation_m(b) >= margin - 1e-9


def test_candidate_regions_avoid_soft_obstacles():
    shape = (200, 200)  # 10 m x 10 m
    soft = np.zeros(shape, bool)
    soft[:, :100] = True  # the west half is explored
    regions = candidate_regions(
        PlacementRequest((5.0, 5.0), 4.0, 2.0, 1.0, soft, None, [], CELL), 1
    )
    assert regions[0].x_m >= 5.0 - 1e-9  # lies entirely in the unexplored east half
    assert regions[0].x_m <= 5.0 + 2 * CELL  # and as near as it can be
    assert soft[regions[0].mask(shape, CELL)].sum() == 0


def test_shared_way_is_the_swath_overlap_in_metres_of_driving():
    """L = min(a, b, w / sin theta) ahead of the start; L - L^2 sin theta / (2w) metres."""
    w = 2.0
    ways = np.array([[10.0, 0.0], [0.0, 7.0], [-3.0, 0.5], [0.0, 0.0], [10.0 * 0.75**0.5, 5.0]])
    shared = shared_way_m(ways, np.array([4.0, 0.0]), w)
    # collinear: the whole shorter way; a right angle or more: nothing; no way: nothing
    assert shared[:4] == pytest.approx([4.0, 0.0, 0.0, 0.0])
    # 30 degrees (sin 1/2) against a 10 m way at 0 degrees: closer than w for 4 m, 4 - 16 / 8
    assert shared_way_m(ways[4:], np.array([10.0, 0.0]), w) == pytest.approx([2.0])
    assert shared_way_m(ways, np.zeros(2), w) == pytest.approx(np.zeros(5))


def _ways_from(anchor, regions):
    a = np.asarray(anchor, dtype=float)
    near = [np.clip(a, [r.x_m, r.y_m], [r.x2_m, r.y2_m]) for r in regions]
    return np.array(near) - a


def test_way_overlap_spreads_the_ways_of_a_meeting_at_a_wall():
    """Robots met 2 m from the south wall and explored 2 m round: with the convoy term the
    eight regions' ways from the meeting point share fewer metres, margins kept."""
    rows, cols = np.mgrid[0:600, 0:480]
    soft = (cols * CELL - 12.0) ** 2 + (rows * CELL - 2.0) ** 2 <= 4.0
    totals = {}
    for w in (0.0, 1.0):
        ask = PlacementRequest((12.0, 2.0), 45.0, 2.0, 1.0, soft, None, [], CELL)
        regions = candidate_regions(ask, 8, way_overlap=w)
        assert len(regions) == 8
        for i, a in enumerate(regions):
            assert all(a.separation_m(b) >= 2.0 - 1e-9 for b in regions[i + 1 :])
        ways = _ways_from((12.0, 2.0), regions)
        totals[w] = sum(
            shared_way_m(ways[j : j + 1], ways[i], 2.0)[0] for i in range(8) for j in range(i)
        )
    assert totals[1.0] < totals[0.0] - 1.0


def test_candidate_regions_margin_must_be_at_least_2r():
    soft = np.zeros((10, 10), bool)
    with pytest.raises(ValueError, match="2r"):
        PlacementRequest((0, 0), 4.0, 1.9, 1.0, soft, None, [], CELL)  # m < 2r


def test_assignment_beats_greedy_on_a_known_case():
    # 1 m squares A=[0,1]x[0,1], B=[3,4]x[0,1], C=[100,101]x[0,1]; robots on y = 0.
    regions = [Region(0, 0, 1, 1), Region(3, 0, 1, 1), Region(100, 0, 1, 1)]
    robots = np.array([[1.5, 0.0], [-1.0, 0.0], [50.0, 0.0]])
    # nearest-corner distances: R0: A 0.5, B 1.5, C 98.5; R1: A 1, B 4, C 101;
    # R2: A 49, B 46, C 50. Greedy by robot order: R0-A, R1-B, R2-C = 0.5 + 4 + 50 = 54.5.
    # Optimum: R0-B, R1-A, R2-C = 1.5 + 1 + 50 = 52.5.
    assert assign_regions(robots, regions) == [1, 0, 2]


def test_assignment_needs_enough_regions():
    with pytest.raises(ValueError):
        assign_regions(np.zeros((2, 2)), [Region(0, 0, 1, 1)])


def test_fresh_region_direction_points_to_the_unexplored_side():
    shape = (400, 400)  # 20 m x 20 m
    soft = np.zeros(shape, bool)
    soft[:, :240] = True  # explored up to x = 12 m; robot at x = 10 m
    d = fresh_region_direction((10.0, 10.0), soft, None, CELL, max_range_m=8.0)
    assert d == pytest.approx([1.0, 0.0], abs=0.02)
    # the robot has sensed the world's east edge: the outside is not open
    soft[:, :] = True
    soft[:80, :] = False  # the unexplored part is the south strip y < 4 m
    known = np.ones(shape, bool)
    d = fresh_region_direction((10.0, 10.0), soft, None, CELL, known_mask=known, max_range_m=8.0)
    assert d == pytest.approx([0.0, -1.0], abs=0.02)


def test_fresh_region_is_beyond_the_margin_and_off_forbidden_regions():
    shape = (400, 400)
    own = Region(4.0, 4.0, 6.0, 6.0, owner=0)
    other = Region(12.0, 2.0, 6.0, 6.0, owner=1)
    soft = regions_mask([own, other], shape, CELL)
    robot = (9.5, 9.5)
    reg = fresh_region(
        PlacementRequest(robot, 36.0, 2.0, 1.0, soft, None, [own, other], CELL), owner=0
    )
    assert reg.area_m2 == pytest.approx(36.0)
    assert reg.owner == 0
    assert reg.distance_to_m(robot) >= 2.0 - 1e-9
    for f in (own, other):
        assert reg.separation_m(f) >= 2.0 - 1e-9
    assert soft[reg.mask(shape, CELL)].mean() < 0.05


def test_candidate_regions_stay_in_the_world_only_where_its_edge_was_seen():
    shape = (200, 200)  # 10 m x 10 m, nothing explored or soft
    soft = np.zeros(shape, bool)
    meeting = (1.0, 5.0)  # 1 m from the west edge
    ask = PlacementRequest(meeting, 16.0, 2.0, 1.0, soft, None, [], CELL)
    blind = candidate_regions(ask, 1)[0]
    assert blind.contains(meeting) and blind.x_m < -0.5  # robots do not know the world ends
    seen = np.ones(shape, bool)  # ... unless they have sensed the edge
    aware = candidate_regions(ask, 1, known_mask=seen)[0]
    outside = max(0.0, -aware.x_m) * aware.height_m / aware.area_m2
    assert outside < 0.05
