"""min_cost_assignment against brute force and against scipy.optimize's Hungarian solver."""

import itertools

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from bullet_search.coordination.assignment import min_cost_assignment


def _brute_force_min(cost: np.ndarray) -> tuple[float, list[tuple[int, ...]]]:
    n_rows, n_cols = cost.shape
    totals = {
        cols: float(cost[np.arange(n_rows), list(cols)].sum())
        for cols in itertools.permutations(range(n_cols), n_rows)
    }
    best = min(totals.values())
    return best, [c for c, t in totals.items() if t <= best + 1e-12]


@pytest.mark.parametrize("seed", range(40))
def test_the_assignment_is_a_minimum_over_every_injective_mapping(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n_rows = int(rng.integers(1, 6))
    n_cols = n_rows + int(rng.integers(0, 3))
    # integer costs with zeros and negatives make ties and zero entries common
    cost = rng.integers(-3, 4, size=(n_rows, n_cols)).astype(float)
    rows, cols = min_cost_assignment(cost)
    best, argmins = _brute_force_min(cost)
    assert rows.tolist() == list(range(n_rows))
    assert len(set(cols.tolist())) == n_rows
    assert cost[rows, cols].sum() == pytest.approx(best, abs=1e-12)
    assert tuple(cols.tolist()) in argmins


@pytest.mark.parametrize("seed", range(20))
def test_a_unique_minimum_is_the_one_linear_sum_assignment_finds(seed: int) -> None:
    rng = np.random.default_rng(100 + seed)
    n = int(rng.integers(2, 17))
    cost = rng.random((n, n + int(rng.integers(0, 4)))) * 30.0  # distances in metres
    rows, cols = min_cost_assignment(cost)
    ref_rows, ref_cols = linear_sum_assignment(cost)
    assert rows.tolist() == ref_rows.tolist()
    assert cols.tolist() == ref_cols.tolist()


def test_a_known_case_takes_the_crossing_that_costs_less_in_total() -> None:
    # greedy (row 0 takes its cheapest column 0) would cost 1 + 10 = 11
    cost = np.array([[1.0, 2.0], [3.0, 10.0]])
    rows, cols = min_cost_assignment(cost)
    assert cols.tolist() == [1, 0]  # 2 + 3 = 5 < 1 + 10 = 11


@pytest.mark.parametrize(
    ("cost", "message"),
    [
        (np.ones((3, 2)), "3 rows cannot be assigned to 2 columns"),
        (np.array([[1.0, np.nan]]), "NaN or infinite"),
        (np.array([[1.0, np.inf]]), "NaN or infinite"),
        (np.ones(3), "must be 2-D"),
    ],
)
def test_an_impossible_or_invalid_cost_matrix_is_refused(cost: np.ndarray, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        min_cost_assignment(cost)


def test_no_rows_is_an_empty_assignment() -> None:
    rows, cols = min_cost_assignment(np.zeros((0, 3)))
    assert rows.size == 0 and cols.size == 0
