"""Run configuration: one validated, frozen dataclass holding everything needed to repeat a run.

Unknown keys are rejected with a "did you mean" hint. Strategy-specific parameters live in
``strategy_params`` and are validated against the strategy's declared parameters
(``strategies.params.parse_params``) before a run starts. Booleans are not numbers here.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from dataclasses import dataclass, field
from typing import Any

from bullet_search.errors import InputError
from bullet_search.validation import check_config_values, is_int, is_number

BACKENDS = ("bullet", "grid")


def did_you_mean(key: str, choices: list[str] | tuple[str, ...]) -> str:
    """A ' (did you mean 'x'?)' suffix, or '' when nothing is close."""
    close = difflib.get_close_matches(str(key), list(choices), n=1)  # str: a key may be 3
    return f" (did you mean '{close[0]}'?)" if close else ""


@dataclass(frozen=True)
class RunConfig:
    """One run. Defaults are the paper's parameters with the project's units (docs/design.md).

    The default strategy is the paper's subject, ``sos``. The default backend is ``bullet``
    (one run is the physics run: wheels, lidar); ``bullet-search sweep`` / ``compare`` and
    the PettingZoo env default to ``grid`` instead, the paper's own gridworld, where a run
    takes about a second rather than half a minute (docs/experiments.md).
    """

    world: str = "world2"
    strategy: str = "sos"
    robots: int = 3
    seed: int = 0
    k: float = 0.6
    backend: str = "bullet"
    sensing_range_cells: float = 20.0
    motion_scale: float = 1.0
    dt_s: float = 0.1
    physics_substeps: int = 6
    lidar_beams: int = 144
    robot_radius_m: float = 0.15
    max_turn_rps: float = 2.0
    comm_range_cells: float | None = None
    # ΔT = 10 steps = 1 s ≈ a 2-bit 480x600 map (72 kB) at ~1 Mbit/s; <= 2.5 % of τ (N <= 10)
    meeting_steps: int = 10
    steps: int | None = None
    strategy_params: dict[str, Any] = field(default_factory=dict)
    # sha256 of the world file's bytes, filled in when the run resolves its world; a config
    # that carries one runs only on that exact file (part of the sweep store's key)
    world_sha256: str | None = None

    def __post_init__(self) -> None:
        self.validate()

    def validate(self) -> None:
        """Raise InputError for any out-of-range value."""
        if not is_int(self.robots) or self.robots < 1:
            raise InputError(f"--robots must be an integer >= 1, got {self.robots!r}")
        if not is_int(self.seed) or self.seed < 0:
            raise InputError(f"--seed must be an integer >= 0, got {self.seed!r}")
        if not (is_number(self.k) and math.isfinite(self.k) and 0 < self.k <= 1):
            raise InputError(f"--k must be in (0, 1], got {self.k!r}")
        if self.backend not in BACKENDS:
            raise InputError(
                f"unknown backend '{self.backend}'{did_you_mean(self.backend, BACKENDS)}; "
                f"choose from {', '.join(BACKENDS)}"
            )
        for name in (
            "sensing_range_cells",
            "motion_scale",
            "dt_s",
            "robot_radius_m",
            "max_turn_rps",
        ):
            value = getattr(self, name)
            if not (is_number(value) and math.isfinite(value) and value > 0):
                raise InputError(f"{name} must be a positive number, got {value!r}")
        if not is_int(self.physics_substeps) or self.physics_substeps < 1:
            raise InputError(
                f"physics_substeps must be an integer >= 1, got {self.physics_substeps!r}"
            )
        if not is_int(self.lidar_beams) or self.lidar_beams < 8:
            raise InputError(f"lidar_beams must be an integer >= 8, got {self.lidar_beams!r}")
        if self.comm_range_cells is not None and not (
            is_number(self.comm_range_cells) and self.comm_range_cells > 0
        ):
            raise InputError(f"--comm-range must be positive, got {self.comm_range_cells!r}")
        if not is_int(self.meeting_steps) or self.meeting_steps < 0:
            raise InputError(f"meeting_steps must be an integer >= 0, got {self.meeting_steps!r}")
        if self.steps is not None and (not is_int(self.steps) or self.steps < 1):
            raise InputError(f"--steps must be an integer >= 1, got {self.steps!r}")
        if not isinstance(self.strategy, str) or not self.strategy:
            raise InputError(f"strategy must be a name, got {self.strategy!r}")
        if not isinstance(self.strategy_params, dict):
            raise InputError("strategy_params must be a mapping")
        if self.world_sha256 is not None and not (
            isinstance(self.world_sha256, str)
            and len(self.world_sha256) == 64
            and all(c in "0123456789abcdef" for c in self.world_sha256)
        ):
            raise InputError(
                f"world_sha256 must be 64 lowercase hex digits, got {self.world_sha256!r}"
            )
        check_config_values(self)  # then finiteness, upper limits, text fields (validation.py)

    @property
    def comm_range(self) -> float:
        """Communication range in cells (defaults to the sensing range r)."""
        return (
            self.comm_range_cells if self.comm_range_cells is not None else self.sensing_range_cells
        )

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> RunConfig:
        """Build from a mapping, rejecting unknown keys with a hint."""
        names = [f.name for f in dataclasses.fields(cls)]
        if not isinstance(data, dict):
            raise InputError(f"a run config must be a mapping of keys to values, got {data!r:.40}")
        for key in data:
            if not isinstance(key, str):
                raise InputError(f"config key {key!r:.40} must be a string")
            if key not in names:
                raise InputError(f"unknown config key '{key}'{did_you_mean(key, names)}")
        return cls(**data)

    def replace(self, **changes: Any) -> RunConfig:
        return dataclasses.replace(self, **changes)


def default_of(name: str) -> Any:
    """The default of ``RunConfig`` field ``name``: the one source of every run default (the
    CLI's option defaults and ``BackendParams`` take theirs from here)."""
    for f in dataclasses.fields(RunConfig):
        if f.name == name:
            if f.default is not dataclasses.MISSING:
                return f.default
            if f.default_factory is not dataclasses.MISSING:
                return f.default_factory()
    raise KeyError(name)
