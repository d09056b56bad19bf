"""The env's own options (observations, actions, reward, meetings) and their validation.

Everything else ``parallel_env`` accepts is a ``RunConfig`` field (``steps``,
``sensing_range_cells``, ``meeting_steps``, ``comm_range_cells``, ``strategy_params``...), so
an env episode and a ``bullet-search run`` are configured by the same names. See docs/env.md.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from bullet_search.config import RunConfig, did_you_mean
from bullet_search.errors import InputError

ACTION_MODES = ("heading", "velocity")
OBSERVATIONS = ("dict", "flat", "image")
INFOS = ("step", "end")


@dataclass(frozen=True)
class EnvOptions:
    """How the env observes, acts and rewards (the simulation itself is a ``RunConfig``)."""

    action_mode: str = "heading"  # "heading": Discrete(n_headings + 1); "velocity": Box (v, ω)
    n_headings: int = 8  # heading mode: world-frame headings 2π a / n_headings, a < n_headings
    waypoint_m: float = 1.0  # heading mode: distance of the waypoint along the heading
    velocity_horizon_s: float = 0.5  # velocity mode: the waypoint is the arc's end after this
    crop_cells: int = 64  # side of the map crop, in crop pixels
    crop_scale: int = 1  # map cells per crop pixel side (max-pooled: occupied > unknown > free)
    covered_channel: bool = False  # add a channel: cells credited to this robot (its coverage)
    meetings: bool = True  # meetings fuse maps and hold robots ΔT steps (the paper); no strategy
    overlap_penalty: float = 0.0  # reward -= this x (cells I sensed that others covered first)
    team_weight: float = 0.0  # reward = (1 - w) x own new cells + w x the team's new cells
    step_cost: float = 0.0  # reward -= this, every step, for every robot
    reward_fn: Callable[..., Any] | None = None  # replaces the formula: fn(StepCounts) -> (N,)
    observation: str = "dict"  # "dict", "flat" (one float32 Box) or "image" (uint8 C x S x S)
    action_mask: bool = True  # heading mode: "action_mask" in the dict observation and infos
    infos: str = "step"  # "step": result.json entries every step; "end": at the last step only
    state_cells: int = 64  # state(): the team's fused map pooled into state_cells x state_cells
    strategy: str | None = None  # a registered strategy runs the meetings (StrategyPolicy)
    policy_name: str = "policy"  # the "strategy" name in result.json without ``strategy``

    def validate(self) -> None:
        """Raise InputError for any value the env cannot honour."""
        if self.action_mode not in ACTION_MODES:
            raise InputError(
                f"action_mode must be one of {', '.join(ACTION_MODES)}, got {self.action_mode!r}"
                f"{did_you_mean(str(self.action_mode), ACTION_MODES)}"
            )
        for name in ("n_headings", "crop_cells", "crop_scale"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise InputError(f"{name} must be an integer >= 1, got {value!r}")
        for name in ("waypoint_m", "velocity_horizon_s"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise InputError(f"{name} must be a positive number, got {value!r}")
        for name in ("overlap_penalty", "step_cost"):
            p = getattr(self, name)
            if isinstance(p, bool) or not (
                isinstance(p, int | float) and math.isfinite(p) and p >= 0
            ):
                raise InputError(f"{name} must be a number >= 0, got {p!r}")
        w = self.team_weight
        if isinstance(w, bool) or not (isinstance(w, int | float) and 0 <= w <= 1):
            raise InputError(f"team_weight must be a number in [0, 1], got {w!r}")
        if self.reward_fn is not None and not callable(self.reward_fn):
            raise InputError(
                f"reward_fn must be callable (StepCounts -> N rewards), got {self.reward_fn!r}"
            )
        for name, allowed in (("observation", OBSERVATIONS), ("infos", INFOS)):
            value = getattr(self, name)
            if value not in allowed:
                raise InputError(
                    f"{name} must be one of {', '.join(allowed)}, got {value!r}"
                    f"{did_you_mean(str(value), allowed)}"
                )
        if not isinstance(self.action_mask, bool):
            raise InputError(f"action_mask must be True or False, got {self.action_mask!r}")
        s = self.state_cells
        if isinstance(s, bool) or not isinstance(s, int) or not 4 <= s <= 1024:
            raise InputError(f"state_cells must be an integer in 4..1024, got {s!r}")
        if self.strategy is not None and not isinstance(self.strategy, str):
            raise InputError(f"strategy must be a strategy name, got {self.strategy!r}")
        if self.strategy is not None and not self.meetings:
            raise InputError("meetings=False applies to learned policies only, not with strategy=")
        if not isinstance(self.policy_name, str) or not self.policy_name.strip():
            raise InputError(f"policy_name must be a non-empty string, got {self.policy_name!r}")

    def to_dict(self) -> dict[str, Any]:
        """The options as JSON values (a reward function by its qualified name)."""
        out = dataclasses.asdict(self)
        fn = self.reward_fn
        if fn is not None:
            out["reward_fn"] = f"{getattr(fn, '__module__', '?')}.{getattr(fn, '__qualname__', fn)}"
        return out


ENV_FIELDS = tuple(f.name for f in dataclasses.fields(EnvOptions))
RUN_FIELDS = tuple(
    f.name for f in dataclasses.fields(RunConfig) if f.name not in ("world", "strategy")
)


def split_options(options: dict[str, Any]) -> tuple[EnvOptions, dict[str, Any]]:
    """``**options`` -> (EnvOptions, RunConfig fields); unknown names rejected with a hint."""
    env_kw: dict[str, Any] = {}
    run_kw: dict[str, Any] = {}
    for key, value in options.items():
        if key in ENV_FIELDS:
            env_kw[key] = value
        elif key in RUN_FIELDS:
            run_kw[key] = value
        else:
            raise InputError(
                f"unknown env option '{key}'{did_you_mean(key, ENV_FIELDS + RUN_FIELDS)}"
            )
    env_options = EnvOptions(**env_kw)
    env_options.validate()
    return env_options, run_kw
