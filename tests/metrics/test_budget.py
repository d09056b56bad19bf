import pytest

from bullet_search.metrics.budget import max_area_cells, search_time_steps

TABLE_II = {
    2: (2141, 86896),
    3: (1421, 58096),
    4: (1061, 43696),
    7: (598, 25176),
    8: (521, 22096),
    10: (413, 17776),
}


@pytest.mark.parametrize("n", sorted(TABLE_II))
def test_table_ii_exactly(n):
    tau = search_time_steps(480, 600, 20, 1, n, 0.6)
    assert (tau, max_area_cells(20, 1, tau)) == TABLE_II[n]


def test_tau_scales_with_k():
    assert search_time_steps(480, 600, 20, 1, 2, 0.5) == 1784  # 0.5 * 3568.58...
    assert search_time_steps(480, 600, 20, 1, 2, 1.0) == 3568
