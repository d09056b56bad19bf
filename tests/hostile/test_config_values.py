"""Every RunConfig check, through the Python API: wrong type, out of range, non-finite."""

from __future__ import annotations

import json
import math

import pytest

from bullet_search.config import RunConfig
from bullet_search.errors import InputError
from bullet_search.simulation.prepare import check_run_size, time_budget_steps
from bullet_search.validation import (
    MAX_LIDAR_BEAMS,
    MAX_ROBOTS,
    MAX_SEED,
    MAX_STEPS,
    check_plain_json,
)
from bullet_search.world.model import StartArea, World

INF, NAN = math.inf, math.nan

BAD = [
    ("seed", -1, "--seed"),
    ("seed", MAX_SEED + 1, "--seed"),
    ("seed", 1.0, "--seed"),
    ("seed", True, "--seed"),
    ("seed", "3", "--seed"),
    ("robots", 0, "--robots"),
    ("robots", True, "--robots"),
    ("robots", 2.0, "--robots"),
    ("robots", MAX_ROBOTS + 1, "--robots"),
    ("backend", "grd", "backend"),
    ("backend", "", "--backend"),
    ("backend", 3, "--backend"),
    ("world", "", "--world"),
    ("world", "a\nb", "--world"),
    ("strategy", None, "--strategy"),
    ("k", 0, "--k"),
    ("k", -0.5, "--k"),
    ("k", 1.0000001, "--k"),
    ("k", NAN, "--k"),
    ("k", INF, "--k"),
    ("k", True, "--k"),
    ("k", "0.5", "--k"),
    ("sensing_range_cells", 0, "--range"),
    ("sensing_range_cells", -3.0, "--range"),
    ("sensing_range_cells", INF, "--range"),
    ("sensing_range_cells", NAN, "--range"),
    ("sensing_range_cells", 1e9, "--range"),
    ("sensing_range_cells", False, "--range"),
    ("comm_range_cells", 0, "--comm-range"),
    ("comm_range_cells", -1.0, "--comm-range"),
    ("comm_range_cells", INF, "--comm-range"),
    ("comm_range_cells", NAN, "--comm-range"),
    ("comm_range_cells", "far", "--comm-range"),
    ("comm_range_cells", True, "--comm-range"),
    ("meeting_steps", -1, "--meeting-steps"),
    ("meeting_steps", True, "--meeting-steps"),
    ("meeting_steps", 1.5, "--meeting-steps"),
    ("meeting_steps", 10**9, "--meeting-steps"),
    ("steps", 0, "--steps"),
    ("steps", -5, "--steps"),
    ("steps", True, "--steps"),
    ("steps", 2.0, "--steps"),
    ("steps", MAX_STEPS + 1, "--steps"),
    ("lidar_beams", 7, "--lidar-beams"),
    ("lidar_beams", 0, "--lidar-beams"),
    ("lidar_beams", True, "--lidar-beams"),
    ("lidar_beams", MAX_LIDAR_BEAMS + 1, "--lidar-beams"),
    ("physics_substeps", 0, "--physics-substeps"),
    ("physics_substeps", True, "--physics-substeps"),
    ("physics_substeps", 6.0, "--physics-substeps"),
    ("motion_scale", 0.0, "motion_scale"),
    ("motion_scale", INF, "motion_scale"),
    ("dt_s", -0.1, "dt_s"),
    ("dt_s", NAN, "dt_s"),
    ("robot_radius_m", 0, "robot_radius_m"),
    ("max_turn_rps", INF, "max_turn_rps"),
    ("strategy_params", [1], "strategy_params"),
    ("strategy_params", {"a": {1: 2}}, "strategy_params.a"),
    ("strategy_params", {"a": object()}, "strategy_params.a"),
]


@pytest.mark.parametrize("field,value,needle", BAD, ids=[f"{f}={v!r}" for f, v, _ in BAD])
def test_each_bad_value_is_one_input_error_naming_the_field(field, value, needle):
    with pytest.raises(InputError) as exc:
        RunConfig(**{field: value})
    message = str(exc.value)
    assert (needle in message or field in message) and "\n" not in message


GOOD = [
    ("seed", 0),
    ("seed", MAX_SEED),
    ("robots", 1),
    ("k", 1.0),
    ("k", 1),
    ("meeting_steps", 0),
    ("steps", 1),
    ("steps", MAX_STEPS),
    ("lidar_beams", 8),
    ("physics_substeps", 1),
    ("comm_range_cells", 0.5),
    ("comm_range_cells", None),
    ("backend", "grid"),
]


@pytest.mark.parametrize("field,value", GOOD)
def test_boundary_values_are_accepted_and_serialise_as_strict_json(field, value):
    config = RunConfig(**{field: value})
    assert getattr(config, field) == value
    assert json.loads(json.dumps(config.to_dict(), allow_nan=False))[field] == value


def test_from_dict_rejects_non_mappings_and_non_string_keys():
    with pytest.raises(InputError, match="mapping"):
        RunConfig.from_dict([("seed", 1)])  # type: ignore[arg-type]
    with pytest.raises(InputError, match="must be a string"):
        RunConfig.from_dict({1: 2})  # type: ignore[dict-item]
    with pytest.raises(InputError, match="did you mean 'seed'"):
        RunConfig.from_dict({"sed": 1})


def test_plain_json_depth_is_limited():
    deep: object = 1
    for _ in range(30):
        deep = [deep]
    with pytest.raises(InputError, match="nested deeper"):
        check_plain_json("p", deep)
    check_plain_json("p", {"a": [1, 2.5, "x", None, True, {"b": []}]})


def _world(cols: int, rows: int, cell_m: float = 0.05) -> World:
    return World(
        name="w",
        width_m=cols * cell_m,
        height_m=rows * cell_m,
        cell_m=cell_m,
        start_area=StartArea((1.0, 1.0), (1.0, 1.0)),
    )


def test_time_budget_is_table_ii_and_truncated():
    config = RunConfig(robots=2, k=0.5, sensing_range_cells=10.0, motion_scale=1.0)
    # τ = k (w h / (2 γ r N) − π r / (2 γ)) = 0.5 (40000 / 40 − 5 π) = 492.146...
    assert time_budget_steps(config, 200, 200) == 492
    assert check_run_size(config, _world(200, 200)) == 492


def test_empty_time_budget_is_rejected():
    config = RunConfig(robots=3, k=0.001, backend="grid")
    with pytest.raises(InputError, match="time budget is empty: tau = 0"):
        check_run_size(config, _world(100, 100))


def test_a_budget_of_one_step_is_accepted():
    # r = N = γ = 1: w h / 2 − π / 2 = 4998.43 per unit k; k = 1.5 / that gives τ = 1.5 → 1
    k = 1.0 / (100 * 100 / 2.0 - math.pi / 2.0) * 1.5
    config = RunConfig(robots=1, k=k, sensing_range_cells=1.0)
    assert time_budget_steps(config, 100, 100) == 1


def test_overlong_and_oversized_runs_are_rejected_before_allocating():
    slow = RunConfig(motion_scale=1e-3)
    with pytest.raises(InputError, match="too long"):
        check_run_size(slow, _world(4000, 4000))
    assert check_run_size(slow.replace(steps=10), _world(4000, 4000)) > MAX_STEPS
    with pytest.raises(InputError, match="out of range"):  # beyond any budget, --steps or not
        check_run_size(slow.replace(steps=10), _world(10**9, 10**9))
    big = RunConfig(robots=200, k=1.0, steps=10)
    with pytest.raises(InputError, match="too large"):
        check_run_size(big, _world(5000, 5000))
