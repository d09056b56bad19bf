"""Exact-value tests for core code that mutation testing showed the suite did not pin down.

Every other test runs with γ = 1 (the paper's setting), where 2γ and 2/γ agree, and never
looks at the tracker's initial arrays: these do.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from bullet_search.config import RunConfig
from bullet_search.errors import InputError
from bullet_search.metrics.budget import max_area_cells, search_time_steps
from bullet_search.metrics.coverage import CoverageTracker
from bullet_search.world.loader import load_world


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
    assert tracker.sensed_any.shape == (3, 4, 5) and tracker.sensed_any.dtype == bool
    assert not tracker.sensed_any.any()
    for counts in (tracker.coverage_cells, tracker.sensed_cells):
        assert counts.dtype == np.int64 and counts.tolist() == [0, 0, 0]
    assert tracker.union_cells == 0 and isinstance(tracker.union_cells, int)


# --- world loader: the field named in every message ------------------------------------------
def _world_error(tmp_path, text: str) -> str:
    path = tmp_path / "w.yaml"
    path.write_text(text)
    with pytest.raises(InputError) as exc:
        load_world(path)
    return str(exc.value)


BASE = "size_m: [8.0, 6.0]\ncell_m: 0.1\nstart_area: {center_m: [1.5, 1.5], size_m: [1.5, 1.5]}\n"


@pytest.mark.parametrize(
    "extra,message",
    [
        ("walls:\n  - {from_m: [1, x], to_m: [3, 3]}\n", "walls[0].from_m[1]: must be a number"),
        ("boundary_wall: {thickness_m: -1}\n", "boundary_wall.thickness_m: must be positive"),
        ("cylinders: {a: 1}\n", "cylinders: must be a list"),
        ("cylinders:\n  - {center_m: [7.8, 3], radius_m: 0.5}\n", "cylinders[0]: lies outside"),
        ("boxes: [" + "{center_m: [5, 5], size_m: [1, 1]}," * 5001 + "]\n", "boxes: 5001 items"),
        ("size_m: [8.0, 6.0\n", "expected ',' or ']'"),
        ("name: 12345678901234567\n", "a very large number"),
        ("name: 1000000000000000\n", "the number 1e+15"),
        ("name: null\ndescription: null\n", "nothing (null)"),
    ],
)
def test_loader_messages_name_the_field(tmp_path, extra, message):
    text = BASE.replace("size_m: [8.0, 6.0]\n", "") if extra.startswith("size_m") else BASE
    assert message in _world_error(tmp_path, text + extra)


def test_world_paths_are_shown_relative_to_the_working_folder(tmp_path, monkeypatch):
    (tmp_path / "sub").mkdir()
    monkeypatch.chdir(tmp_path / "sub")
    inside = tmp_path / "sub" / "in.yaml"
    inside.write_text("a: 1\n")
    with pytest.raises(InputError, match=r"^world file in\.yaml: "):
        load_world(inside)
    outside = tmp_path / "out.yaml"
    outside.write_text("a: 1\n")
    with pytest.raises(InputError, match=rf"^world file {outside}: "):
        load_world(outside)
    with pytest.raises(InputError, match="no such file"):
        load_world("some/where")  # a separator makes it a path, not a world name


# --- results ---------------------------------------------------------------------------------
def test_robot_and_team_metrics_exact():
    from bullet_search.simulation.result import robot_metrics, team_metrics

    r0 = robot_metrics(0, 250, 400, 30, 12.345678, 1000, 200)
    assert r0.to_dict() == {
        "id": 0,
        "coverage_pct": 25.0,
        "coverage_cells": 250,
        "sensed_pct": 40.0,
        "sensed_cells": 400,
        "interrupted_pct": 15.0,
        "interrupted_steps": 30,
        "distance_m": 12.3457,
    }
    r1 = robot_metrics(1, 750, 750, 0, 1.000049, 1000, 200, {"meeting": 3, "avoid": 0})
    assert r1.interrupted_breakdown_steps == {"avoid": 0, "meeting": 3}
    team = team_metrics([r0, r1], 1000, 2000, 1000)
    assert team.distance_total_m == 13.3457
    assert team.coverage_mean_pct == 50.0 and team.coverage_std_pct == 25.0


def test_series_csv_round_trip(tmp_path):
    from bullet_search.simulation.outputs import read_series_csv, write_series_csv
    from bullet_search.simulation.result import Series

    T, n = 3, 2
    series = Series(
        np.arange((T + 1) * n).reshape(T + 1, n),
        np.arange((T + 1) * n).reshape(T + 1, n) * 2,
        np.arange((T + 1) * n * 3, dtype=float).reshape(T + 1, n, 3) / 8,
        np.eye(T + 1, n, dtype=bool),
        np.arange(T + 1),
    )

    class Holder:
        pass

    holder = Holder()
    holder.series = series  # type: ignore[attr-defined]
    write_series_csv(holder, tmp_path / "s.csv")  # type: ignore[arg-type]
    back = read_series_csv(tmp_path / "s.csv")
    assert back["coverage_cells"].dtype == np.int64 and back["sensed_cells"].dtype == np.int64
    assert (back["coverage_cells"] == series.coverage_cells).all()
    assert (back["sensed_cells"] == series.sensed_cells).all()
    assert np.allclose(back["poses"], series.poses) and back["poses"].shape == (T + 1, n, 3)
    assert (back["interrupted"] == series.interrupted).all()


def test_default_run_dir_names(tmp_path):
    import re

    from bullet_search.simulation.outputs import default_run_dir

    config = RunConfig(world="world2", strategy="ars", backend="grid", robots=4, seed=9)
    first = default_run_dir(config.to_dict(), root=tmp_path)
    assert first.parent == tmp_path
    assert re.fullmatch(r"\d{8}-\d{6}-world2-ars-grid-n4-s9", first.name)
    first.mkdir()
    assert default_run_dir(config.to_dict(), root=tmp_path).name.startswith(first.name[:8])


def test_run_timing_is_consistent():
    from bullet_search.simulation.run import run

    result = run(RunConfig(world="world2", backend="grid", robots=2, steps=20))
    timing = result.timing
    assert 0 < timing["loop_s"] <= timing["wall_s"]
    assert set(timing["phases_s"]) >= {"decide", "drive", "sense", "update"}
    assert all(v >= 0 for v in timing["phases_s"].values())
    assert sum(timing["phases_s"].values()) <= timing["loop_s"] + timing["setup_s"] + 1e-3


# --- coordination ----------------------------------------------------------------------------
def test_adjacency_and_history_edge_cases():
    from bullet_search.coordination.fusion import History
    from bullet_search.coordination.leader import as_adjacency
    from bullet_search.coordination.meetings import MeetingDetector

    with pytest.raises(ValueError, match="square"):
        as_adjacency(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="square"):
        as_adjacency(np.zeros(3))
    assert History() != "not a history" and History() == History()
    assert MeetingDetector(1.0).cooldown_steps == 100


def test_more_loader_edges(tmp_path):
    low = BASE + "cylinders:\n  - {center_m: [5, 0.3], radius_m: 0.5}\n"  # sticks out below
    assert "cylinders[0]: lies outside" in _world_error(tmp_path, low)
    one = BASE.replace("size_m: [8.0, 6.0]", "size_m: [8.0]")
    assert "got a list of 1 item" in _world_error(tmp_path, one)
    with pytest.raises(InputError, match="no such file"):
        load_world("nowhere.yml")  # a .yml suffix names a file, not a shipped world
