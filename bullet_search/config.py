"""Run configuration: one validated, frozen dataclass holding everything needed to repeat a run.

Unknown keys are rejected with a "did you mean" hint. Strategy-specific parameters live in
``strategy_params`` and are validated against the strategy's declared parameters
(``strategies.params.parse_params``) before a run starts. Booleans are not numbers here.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

from bullet_search.errors import InputError
from bullet_search.validation import check_config_values
from bullet_search.validation import did_you_mean as did_you_mean  # the CLI and loaders use it

BACKENDS: dict[str, str] = {
    "bullet": "bullet_search.backends.bullet:BulletBackend",
    "grid": "bullet_search.backends.grid:GridBackend",
}
"""The backends by name: the module and class ``backends.backend_class`` imports on first use."""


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
        """Raise InputError for any out-of-range value (``validation.check_config_values``)."""
        check_config_values(self, tuple(BACKENDS))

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
