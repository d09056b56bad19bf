"""What follows a region (strategies/sos/succession.py): remnants, a fresh region or roaming."""

from __future__ import annotations

import numpy as np
import pytest

from bullet_search.maps.cells import FREE, UNKNOWN
from bullet_search.maps.occupancy import OccupancyMap
from bullet_search.strategies.base import RobotView
from bullet_search.strategies.sos import SOSStrategy
from bullet_search.strategies.sos.formulas import region_area_cells
from bullet_search.strategies.sos.planning import AgentMasks
from bullet_search.strategies.sos.region import Region
from bullet_search.strategies.sos.robot_setup import RobotSetup
from bullet_search.strategies.sos.sos_params import sos_params
from bullet_search.strategies.sos.succession import (
    Fresh,
    RegionEnd,
    Remnants,
    Roam,
    Succession,
    partly_inaccessible,
)
from tests.strategies.helpers import make_context

CELL = 0.05
SHAPE = (200, 300)  # 10 m x 15 m
TAU = 300
OPEN = (False, False, False, False)  # no side of the world sensed


def _succession(**params):
    ctx = make_context(SHAPE, 2, TAU, 13256, CELL, SOSStrategy, **params)
    p, margin_m = sos_params(ctx)
    return ctx, Succession(RobotSetup(0, ctx, np.random.default_rng(0), p, margin_m, 2 * margin_m))


def _view(xy, cells: np.ndarray, step: int) -> RobotView:
    occ = OccupancyMap(SHAPE, CELL)
    occ.replace(cells)
    return RobotView(0, step, np.array([xy[0], xy[1], 0.0]), occ)


def _explored(x0_m, y0_m, x1_m, y1_m) -> np.ndarray:
    cells = np.full(SHAPE, UNKNOWN, dtype=np.uint8)
    cells[round(y0_m / CELL) : round(y1_m / CELL), round(x0_m / CELL) : round(x1_m / CELL)] = FREE
    return cells


def test_too_little_time_left_roams_and_a_second_try_in_the_same_step_is_counted_apart():
    ctx, succ = _succession()
    region = Region(2.0, 2.0, 3.0, 3.0, owner=0)
    cells = _explored(2.0, 2.0, 5.0, 5.0)  # the region done: no remnants either way
    late = _view((3.5, 3.5), cells, step=TAU - 30)  # fewer than fresh_min_steps = 40 left
    masks = AgentMasks(ctx)
    out = succ.after(RegionEnd(late, region, None, masks, [], [], OPEN), seeds=False)
    assert out == Roam("time") and succ.refused == {"time": 1} and succ.fresh_regions == 0
    early = _view((3.5, 3.5), cells, step=100)
    first = succ.after(RegionEnd(early, region, None, masks, [], [], OPEN), seeds=False)
    assert isinstance(first, Fresh) and succ.fresh_regions == 1
    again = succ.after(RegionEnd(early, region, None, masks, [], [], OPEN), seeds=False)
    assert again == Roam("again") and succ.refused == {"time": 1, "again": 1}


def test_a_fresh_region_lies_beyond_the_explored_region():
    ctx, succ = _succession()
    region = Region(2.0, 2.0, 3.0, 3.0, owner=0)
    view = _view((4.5, 3.5), _explored(0.0, 0.0, 5.0, 10.0), step=100)  # the west third known
    end = RegionEnd(view, region, None, AgentMasks(ctx), [], [region], OPEN)
    out = succ.after(end, seeds=False)
    assert isinstance(out, Fresh)
    fresh = out.plan.region
    # in the unexplored part, the complement of B (placed on a continuous ring: within a cell)
    assert fresh.x_m >= 5.0 - CELL
    assert fresh.separation_m(region) >= 2.0 - 1e-9  # a margin m from the robot's own region
    # eq. 7 with t the time spent (step 100 of tau; sizing="eq7"), not after the way there
    c = ctx
    area = region_area_cells(c.r_cells, c.gamma, c.tau_steps, 100) * c.cell_m**2
    assert fresh.area_m2 == pytest.approx(area, rel=1e-6)


def test_remnants_first_then_at_most_seed_rounds_rounds_per_region():
    ctx, succ = _succession(seed_rounds=1)
    region = Region(2.0, 2.0, 4.0, 4.0, owner=0)
    cells = _explored(2.0, 2.0, 6.0, 6.0)
    cells[40:80, 80:120] = UNKNOWN  # its north-east quarter (x 4-6, y 2-4 m) still unknown
    view = _view((3.0, 5.0), cells, step=50)
    masks = AgentMasks(ctx)
    out = succ.after(RegionEnd(view, region, None, masks, [], [region], OPEN))
    assert isinstance(out, Remnants) and len(out.points) > 0
    assert (out.points[:, 0] >= 4.0 - 1e-9).all() and (out.points[:, 1] <= 4.0 + 1e-9).all()
    assert succ.remnant_rounds == 1
    second = succ.after(RegionEnd(view, region, None, masks, [], [region], OPEN))
    assert not isinstance(second, Remnants)  # one round only: a fresh region or roaming now
    succ.new_region()
    later = _view((3.0, 5.0), cells, step=51)
    third = succ.after(RegionEnd(later, region, None, masks, [], [region], OPEN))
    assert isinstance(third, Remnants) and succ.remnant_rounds == 2


@pytest.mark.parametrize(
    ("region", "expected"),
    [(Region(2.0, 2.0, 3.0, 3.0), False), (Region(13.0, 2.0, 3.0, 3.0), True)],
)
def test_a_region_reaching_beyond_the_grid_is_partly_inaccessible(region, expected):
    assert partly_inaccessible(region, None, SHAPE, CELL) is expected  # the grid is 15 x 10 m


def test_beyond_an_unsensed_side_a_region_is_not_known_to_be_partly_inaccessible():
    # the region sticks out 1 m east of the 15 m grid: known only once the east side was sensed
    region = Region(13.0, 2.0, 3.0, 3.0)
    south_north_west = (True, True, True, False)
    assert partly_inaccessible(region, None, SHAPE, CELL, south_north_west) is False
    assert partly_inaccessible(region, None, SHAPE, CELL, (False, False, False, True)) is True
