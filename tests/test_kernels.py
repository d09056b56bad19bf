"""The compiled kernels against their pure-Python references, exactly (bullet_search/kernels.py).

The C port is imported directly (``bullet_search._kernels``), so these comparisons run with
``BULLET_SEARCH_KERNELS=0`` as well; they skip, with the reason, only when the install built
no extension (no C compiler: the pure-Python install that ``setup.py`` allows). CI's install
builds it.
"""

from __future__ import annotations

import importlib
import math
import os
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

from bullet_search import kernels
from bullet_search.maps.cells import UNKNOWN
from bullet_search.navigation.cell_walks import (
    first_blocked_t,
    first_blocked_t_reference,
    segment_blocked_m_reference,
    xy_to_cells,
)
from bullet_search.navigation.soft_bug import release_components
from bullet_search.strategies.sos.extent import known_sides, sides_of

ROOT = Path(__file__).resolve().parent.parent


def _extension():
    try:
        return importlib.import_module("bullet_search._kernels")
    except ImportError as exc:
        pytest.skip(f"the C kernels were not built at install ({exc})")


def _same(a: float | None, b: float | None) -> bool:
    """Equal answers, None alike, and the same sign of a zero."""
    if a is None or b is None:
        return a is b
    return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)


def _masks(rng: np.random.Generator, trial: int) -> np.ndarray:
    """A random mask: bool, uint8 or a strided view, of 1 to 90 rows and columns."""
    rows, cols = (int(x) for x in rng.integers(1, 90, 2))
    density = float(rng.choice([0.0, 0.001, 0.01, 0.05, 0.3, 1.0]))
    mask = rng.random((rows, cols)) < density
    if trial % 5 == 1:
        return mask.astype(np.uint8)
    if trial % 7 == 2:
        return (rng.random((rows, 2 * cols)) < density)[:, ::2]  # not contiguous
    if trial % 11 == 3:
        return np.asfortranarray(mask)
    return mask


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_first_blocked_t_port_equals_the_reference(seed: int) -> None:
    """Every argument form (6, 7, 8 arguments), inside and outside the grid, zero-length,
    axis-parallel and integer-cornered segments, early stops and array hand-overs."""
    ext = _extension()
    ext._set_reference("first_blocked_t", first_blocked_t_reference)
    rng = np.random.default_rng(seed)
    answers = {"none": 0, "t": 0, "inf": 0}
    for trial in range(120):
        blocked = _masks(rng, trial)
        size = max(blocked.shape)
        for k in range(150):
            span = float(rng.choice([0.5, 2.0, 10.0, 100.0]))
            p = rng.uniform(-5.0, size + 5.0, 2)
            q = p + rng.normal(0.0, span, 2)
            if k % 13 == 0:
                q = p.copy()
            if k % 11 == 0:
                q[0] = p[0]
            if k % 17 == 0:
                p, q = np.round(p), np.round(q)
            stop_t = float(rng.choice([math.inf, float(rng.uniform(0.0, 50.0))]))
            max_pieces = int(rng.choice([0, 1, 3, 16, 64]))
            args = (float(p[0]), float(p[1]), float(q[0]), float(q[1]), blocked, k % 3 == 0)
            for extra in ((), (stop_t,), (stop_t, max_pieces)):
                want = first_blocked_t_reference(*args, *extra)
                got = ext.first_blocked_t(*args, *extra)
                assert _same(got, want), (args[:4], blocked.shape, extra, got, want)
                answers["none" if want is None else "inf" if want == math.inf else "t"] += 1
    assert min(answers.values()) > 1000, answers  # every kind of answer exercised


def test_first_blocked_t_port_hands_what_it_does_not_handle_to_the_reference() -> None:
    """Masks of floats, of the wrong rank or not arrays, and non-finite points: the
    reference's answer or the reference's own error."""
    ext = _extension()
    ext._set_reference("first_blocked_t", first_blocked_t_reference)
    grid = np.zeros((4, 4))
    grid[1, 2] = 1.0
    assert ext.first_blocked_t(0.5, 1.5, 3.5, 1.5, grid, False) == 1.5  # float cells
    with pytest.raises(ValueError, match="NaN"):
        ext.first_blocked_t(math.nan, 0.5, 2.5, 1.5, grid.astype(bool), False)
    with pytest.raises(ValueError):
        ext.first_blocked_t(0.5, 0.5, 2.5, 1.5, np.zeros(5, dtype=bool), False)
    with pytest.raises(AttributeError):
        ext.first_blocked_t(0.5, 0.5, 2.5, 1.5, [[0, 1], [1, 0]], False)
    assert first_blocked_t(0.5, 1.5, 3.5, 1.5, grid.astype(bool), False) == 1.5


@pytest.mark.parametrize("seed", [0, 1])
def test_segment_blocked_m_port_equals_the_reference(seed: int) -> None:
    """Points as arrays and as tuples, several cell sizes, segments in and beyond the grid."""
    ext = _extension()
    ext._set_reference("segment_blocked_m", segment_blocked_m_reference)
    rng = np.random.default_rng(10 + seed)
    verdicts = []
    for trial in range(150):
        blocked = _masks(rng, trial)
        cell_m = float(rng.choice([0.05, 0.1, 0.5, 1.0]))
        size_m = max(blocked.shape) * cell_m
        for k in range(150):
            a = rng.uniform(-3.0, size_m + 3.0, 2)
            b = a + rng.normal(0.0, float(rng.choice([0.1, 1.0, 10.0])), 2)
            if k % 9 == 0:
                b = a.copy()
            points = (tuple(a.tolist()), tuple(b.tolist())) if k % 7 == 0 else (a, b)
            want = segment_blocked_m_reference(*points, blocked, cell_m)
            assert ext.segment_blocked_m(*points, blocked, cell_m) is want, (points, cell_m)
            verdicts.append(want)
    assert 0.05 < np.mean(verdicts) < 0.95  # both verdicts exercised, thousands of each
    with pytest.raises(ZeroDivisionError):  # the reference's own error
        ext.segment_blocked_m((0.0, 0.0), (1.0, 1.0), np.zeros((3, 3), bool), 0.0)
    assert ext.segment_blocked_m(("0.05", 0.05), (0.25, 0.05), np.ones((3, 3)), 0.1)


@pytest.mark.parametrize("seed", [0, 1])
def test_boundary_trace_port_equals_the_reference(seed: int) -> None:
    """Distance Bug's boundary following on random maps: every field of the outcome (points,
    leave point, reason, d_min, steps, walked), both sides, with and without a budget, a
    sensor range and blocked outside cells."""
    from bullet_search.navigation.bug_grid import BugGrid
    from bullet_search.navigation.distance_bug import _DistanceBug

    ext = _extension()
    rng = np.random.default_rng(20 + seed)
    reasons: dict[str, int] = {}
    for trial in range(150):
        blocked = _masks(rng, trial).astype(bool)
        if trial % 3 == 0:  # blobs: boundaries worth following
            blocked = cv2.dilate(blocked.view(np.uint8), np.ones((3, 3), np.uint8)).view(bool)
        grid = BugGrid(blocked, outside_blocked=trial % 4 == 0)
        rows, cols = blocked.shape
        for k in range(20):
            goal = rng.uniform(-3.0, max(rows, cols) + 3.0, 2)
            sensor = float(rng.choice([math.inf, 3.0, 12.0]))
            bug = _DistanceBug(grid, goal, sensor, 0.5, 30, "auto")
            cell = (int(rng.integers(-1, rows + 1)), int(rng.integers(-1, cols + 1)))
            side = "left" if k % 2 else "right"
            limit = int(rng.choice([0, 5, 60, 400]))
            budget = float(rng.choice([math.inf, 4.0, 25.0]))
            d_min = float(rng.uniform(0.0, 40.0))
            want = bug._trace_reference(cell, side, d_min, limit, budget)
            with pytest.MonkeyPatch.context() as mp:  # the port, also under KERNELS=0
                mp.setattr(kernels, "compiled", ext)
                got = bug._trace(cell, side, d_min, limit, budget)
            assert got.points == want.points, (trial, k)
            assert (got.reason, got.d_min, got.steps, got.walked) == (
                want.reason,
                want.d_min,
                want.steps,
                want.walked,
            ), (trial, k)
            if want.leave is None:
                assert got.leave is None
            else:
                assert got.leave is not None and got.leave.tolist() == want.leave.tolist()
            reasons[want.reason] = reasons.get(want.reason, 0) + 1
    assert set(reasons) == {"leave", "enclosed", "unreachable", "length", "limit"}, reasons


def _release_by_labels(soft: np.ndarray, points_m: list, cell_m: float) -> np.ndarray:
    """The former ``release_components``: label the map, drop the points' labels."""
    soft = np.asarray(soft, dtype=bool)
    n, labels = cv2.connectedComponents(soft.astype(np.uint8), connectivity=8)
    if n <= 1:
        return soft.copy()
    kept = np.ones(n, dtype=bool)
    for p in points_m:
        rows, cols = xy_to_cells(np.asarray(p, dtype=float).reshape(1, 2), cell_m)
        r, c = int(rows[0]), int(cols[0])
        if 0 <= r < soft.shape[0] and 0 <= c < soft.shape[1] and labels[r, c] > 0:
            kept[labels[r, c]] = False
    return soft & kept[labels] if not kept.all() else soft.copy()


def test_release_components_by_flood_fill_equals_labelling() -> None:
    rng = np.random.default_rng(3)
    released = 0
    for trial in range(1500):
        soft = _masks(rng, trial).astype(bool)
        points = [rng.uniform(-2.0, 50.0, 2) for _ in range(int(rng.integers(0, 4)))]
        want = _release_by_labels(soft, points, 0.5)
        got = release_components(soft, points, 0.5)
        assert got.dtype == bool and got.shape == soft.shape
        assert np.array_equal(got, want), trial
        assert not np.shares_memory(got, soft)  # a new mask, the caller's untouched
        released += int(np.count_nonzero(soft) - np.count_nonzero(got))
    assert released > 10_000


def test_sides_of_bytes_equal_known_sides() -> None:
    rng = np.random.default_rng(4)
    seen = set()
    for trial in range(800):
        rows, cols = (int(x) for x in rng.integers(1, 40, 2))
        cells = np.zeros((rows, cols), dtype=np.uint8)
        for _ in range(int(rng.integers(0, 4))):  # a few known cells, some on an edge
            cells[rng.integers(0, rows), rng.integers(0, cols)] = rng.integers(1, 3)
        if trial % 4 == 0:
            cells[:, int(rng.integers(0, cols))] = 1
        want = known_sides(cells != UNKNOWN)
        assert sides_of(cells) == want
        assert sides_of(cells.astype(np.int16)) == want  # other dtypes: the .any() path
        assert sides_of(np.asfortranarray(cells)) == want
        seen.add(want)
    assert len(seen) == 16  # every combination of the four sides


@pytest.mark.parametrize(
    ("value", "path"), [("0", "pure Python: BULLET_SEARCH_KERNELS=0"), ("1", "compiled")]
)
def test_environment_variable_selects_the_path(value: str, path: str) -> None:
    """``BULLET_SEARCH_KERNELS`` decides, per process, and ``--version`` says which."""
    if value == "1":
        _extension()
    env = {**os.environ, kernels.ENV_VAR: value, "PYTHONPATH": str(ROOT)}
    code = (
        "from bullet_search.navigation import cell_walks as w;"
        "from bullet_search.cli.main import main;"
        "print(w.first_blocked_t is w.first_blocked_t_reference); main(['--version'])"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120
    )
    reference, version = out.stdout.splitlines()
    assert reference == str(value == "0")
    assert version.startswith("bullet-search ") and path in version, version
