"""The one detour planner (``zigzag_hooks.BugDetour``) and its declared rules, on known walls."""

from __future__ import annotations

import numpy as np

from bullet_search.navigation.cell_walks import polyline_blocked_m
from bullet_search.navigation.distance_bug import distance_bug_path
from bullet_search.navigation.zigzag_hooks import BugDetour, DetourRules
from bullet_search.strategies.sos.planning import string_pull

CELL = 0.1
SHAPE = (80, 100)  # 10 m x 8 m
POS, TARGET = np.array([3.0, 5.0]), np.array([7.0, 5.0])


def _wall(row0: int, row1: int) -> np.ndarray:
    """A wall at x = 5.0-5.2 m from y = row0 / 10 to row1 / 10 m, between robot and target."""
    blocked = np.zeros(SHAPE, dtype=bool)
    blocked[row0:row1, 50:52] = True
    return blocked


def _length_m(path: np.ndarray) -> float:
    pts = np.vstack([POS, path])
    return float(np.hypot(*np.diff(pts, axis=0).T).sum())


def test_the_shorter_rule_traces_both_sides_and_keeps_the_side_for_its_target():
    blocked = _wall(10, 70)  # y 1..7 m: over the top (2 m up) is shorter than under (4 m down)
    detour = BugDetour(CELL, 3_000, DetourRules(sides="shorter"))
    first = detour.path(POS, TARGET, blocked, (0, 0))
    assert first is not None and first[:, 1].max() > 7.0 and first[:, 1].min() > 4.9
    both = [distance_bug_path(POS, TARGET, blocked, CELL, 3_000, side=s) for s in ("left", "right")]
    assert _length_m(first) == min(b.length_m for b in both)
    # the wall grows to the top edge: under it (y < 3) is now the shorter way
    blocked = _wall(30, 80)
    detour.reset()  # the cached path is dropped, the side chosen for (0, 0) is not
    kept = detour.path(POS, TARGET, blocked, (0, 0))
    assert kept is not None and kept[:, 1].max() > 8.0  # still over the top, beyond the grid
    fresh = detour.path(POS, TARGET, blocked, (0, 1))  # a new target: both sides again
    assert fresh is not None and fresh[:, 1].min() < 3.0 and fresh[:, 1].max() < 5.1


def _block_last_leg(blocked: np.ndarray, path: np.ndarray) -> np.ndarray:
    mid = (path[-2] + path[-1]) / 2.0
    seen = blocked.copy()
    seen[int(mid[1] / CELL), int(mid[0] / CELL)] = True
    return seen


def test_keep_while_leg_hands_back_the_rest_while_the_next_leg_is_clear():
    blocked = _wall(10, 70)
    by_leg = BugDetour(CELL, 3_000, DetourRules(keep_while="leg"))
    by_path = BugDetour(CELL, 3_000, DetourRules(keep_while="path"))
    first = by_leg.path(POS, TARGET, blocked, (0, 0))
    assert first is not None and len(first) >= 3
    assert np.array_equal(by_path.path(POS, TARGET, blocked, (0, 0)), first)  # same plan
    seen = _block_last_leg(blocked, first)  # a cell sensed on the last leg, not the first
    assert polyline_blocked_m(np.vstack([POS, first]), seen, CELL)
    assert np.array_equal(by_leg.path(POS, TARGET, seen, (0, 0)), first) and by_leg.replans == 0
    again = by_path.path(POS, TARGET, seen, (0, 0))
    assert by_path.replans == 1 and again is not None
    assert not polyline_blocked_m(np.vstack([POS, again]), seen, CELL)


def test_the_pull_hook_shortens_a_traced_path_and_keeps_it_clear():
    blocked = _wall(10, 70)
    calls = []

    def pull(start: np.ndarray, rest: np.ndarray, avoid: np.ndarray, cell_m: float) -> np.ndarray:
        calls.append((start.copy(), len(rest), cell_m))
        return string_pull(start, rest, avoid, cell_m)

    raw = BugDetour(CELL, 3_000).path(POS, TARGET, blocked, (0, 0))
    pulled = BugDetour(CELL, 3_000, DetourRules(pull=pull)).path(POS, TARGET, blocked, (0, 0))
    assert raw is not None and pulled is not None
    assert len(calls) == 1 and np.allclose(calls[0][0], POS) and calls[0][1:] == (len(raw), CELL)
    assert len(pulled) < len(raw) and _length_m(pulled) < _length_m(raw)
    assert np.allclose(pulled[-1], raw[-1])  # the same end, the lane point
    assert not polyline_blocked_m(np.vstack([POS, pulled]), blocked, CELL)
