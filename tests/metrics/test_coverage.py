import numpy as np

from bullet_search.metrics.coverage import CoverageTracker
from bullet_search.world.footprint import Footprint


def fp(r0, c0, free, occ=None):
    free = np.asarray(free, bool)
    return Footprint(r0, c0, free, np.zeros_like(free) if occ is None else np.asarray(occ, bool))


def test_first_sensed_credit_and_overlap():
    truth_free = np.ones((4, 4), bool)
    truth_free[0, 0] = False  # an obstacle never counts even if a footprint calls it free
    t = CoverageTracker(truth_free, 2)
    a = fp(0, 0, np.ones((2, 2)))  # 3 free cells (one is an obstacle)
    b = fp(1, 1, np.ones((2, 2)))  # overlaps a at (1,1)
    gained = t.update([a, b])
    # same step: robot 0 (lowest id) is credited the shared cell
    assert list(gained) == [3, 3]
    assert list(t.coverage_cells) == [3, 3] and list(t.sensed_cells) == [3, 4]
    t.update([b, fp(0, 0, np.zeros((1, 1)))])  # robot 0 now senses robot 1's cells
    assert list(t.coverage_cells) == [3, 3] and list(t.sensed_cells) == [6, 4]
    assert t.union_cells == 6
