"""render.panel / overlays / style: geometry, colours and overlays of the map panel."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bullet_search.render import style
from bullet_search.render.info import InfoColumn
from bullet_search.render.overlays import parse_overlays, sector_polygon_m
from bullet_search.render.panel import (
    SEPARATOR_PX,
    FrameLayout,
    FrameState,
    MapGeometry,
    MapPanel,
    compose,
)


def test_geometry_maps_world_corners_to_pixel_corners():
    g = MapGeometry(24.0, 30.0, 480)
    assert g.size == (384, 480) and g.px_per_m == 16.0
    px = g.to_px(np.array([[0.0, 0.0], [24.0, 30.0], [12.0, 15.0]]))
    np.testing.assert_allclose(px, [[0, 480], [384, 0], [192, 240]])


def test_layout_sizes_are_even_and_add_up():
    for with_camera in (False, True):
        lay = FrameLayout(8.0, 6.0, 240, with_camera)
        panels = (2 if with_camera else 1) * lay.map.width_px + lay.info_width_px
        assert lay.size == (panels + SEPARATOR_PX * (2 if with_camera else 1), 240)
        assert lay.size[0] % 2 == 0
    assert FrameLayout(24.0, 30.0, 480, True).size == (384 + 2 + 384 + 2 + 264, 480)


def test_scale_bar_length_is_round_and_at_most_a_quarter():
    assert style.scale_bar_length_m(24.0) == 5.0
    assert style.scale_bar_length_m(8.0) == 2.0
    assert style.scale_bar_length_m(3.0) == 0.5
    assert style.scale_bar_length_m(100.0) == 20.0
    assert style.format_length(0.5) == "50 cm" and style.format_length(5.0) == "5 m"


def test_owner_image_uses_the_robot_palette():
    owner = np.array([[-1, 0], [1, 2]], np.int16)
    obstacles = np.array([[False, False], [False, True]])
    img = style.owner_image(owner, obstacles, n_robots=3)
    assert tuple(img[0, 0]) == style.UNKNOWN_RGB
    assert tuple(img[1, 1]) == style.OBSTACLE_RGB
    blend = np.rint(0.55 * np.array(style.FREE_RGB) + 0.45 * np.array(style.robot_rgb(1)))
    assert tuple(img[1, 0]) == tuple(blend.astype(int))


def test_background_pixels_follow_cells_north_up():
    """A cell explored by robot 1 in the lower-left shows robot 1's tint at the panel's
    lower-left; an obstacle cell in the upper-right shows the obstacle shade there."""
    rows, cols = 60, 80  # 4 m x 3 m at 0.05 m
    obstacles = np.zeros((rows, cols), bool)
    obstacles[-10:, -10:] = True  # upper right (high y)
    owner = np.full((rows, cols), -1, np.int16)
    owner[:10, :10] = 1  # lower left (low y)
    panel = MapPanel(obstacles, 0.05, 240, n_robots=2)
    bg = panel.background(owner)
    assert bg.shape == (240, 320, 3)
    tint = style.bgr(tuple(int(v) for v in style.owner_palette(2)[2]))
    assert tuple(bg[235, 5]) == tint  # bottom-left pixel
    assert tuple(bg[5, 315]) == style.bgr(style.OBSTACLE_RGB)  # top-right pixel
    assert tuple(bg[120, 160]) == style.bgr(style.UNKNOWN_RGB)


def state(owner, poses, **kw):
    n = len(poses)
    return FrameState(
        step=5,
        steps_total=10,
        dt_s=0.1,
        owner=owner,
        trails_m=np.stack([poses[:, :2]] * 2),
        poses=poses,
        coverage_pct=np.full(n, 10.0),
        union_pct_of_free=5.0,
        **kw,
    )


def test_robots_are_drawn_in_their_colours_where_they_are():
    obstacles = np.zeros((60, 80), bool)
    panel = MapPanel(obstacles, 0.05, 240, n_robots=2, robot_radius_m=0.15)
    poses = np.array([[1.0, 1.0, 0.0], [3.0, 2.0, math.pi / 2]])
    img = panel.draw(state(np.full((60, 80), -1, np.int16), poses))
    g = panel.geometry
    for i, (x, y, _) in enumerate(poses):
        px, py = g.to_px(np.array([x, y]))
        # a pixel inside the disc, off the heading tick
        assert tuple(img[int(py) + 3, int(px) - 3]) == style.bgr(style.robot_rgb(i))


def test_overlays_parse_both_spellings_and_skip_broken_entries():
    outputs = {
        "sectors": [
            {"owner": 0, "apex_m": [1, 2], "start_rad": 0.5, "end_rad": 2.0, "step": 3},
            {"owner": 1, "apex": [1, 2], "start_angle": 2.0, "end_angle": 2.0 + 2 * math.pi},
            {"owner": None, "apex_m": [1, 2], "start_rad": 0, "end_rad": 1},
        ],
        "regions": [
            {"owner": 2, "lower_left_m": [1, 1], "width_m": 2, "height_m": 3, "step": 40},
            {"owner": 1, "x_m": 0.5, "y_m": 0.5, "width_m": 1, "height_m": 1},
            {"owner": 1, "width_m": 1},
        ],
        "rendezvous": [{"point_m": [4, 5], "step": 90}],
    }
    ov = parse_overlays(outputs, [{"step": 12, "position_m": [3, 3]}, {"step": 2}])
    assert len(ov.sectors) == 2 and ov.sectors[0].width_rad == pytest.approx(1.5)
    assert ov.sectors[1].width_rad == pytest.approx(2 * math.pi)
    assert [(r.x_m, r.y_m, r.owner) for r in ov.regions] == [(1.0, 1.0, 2), (0.5, 0.5, 1)]
    assert len(ov.meetings) == 1 and ov.rendezvous[0].step == 90
    early = ov.until(20)
    assert len(early.sectors) == 2 and len(early.regions) == 1  # the step-40 region is later
    assert early.meetings and not early.rendezvous
    assert ov.kinds() == {"sectors", "regions", "rendezvous", "meetings"}


def test_sector_polygon_spans_its_angles():
    ov = parse_overlays(
        {"sectors": [{"owner": 0, "apex_m": [0, 0], "start_rad": 0.0, "end_rad": math.pi / 2}]}
    )
    poly = np.array(sector_polygon_m(ov.sectors[0], 10.0))
    np.testing.assert_allclose(poly[0], [0, 0])
    np.testing.assert_allclose(poly[1], [10, 0], atol=1e-9)
    np.testing.assert_allclose(poly[-1], [0, 10], atol=1e-9)
    assert np.all(np.hypot(*poly[1:].T) == pytest.approx(10.0))


def test_sector_tint_and_region_outline_land_in_the_owner_colour():
    obstacles = np.zeros((60, 80), bool)
    panel = MapPanel(obstacles, 0.05, 240, n_robots=2)
    ov = parse_overlays(
        {
            "sectors": [{"owner": 1, "apex_m": [0.0, 0.0], "start_rad": 0.0, "end_rad": 0.3}],
            "regions": [{"owner": 0, "lower_left_m": [2.0, 1.0], "width_m": 1.0, "height_m": 1.0}],
        }
    )
    far = np.array([[3.9, 2.9, 0.0]])
    img = panel.draw(state(np.full((60, 80), -1, np.int16), far, overlays=ov)).astype(int)
    g = panel.geometry
    inside = g.to_px(np.array([3.0, 0.3])).astype(int)  # bearing 0.1 rad: inside the wedge
    outside = g.to_px(np.array([1.0, 2.5])).astype(int)
    grey = np.array(style.bgr(style.UNKNOWN_RGB))
    assert np.array_equal(img[outside[1], outside[0]], grey)
    expect = (1 - style.SECTOR_ALPHA) * grey + style.SECTOR_ALPHA * np.array(
        style.bgr(style.robot_rgb(1))
    )
    assert np.abs(img[inside[1], inside[0]] - expect).max() <= 2
    edge = g.to_px(np.array([2.0, 1.5])).astype(int)  # on the region's left side
    assert np.array_equal(img[edge[1], edge[0]], style.bgr(style.robot_rgb(0)))


def test_info_column_legend_grows_with_overlays_and_compose_stacks():
    info = InfoColumn(240, 2, 220)
    s = state(np.full((4, 4), -1, np.int16), np.zeros((2, 3)))
    a = info.draw(s)
    assert a.shape == (240, 220, 3) and "meetings" not in info.legend_kinds
    s.overlays = parse_overlays({}, [{"step": 1, "position_m": [1, 1]}])
    info.draw(s)
    assert "meetings" in info.legend_kinds
    frame = compose([np.zeros((240, 10, 3), np.uint8), a])
    assert frame.shape == (240, 10 + SEPARATOR_PX + 220, 3)


def test_overlays_skip_what_is_not_a_finite_sane_number():
    """A replayed result.json may hold anything: entries with non-numbers, non-finite or
    absurd sizes, fractional or negative owners and steps are dropped, never drawn or raised."""
    bad_numbers = ["x", None, True, math.inf, -math.nan, 1e300, [1], {"a": 1}]
    regions = [
        {"owner": 0, "lower_left_m": [v, 1], "width_m": 1, "height_m": 1} for v in bad_numbers
    ]
    regions += [
        {"owner": 0, "lower_left_m": [1, 1], "width_m": v, "height_m": 1} for v in bad_numbers
    ]
    regions += [
        {"owner": v, "lower_left_m": [1, 1], "width_m": 1, "height_m": 1}
        for v in (-1, 0.5, "a", True, math.inf)
    ]
    regions.append({"owner": 1, "lower_left_m": [1, 1], "width_m": 2, "height_m": 1, "step": "s"})
    sectors = [{"owner": 0, "apex_m": [0, 0], "start_rad": v, "end_rad": 1} for v in bad_numbers]
    outputs = {"regions": regions, "sectors": sectors, "margins": "not a list", "rendezvous": 5}
    ov = parse_overlays(outputs, [{"position_m": [math.nan, 0]}, "meeting", 3])
    assert [(r.owner, r.width_m, r.step) for r in ov.regions] == [(1, 2.0, None)]
    assert ov.sectors == [] and ov.margins == [] and ov.rendezvous == [] and ov.meetings == []
    assert parse_overlays([1, 2], "zz").kinds() == set()  # type: ignore[arg-type]
