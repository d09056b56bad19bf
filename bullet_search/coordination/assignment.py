"""Minimum-cost assignment of rows to columns (the Hungarian problem) for SOS meetings.

SOS's leader gives each member a region by it (``strategies/sos/placement.py``, costs = the
distance from each robot to its region's nearest corner). Solved with
``scipy.sparse.csgraph.min_weight_full_bipartite_matching`` (LAPJVsp, Crouse 2016) on the
dense cost matrix: the same minimum as ``scipy.optimize.linear_sum_assignment``, and
``scipy.sparse`` is imported by every planning run anyway (the grid's Dijkstra,
``navigation/planner.py``), while importing ``scipy.optimize`` and ``scipy.ndimage`` is a cost
of its own per process (``benchmarks/results-timings.md``).

Where the minimum is not unique the two solvers may pick different minimisers. Distance costs
almost never tie: over 60 SOS runs (world1-3 and open, N = 2, 8, 10, seeds 3-7) the two agreed
on all 1638 assignments. ARS's and PRS's sector costs are angles, whose sums tie often (two
robots on the same side of two bisectors), so ``coordination/sectors.py`` keeps
``linear_sum_assignment`` and its recorded tie-break.
"""

from __future__ import annotations

import numpy as np


def min_cost_assignment(cost: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rows and columns of a minimum-cost assignment of every row to a distinct column.

    ``cost`` is a finite (rows, cols) matrix with rows <= cols; the rows come back in
    ascending order, as ``linear_sum_assignment`` returns them. A constant added to every
    entry leaves the minimiser unchanged (every full assignment has ``rows`` entries), so the
    matrix is shifted to be positive: the sparse solver reads a zero as a missing edge.
    """
    cost = np.asarray(cost, dtype=np.float64)
    if cost.ndim != 2:
        raise ValueError(f"the cost matrix must be 2-D, got shape {cost.shape}")
    n_rows, n_cols = cost.shape
    if n_rows > n_cols:
        raise ValueError(f"{n_rows} rows cannot be assigned to {n_cols} columns")
    if n_rows == 0:
        return np.zeros(0, dtype=np.intp), np.zeros(0, dtype=np.intp)
    if not np.isfinite(cost).all():
        raise ValueError("the cost matrix has a NaN or infinite entry")
    from scipy.sparse import csr_matrix  # lazy, as in navigation/planner.py
    from scipy.sparse.csgraph import min_weight_full_bipartite_matching

    shifted = cost - cost.min() + 1.0
    rows, cols = min_weight_full_bipartite_matching(csr_matrix(shifted))
    order = np.argsort(rows)
    return np.asarray(rows, dtype=np.intp)[order], np.asarray(cols, dtype=np.intp)[order]
