import numpy as np

from bullet_search.maps.cells import FREE, OCCUPIED, UNKNOWN
from bullet_search.maps.occupancy import OccupancyMap
from bullet_search.world.footprint import Footprint


def test_integrate_marks_free_and_occupied_and_keeps_obstacles():
    m = OccupancyMap((5, 5), 0.05)
    free = np.zeros((3, 3), bool)
    free[:, :2] = True
    occ = np.zeros((3, 3), bool)
    occ[:, 2] = True
    assert m.integrate(Footprint(1, 1, free, occ)) == 9
    assert m.cells[1, 1] == FREE and m.cells[1, 3] == OCCUPIED and m.cells[0, 0] == UNKNOWN
    rev = m.obstacle_revision
    # a later free reading never clears a known obstacle
    assert m.integrate(Footprint(1, 1, np.ones((3, 3), bool), np.zeros((3, 3), bool))) == 0
    assert m.cells[1, 3] == OCCUPIED and m.obstacle_revision == rev
    assert m.cell_of(np.array([0.12, 0.07])) == (1, 2)
