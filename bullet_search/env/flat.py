"""The ``observation="flat"`` and ``"image"`` options: one Box per robot instead of a Dict.

SuperSuit's observation wrappers (``flatten_v0``, ``dtype_v0``, ``normalize_obs_v0``,
``frame_stack_v1``, ``agent_indicator_v0``, ``black_death_v3``) and Stable-Baselines3's
policies take a single Box. In both options every entry is in [0, 255] and the map channel is
grey levels (``MAP_LEVELS``: unknown 0, free 128, occupied 255; the covered channel 0 or 255):

- ``"flat"``: float32 (C·S·S + 6 + 2N,): the map pixels row by row, then ``pose`` (3),
  ``steps_left``, ``time_left``, ``meeting`` (N), ``meeting_steps_left``, ``neighbours`` (N),
  each scaled linearly from its Dict bounds to [0, 255] (x_m / width · 255, (yaw + π) / 2π ·
  255, a binary 0 or 255, ...). One range for every entry: ``normalize_obs_v0`` maps it to
  [0, 1], and ``agent_indicator_v0`` (which pads the space with the *smallest* upper bound and
  the observation with the *largest*) stays within its space.
- ``"image"``: uint8 (S, S, C + 1), channels last like PettingZoo's image envs (SuperSuit's
  ``frame_stack_v1`` and ``agent_indicator_v0`` add channels on the last axis; SB3 transposes
  such images for its ``CnnPolicy``): the map channels, then one plane of 255 · time_left.

The action mask, which PettingZoo puts in a Dict observation, is then in the infos only.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

MAP_LEVELS = np.array([0, 128, 255], dtype=np.uint8)  # unknown, free, occupied (maps.cells)
COVERED_LEVELS = np.array([0, 255], dtype=np.uint8)
SCALAR_KEYS = ("pose", "steps_left", "time_left", "meeting", "meeting_steps_left", "neighbours")


def map_levels(crop: np.ndarray) -> np.ndarray:
    """(C, S, S) map crop (states 0/1/2, covered 0/1) as grey levels 0-255."""
    out = MAP_LEVELS[crop]
    if crop.shape[0] > 1:
        out[1:] = COVERED_LEVELS[crop[1:]]
    return out


def _bounds(space: Any) -> tuple[np.ndarray, np.ndarray]:
    if isinstance(space, spaces.MultiBinary):
        n = int(np.prod(space.shape))
        return np.zeros(n), np.ones(n)
    return (
        np.asarray(space.low, dtype=np.float64).reshape(-1),
        np.asarray(space.high, dtype=np.float64).reshape(-1),
    )


def _map_shape(dict_space: spaces.Dict) -> tuple[int, ...]:
    box = dict_space["map"]
    assert isinstance(box, spaces.Box)
    return box.shape


class FlatView:
    """The ``"flat"`` vector of a robot with this Dict space (``to_flat``) and its Box."""

    def __init__(self, dict_space: spaces.Dict) -> None:
        lows, highs = zip(*(_bounds(dict_space[key]) for key in SCALAR_KEYS), strict=True)
        low, high = np.concatenate(lows), np.concatenate(highs)
        span = high - low
        self.low = low
        self.gain = np.divide(255.0, span, out=np.zeros_like(span), where=span > 0)
        c, side, _ = _map_shape(dict_space)
        self.map_size = c * side * side
        self.levels_size = side * side  # the occupancy channel (the covered one follows)
        n = self.map_size + low.size
        self.space = spaces.Box(0.0, 255.0, shape=(n,), dtype=np.float32)

    def __call__(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        """One robot's Dict observation as its vector."""
        return self.rows({key: np.asarray(obs[key])[None] for key in ("map", *SCALAR_KEYS)})[0]

    def rows(self, batch: dict[str, np.ndarray]) -> np.ndarray:
        """(N, size) float32: every robot's vector from the batch arrays (``Observer.arrays``)."""
        maps = batch["map"]
        n = maps.shape[0]
        out = np.empty((n, self.space.shape[0]), dtype=np.float32)
        levels = out[:, : self.map_size]
        np.multiply(maps.reshape(n, -1), np.float32(128.0), out=levels)
        np.minimum(levels, 255.0, out=levels)  # 0, 1, 2 -> 0, 128, 255
        if self.map_size > self.levels_size:  # the covered channel: 0 or 1 -> 0 or 255
            out[:, self.levels_size : self.map_size] *= np.float32(255.0 / 128.0)
        raw = np.concatenate(
            [batch[key].reshape(n, -1) for key in SCALAR_KEYS], axis=1, dtype=np.float64
        )
        np.clip((raw - self.low) * self.gain, 0.0, 255.0, out=raw)
        out[:, self.map_size :] = raw
        return out


def image_space(dict_space: spaces.Dict) -> spaces.Box:
    """The uint8 Box (S, S, C + 1) of the ``"image"`` observation."""
    c, s, _ = _map_shape(dict_space)
    return spaces.Box(0, 255, shape=(s, s, c + 1), dtype=np.uint8)


def to_image(obs: dict[str, np.ndarray]) -> np.ndarray:
    """One robot's Dict observation as its ``"image"`` array."""
    crop = obs["map"]
    c, s, _ = crop.shape
    out = np.empty((s, s, c + 1), dtype=np.uint8)
    out[..., :c] = map_levels(crop).transpose(1, 2, 0)
    out[..., c] = np.uint8(round(255.0 * float(obs["time_left"][0])))
    return out


def to_images(obs: dict[str, dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    """Every robot's ``"image"`` array."""
    return {agent: to_image(o) for agent, o in obs.items()}
