"""Exact-value tests for core code that mutation testing showed the suite did not pin down.

Every other test runs with γ = 1 (the paper's setting), where 2γ and 2/γ agree, and never
looks at the tracker's initial arrays: these do.
"""

from __future__ import annotations

import math

import numpy as np

from bullet_search.metrics.budget import max_area_cells, search_time_steps
from bullet_search.metrics.coverage import CoverageTracker


def test_tau_with_a_motion_scale_other_than_one():
    # τ = k (w h / (2 γ r N) − π r / (2 γ)) = 0.5 (40000 / 80 − 10 π / 4) = 246.07
    assert search_time_steps(200, 200, 10, 2.0, 2, 0.5) == 246
    assert search_time_steps(200, 200, 10, 0.5, 2, 0.5) == math.floor(0.5 * (2000 - 10 * math.pi))


def test_tau_is_never_negative():
    assert search_time_steps(10, 10, 20, 1.0, 1, 1.0) == 0  # 100 / 40 − 10 π < 0


def test_area_bound_with_a_motion_scale_other_than_one():
    # A(τ) = π r² + 2 γ r τ = 314.16 + 2 * 2 * 10 * 100
    assert max_area_cells(10, 2.0, 100) == 4314
    assert max_area_cells(10, 0.5, 100) == 1314


def test_tracker_starts_empty_with_exact_types():
    free = np.ones((4, 5), dtype=bool)
    tracker = CoverageTracker(free, 3)
    assert tracker.first_by.shape == (4, 5) and tracker.first_by.dtype == np.int16
    assert (tracker.first_by == -1).all()
    assert tracker.sensed.shape == (3, 4, 5) and tracker.sensed.dtype == bool
    assert not tracker.sensed.any()
    for counts in (tracker.coverage_cells, tracker.sensed_cells):
        assert counts.dtype == np.int64 and counts.tolist() == [0, 0, 0]
    assert tracker.union_cells == 0 and isinstance(tracker.union_cells, int)
