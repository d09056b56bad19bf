"""One validation layer for every value a user can give (CLI, ``--set``, config files, the API).

Every ``RunConfig`` field is checked here by type and range before anything is built:
finite numbers only (no inf/NaN, so ``config.json`` is always valid JSON), booleans are not
numbers, and upper limits keep a typo from reaching numpy as a huge allocation. The limits on a
run's size that depend on the world (cells x robots, steps) are checked by
``simulation.prepare.check_run_size`` once the world is loaded, still before any run folder
is made.
See ``docs/testing.md`` for how these promises are tested.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable, Mapping
from typing import Any

from bullet_search.errors import InputError

MAX_SEED = 2**63 - 1
"""Seeds are stored in SQLite's signed 64-bit INTEGER."""
MAX_ROBOTS = 1000
MAX_STEPS = 10_000_000
MAX_MEETING_STEPS = 1_000_000
MAX_PHYSICS_SUBSTEPS = 1000
MIN_LIDAR_BEAMS = 8
MAX_LIDAR_BEAMS = 16_384
"""PyBullet's largest ray batch."""
MAX_RANGE_CELLS = 2000.0
MAX_MOTION_SCALE = 1000.0
MAX_DT_S = 60.0
MAX_ROBOT_RADIUS_M = 100.0
MAX_TURN_RPS = 1000.0
MAX_RUN_BYTES = 4 * 2**30
"""Estimated memory of one run's per-robot maps and series; larger runs are refused."""
MAX_JSON_DEPTH = 20
MAX_TEXT_CHARS = 4096

# field -> (CLI flag, kind, lower bound (exclusive for floats unless 0 allowed), upper bound)
INT_FIELDS: dict[str, tuple[str, int, int]] = {
    "robots": ("--robots", 1, MAX_ROBOTS),
    "seed": ("--seed", 0, MAX_SEED),
    "physics_substeps": ("--physics-substeps", 1, MAX_PHYSICS_SUBSTEPS),
    "lidar_beams": ("--lidar-beams", MIN_LIDAR_BEAMS, MAX_LIDAR_BEAMS),
    "meeting_steps": ("--meeting-steps", 0, MAX_MEETING_STEPS),
    "steps": ("--steps", 1, MAX_STEPS),
}
MIN_RANGE_CELLS = 1.0
"""A sensing range below one cell senses nothing but the robot's own cell."""
MIN_MOTION_SCALE = 1e-3
"""γ below a thousandth of a cell per step makes τ (Table II) astronomically long."""
MAX_TAU_STEPS = 2**53
"""τ beyond this is not a time budget (A(τ) and the stored integers would overflow)."""
FLOAT_FIELDS: dict[str, tuple[str, float, float]] = {
    # field -> (flag, upper bound, lower bound: inclusive when > 0, else the value must be > 0)
    "sensing_range_cells": ("--range", MAX_RANGE_CELLS, MIN_RANGE_CELLS),
    "comm_range_cells": ("--comm-range", 1e9, 0.0),
    "motion_scale": ("motion_scale", MAX_MOTION_SCALE, MIN_MOTION_SCALE),
    "dt_s": ("dt_s", MAX_DT_S, 0.0),
    "robot_radius_m": ("robot_radius_m", MAX_ROBOT_RADIUS_M, 0.0),
    "max_turn_rps": ("max_turn_rps", MAX_TURN_RPS, 0.0),
}
OPTIONAL_FIELDS = frozenset({"steps", "comm_range_cells"})


def _label(name: str, flag: str) -> str:
    """``--k`` for a field named like its flag, else ``sensing_range_cells (--range)``."""
    return flag if flag in (name, "--" + name) else f"{name} ({flag})"


def _shown(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def is_int(value: Any) -> bool:
    """An integer that is not a bool (``True`` is not a robot count)."""
    return isinstance(value, int) and not isinstance(value, bool)


def is_number(value: Any) -> bool:
    """A real int or float, not a bool."""
    return isinstance(value, int | float) and not isinstance(value, bool)


def check_int(name: str, value: Any, low: int, high: int, flag: str | None = None) -> int:
    """An integer (not a bool, not a float) in ``[low, high]``."""
    label = _label(name, flag or name)
    if isinstance(value, bool) or not isinstance(value, int):
        raise InputError(f"{label} must be an integer, got {_shown(value)}")
    if not low <= value <= high:
        raise InputError(f"{label} must be an integer in [{low}, {high}], got {_shown(value)}")
    return value


def check_float(
    name: str, value: Any, high: float, flag: str | None = None, low: float = 0.0
) -> float:
    """A finite number (not a bool) in ``(low, high]``."""
    label = _label(name, flag or name)
    if not is_number(value):
        raise InputError(f"{label} must be a number, got {_shown(value)}")
    try:
        number = float(value)
    except OverflowError:
        number = math.inf
    if not math.isfinite(number):
        raise InputError(f"{label} must be a finite number, got {_shown(value)}")
    if not low < number <= high:
        raise InputError(f"{label} must be in ({low:g}, {high:g}], got {_shown(value)}")
    return number


def check_text(name: str, value: Any, flag: str | None = None) -> str:
    """A non-empty single-line string of bounded length."""
    label = _label(name, flag or name)
    if not isinstance(value, str):
        raise InputError(f"{label} must be a string, got {_shown(value)}")
    if not value.strip():
        raise InputError(f"{label} must not be empty")
    if len(value) > MAX_TEXT_CHARS or any(c in value for c in "\n\r\x00"):
        raise InputError(f"{label} must be one line of at most {MAX_TEXT_CHARS} characters")
    return value


def check_plain_json(where: str, value: Any, depth: int = 0, finite: bool = True) -> None:
    """Plain JSON data: str keys, numbers (finite unless ``finite`` is False), strings, bools,
    None, lists; bounded depth."""
    if depth > MAX_JSON_DEPTH:
        raise InputError(f"{where}: nested deeper than {MAX_JSON_DEPTH} levels")
    if value is None or isinstance(value, bool | str):
        return
    if is_number(value):
        try:
            is_finite = math.isfinite(float(value))
        except OverflowError:
            is_finite = False
        if finite and not is_finite:
            raise InputError(f"{where}: must be a finite number, got {_shown(value)}")
        return
    if isinstance(value, list | tuple):
        for i, item in enumerate(value):
            check_plain_json(f"{where}[{i}]", item, depth + 1, finite)
        return
    if isinstance(value, Mapping):
        for key, item in value.items():
            if not isinstance(key, str):
                raise InputError(f"{where}: key {_shown(key)} must be a string")
            check_plain_json(f"{where}.{key}", item, depth + 1, finite)
        return
    raise InputError(f"{where}: must be plain data, got a {type(value).__name__}")


def did_you_mean(key: str, choices: Iterable[str]) -> str:
    """A ' (did you mean 'x'?)' suffix, or '' when nothing is close."""
    close = difflib.get_close_matches(str(key), list(choices), n=1)  # str: a key may be 3
    return f" (did you mean '{close[0]}'?)" if close else ""


def check_config_values(config: Any, backends: tuple[str, ...]) -> None:
    """Type and range of every RunConfig field (``RunConfig.validate``): first each field's
    type and lower bound, then the upper limits and text fields; ``backends``: the names."""
    _check_types(config, backends)
    _check_limits(config)


def _check_types(config: Any, backends: tuple[str, ...]) -> None:
    if not is_int(config.robots) or config.robots < 1:
        raise InputError(f"--robots must be an integer >= 1, got {config.robots!r}")
    if not is_int(config.seed) or config.seed < 0:
        raise InputError(f"--seed must be an integer >= 0, got {config.seed!r}")
    k = config.k
    if not (is_number(k) and math.isfinite(k) and 0 < k <= 1):
        raise InputError(f"--k must be in (0, 1], got {k!r}")
    if config.backend not in backends:
        raise InputError(
            f"unknown backend '{config.backend}'{did_you_mean(config.backend, backends)}; "
            f"choose from {', '.join(backends)}"
        )
    for name in ("sensing_range_cells", "motion_scale", "dt_s", "robot_radius_m", "max_turn_rps"):
        value = getattr(config, name)
        if not (is_number(value) and math.isfinite(value) and value > 0):
            raise InputError(f"{name} must be a positive number, got {value!r}")
    for name, low in (("physics_substeps", 1), ("lidar_beams", MIN_LIDAR_BEAMS)):
        value = getattr(config, name)
        if not is_int(value) or value < low:
            raise InputError(f"{name} must be an integer >= {low}, got {value!r}")
    comm = config.comm_range_cells
    if comm is not None and not (is_number(comm) and comm > 0):
        raise InputError(f"--comm-range must be positive, got {comm!r}")
    if not is_int(config.meeting_steps) or config.meeting_steps < 0:
        raise InputError(f"meeting_steps must be an integer >= 0, got {config.meeting_steps!r}")
    if config.steps is not None and (not is_int(config.steps) or config.steps < 1):
        raise InputError(f"--steps must be an integer >= 1, got {config.steps!r}")
    if not isinstance(config.strategy, str) or not config.strategy:
        raise InputError(f"strategy must be a name, got {config.strategy!r}")
    if not isinstance(config.strategy_params, dict):
        raise InputError("strategy_params must be a mapping")
    sha = config.world_sha256
    if sha is not None and not (
        isinstance(sha, str) and len(sha) == 64 and all(c in "0123456789abcdef" for c in sha)
    ):
        raise InputError(f"world_sha256 must be 64 lowercase hex digits, got {sha!r}")


def _check_limits(config: Any) -> None:
    check_text("world", config.world, "--world")
    check_text("strategy", config.strategy, "--strategy")
    for name, (flag, low, high) in INT_FIELDS.items():
        value = getattr(config, name)
        if value is None and name in OPTIONAL_FIELDS:
            continue
        check_int(name, value, low, high, flag)
    for name, (flag, ceiling, floor) in FLOAT_FIELDS.items():
        number = getattr(config, name)
        if number is None and name in OPTIONAL_FIELDS:
            continue
        number = check_float(name, number, ceiling, flag)
        if number < floor:
            raise InputError(
                f"{_label(name, flag)} must be in [{floor:g}, {ceiling:g}], got {_shown(number)}"
            )
    # plain data; the strategy's declared parameters check the values (finite numbers too)
    check_plain_json("strategy_params", dict(config.strategy_params), finite=False)
