"""Property tests: for generated world files, config dicts and command lines the only outcomes
are success or the project's own one-line InputError (exit 2), and nothing is written.

Case counts (CI profile; x25 with ``BULLET_SEARCH_FUZZ=nightly``) are in each ``@fuzz(...)``;
together they are at least 2,000 generated cases.
"""

from __future__ import annotations

import json
import math
import tempfile
from pathlib import Path

import pytest
import yaml
from hypothesis import event, given
from hypothesis import strategies as st

from bullet_search.cli.main import main
from bullet_search.config import RunConfig
from bullet_search.errors import InputError
from bullet_search.strategies.registry import default_registry
from bullet_search.world.loader import TOP_KEYS, load_world, world_from_dict
from tests.hostile.fuzzing import CLI_WORDS, NUMBERS, SCALARS, TEXT, fuzz, pairs, plain_values

# --- world files -------------------------------------------------------------------------------
OBSTACLE = st.fixed_dictionaries(
    {"center_m": pairs(st.floats(0, 30) | NUMBERS)},
    optional={
        "size_m": pairs(st.floats(0, 5) | NUMBERS),
        "yaw_deg": NUMBERS,
        "radius_m": NUMBERS,
        "from_m": pairs(),
        "to_m": pairs(),
        "thickness_m": NUMBERS,
        "colour": SCALARS,
    },
)
WORLD = st.fixed_dictionaries(
    {},
    optional={
        "size_m": pairs(st.sampled_from([4.0, 8.0, 24.0, 0.0, -4.0]) | NUMBERS),
        "cell_m": st.sampled_from([0.05, 0.1, 0.5, 0.0, 3.0]) | NUMBERS,
        "start_area": st.fixed_dictionaries(
            {}, optional={"center_m": pairs(st.floats(0, 10)), "size_m": pairs(st.floats(0, 4))}
        )
        | SCALARS,
        "boxes": st.lists(OBSTACLE, max_size=3) | SCALARS,
        "cylinders": st.lists(OBSTACLE, max_size=3) | SCALARS,
        "walls": st.lists(OBSTACLE, max_size=3) | SCALARS,
        "boundary_wall": st.fixed_dictionaries({}, optional={"thickness_m": NUMBERS}) | SCALARS,
        "obstacle_height_m": NUMBERS,
        "name": TEXT,
        "description": TEXT | SCALARS,
        "extra": plain_values(),
    },
)


VALID_WORLD = {
    "size_m": [8.0, 6.0],
    "cell_m": 0.1,
    "start_area": {"center_m": [1.5, 1.5], "size_m": [1.5, 1.5]},
    "boxes": [{"center_m": [5.0, 3.0], "size_m": [1.0, 2.0], "yaw_deg": 30}],
    "cylinders": [{"center_m": [6.5, 4.5], "radius_m": 0.4}],
    "walls": [{"from_m": [3.0, 5.0], "to_m": [6.0, 5.0], "thickness_m": 0.15}],
}
PLAUSIBLE_OBSTACLE = st.fixed_dictionaries(
    {"center_m": st.tuples(st.floats(0, 8), st.floats(0, 6)).map(list)},
    optional={
        "size_m": st.tuples(st.floats(-0.5, 3), st.floats(-0.5, 3)).map(list),
        "radius_m": st.floats(-0.5, 2),
        "yaw_deg": st.floats(-400, 400),
    },
)


@st.composite
def near_valid_worlds(draw) -> dict:
    """The small valid world with a few fields replaced, removed or added."""
    data = json.loads(json.dumps(VALID_WORLD))
    generated = draw(WORLD)
    for key in draw(st.lists(st.sampled_from(sorted(TOP_KEYS) + ["extra"]), max_size=3)):
        if key in generated:
            data[key] = generated[key]
        else:
            data.pop(key, None)
    if draw(st.booleans()):
        kind = draw(st.sampled_from(["boxes", "cylinders"]))
        obstacle = draw(PLAUSIBLE_OBSTACLE)
        if isinstance(data.get(kind), list):
            data[kind] = [*data[kind], obstacle]
    return data


def assert_one_line(exc: InputError) -> None:
    message = str(exc)
    assert message and "\n" not in message and "\r" not in message


@fuzz(700)
@given(near_valid_worlds() | WORLD)
def test_world_dicts_load_or_fail_in_one_line(data):
    try:
        world = world_from_dict(data, "fuzz")
    except InputError as exc:
        assert_one_line(exc)
        event("InputError")
        return
    event("valid world")
    assert world.cols >= 1 and world.rows >= 1
    assert all(c.radius_m > 0 for c in world.cylinders)
    assert all(w.thickness_m > 0 for w in world.walls)
    assert world.boundary_wall_thickness_m > 0 and world.obstacle_height_m > 0
    assert all(math.isfinite(v) for v in (world.width_m, world.height_m, world.cell_m))


YAML_NOISE = st.text(alphabet="&*!<>|-:[]{},#'\"\t\n ?%@`abc019.", max_size=40)


@st.composite
def world_texts(draw) -> str:
    data = draw(near_valid_worlds() | WORLD)
    try:
        text = yaml.safe_dump(data, default_flow_style=draw(st.booleans()))
    except (yaml.YAMLError, ValueError, OverflowError):
        text = ""
    if draw(st.booleans()):
        return text  # a well-formed file: the loader's checks, not the parser, decide
    cut = draw(st.integers(0, len(text)))
    return text[:cut] + draw(YAML_NOISE) + text[cut:]


@fuzz(500)
@given(world_texts())
def test_world_files_load_or_fail_in_one_line(text):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "fuzz.yaml"
        path.write_text(text)
        try:
            load_world(path)
        except InputError as exc:
            assert_one_line(exc)
            event("InputError")
            return
        event("valid world")


# --- config dicts --------------------------------------------------------------------------------
FIELDS = [
    "world",
    "strategy",
    "robots",
    "seed",
    "k",
    "backend",
    "sensing_range_cells",
    "motion_scale",
    "dt_s",
    "physics_substeps",
    "lidar_beams",
    "robot_radius_m",
    "max_turn_rps",
    "comm_range_cells",
    "meeting_steps",
    "steps",
    "strategy_params",
]
CONFIG_VALUES = {
    "world": st.sampled_from(["world2", "world3", ""]),
    "strategy": st.sampled_from(["frontier", "sos", ""]),
    "robots": st.integers(-1, 1001) | st.booleans(),
    "seed": st.integers(-1, 2**64),
    "k": st.floats(-0.1, 1.1) | NUMBERS,
    "backend": st.sampled_from(["grid", "bullet", "gird"]),
    "sensing_range_cells": st.floats(0, 2100) | NUMBERS,
    "motion_scale": st.floats(0, 1100),
    "dt_s": st.floats(0, 61),
    "physics_substeps": st.integers(0, 1001),
    "lidar_beams": st.integers(0, 17000),
    "robot_radius_m": st.floats(0, 101),
    "max_turn_rps": st.floats(0, 1001),
    "comm_range_cells": st.none() | st.floats(-1, 100) | NUMBERS,
    "meeting_steps": st.integers(-1, 1_000_001),
    "steps": st.none() | st.integers(-1, 10_000_001),
    "strategy_params": st.dictionaries(TEXT, plain_values(4), max_size=3) | plain_values(4),
}


@st.composite
def config_dicts(draw) -> dict:
    """Some fields with plausible or boundary values, sometimes anything, sometimes unknown."""
    names = draw(st.lists(st.sampled_from(FIELDS), max_size=6, unique=True))
    data = {
        name: draw(CONFIG_VALUES[name] | SCALARS if draw(st.booleans()) else CONFIG_VALUES[name])
        for name in names
    }
    if draw(st.integers(0, 9)) == 0:
        data[draw(TEXT)] = draw(SCALARS)
    return data


CONFIG = config_dicts()


@fuzz(700)
@given(CONFIG)
def test_config_dicts_validate_or_fail_in_one_line(data):
    try:
        config = RunConfig.from_dict(data)
        # as run() and the CLI do before any work: the strategy's declared parameters
        default_registry().get(config.strategy).parse_params(config.strategy_params)
    except InputError as exc:
        assert_one_line(exc)
        event("InputError")
        return
    event("valid config")
    text = json.dumps(config.to_dict(), allow_nan=False)  # always strict JSON
    assert RunConfig.from_dict(json.loads(text)) == config
    assert not isinstance(config.robots, bool) and config.robots >= 1
    assert 0 < config.k <= 1 and config.seed >= 0


# --- command lines --------------------------------------------------------------------------
RUN_OPTIONS = [
    "--world",
    "--strategy",
    "--robots",
    "--seed",
    "--k",
    "--backend",
    "--steps",
    "--range",
    "--comm-range",
    "--meeting-steps",
    "--physics-substeps",
    "--lidar-beams",
    "--param",
]
SWEEP_OPTIONS = [
    "--worlds",
    "--strategies",
    "--robots",
    "--seeds",
    "--backend",
    "--k",
    "--steps",
    "--set",
    "--jobs",
    "--preset",
]
SET_ITEMS = st.builds(
    lambda k, v: f"{k}={v}", st.sampled_from(FIELDS) | TEXT, CLI_WORDS | st.just("true")
)


PLAUSIBLE = {
    "--world": ["world1", "world2", "world3", "nowhere", "/dev/null"],
    "--worlds": ["world1", "world2,world3", "world2,,"],
    "--strategy": ["frontier", "ars", "sos", "prs", "sos2"],
    "--strategies": ["frontier", "ars,prs", "sos"],
    "--robots": ["1", "2", "3", "8", "2-4", "500"],
    "--seed": ["0", "7", "9223372036854775807", "9223372036854775808"],
    "--seeds": ["1", "3", "0-2", "5:9", "3,7", "9223372036854775806-9223372036854775807"],
    "--k": ["0.05", "0.6", "1", "1.0000001"],
    "--backend": ["grid", "bullet", "both"],
    "--steps": ["1", "5", "10000001"],
    "--range": ["5", "20", "2000", "2001"],
    "--comm-range": ["1", "40", "inf"],
    "--meeting-steps": ["0", "10", "1000001"],
    "--physics-substeps": ["1", "6", "1001"],
    "--lidar-beams": ["8", "144", "16385"],
    "--param": ["replan_steps=20", "x=1", "=1"],
    "--set": ["meeting_steps=20", "physics_substeps=4", "k=0.1", "comm_range_cells=10"],
    "--jobs": ["1", "2", "0"],
    "--preset": ["paper", "papr"],
}


def option_lists(options: list[str]) -> st.SearchStrategy:
    """Up to 4 (option, value) pairs; values mostly plausible for the option, often nasty."""

    def value_for(option: str) -> st.SearchStrategy:
        nasty = CLI_WORDS | SET_ITEMS if option == "--set" else CLI_WORDS
        return st.sampled_from(PLAUSIBLE[option]) | nasty

    pair = st.sampled_from(options).flatmap(lambda o: st.tuples(st.just(o), value_for(o)))
    return st.lists(pair, max_size=4).map(lambda items: [x for item in items for x in item])


class Reached(BaseException):
    """Validation passed and the simulation would start now (the fuzz test stops here)."""


def reached(*args, **kwargs):
    raise Reached


def call(argv: list[str], capsys) -> tuple[int | None, str]:
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own errors (one line, exit 2)
        code = exc.code if isinstance(exc.code, int) else 2
    except Reached:
        code = None
    return code, capsys.readouterr().err


@fuzz(400)
@given(option_lists(RUN_OPTIONS))
def test_run_command_lines_reach_the_simulation_or_fail_in_one_line(capsys, argv):
    with tempfile.TemporaryDirectory() as folder, pytest.MonkeyPatch.context() as mp:
        mp.setattr("bullet_search.simulation.run.run", reached)
        mp.chdir(folder)
        out = Path(folder) / "run"
        code, err = call(
            ["run", "--quiet", "--no-plots", "--backend", "grid", "--out", str(out), *argv], capsys
        )
        assert code in (None, 2), err
        event("reached the simulation" if code is None else "exit 2")
        if code == 2:
            lines = [ln for ln in err.splitlines() if ln.strip()]
            assert len(lines) == 1 and "Traceback" not in err, err
        assert list(Path(folder).iterdir()) == []  # nothing written, either way


@fuzz(400)
@given(option_lists(SWEEP_OPTIONS))
def test_sweep_dry_runs_succeed_or_fail_in_one_line(capsys, argv):
    with tempfile.TemporaryDirectory() as folder, pytest.MonkeyPatch.context() as mp:
        mp.chdir(folder)
        db = Path(folder) / "s.db"
        code, err = call(["sweep", "--dry-run", "--quiet", "--db", str(db), *argv], capsys)
        assert code in (0, 2), err
        event(f"exit {code}")
        if code == 2:
            lines = [ln for ln in err.splitlines() if ln.strip()]
            assert len(lines) == 1 and "Traceback" not in err, err
        assert list(Path(folder).iterdir()) == []
