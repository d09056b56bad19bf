"""The ``observation="flat"`` and ``"image"`` options: one Box per robot instead of a Dict.

SuperSuit's observation wrappers (``flatten_v0``, ``dtype_v0``, ``normalize_obs_v0``,
``frame_stack_v1``, ``agent_indicator_v0``, ``black_death_v3``) and Stable-Baselines3's
policies take a single Box. In both options the map channel is grey levels 0-255
(``MAP_LEVELS``: unknown 0, free 128, occupied 255; the covered channel 0 or 255), so a CNN
policy sees an image:

- ``"flat"``: float32 (C·S·S + 7 + 2N,): the map pixels row by row, then ``pose`` (3),
  ``steps_left``, ``time_left``, ``meeting`` (N), ``meeting_steps_left``, ``neighbours`` (N),
  each within the Dict space's bounds (so ``normalize_obs_v0`` maps it to [0, 1]).
- ``"image"``: uint8 (C + 1, S, S): the map channels, then one plane of 255 · time_left.
  SB3's ``CnnPolicy`` takes it as a channels-first image.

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


def flat_space(dict_space: spaces.Dict) -> spaces.Box:
    """The float32 Box of the ``"flat"`` observation of a robot with this Dict space."""
    map_shape = dict_space["map"].shape
    lows = [np.zeros(int(np.prod(map_shape)))]
    highs = [np.full(int(np.prod(map_shape)), 255.0)]
    for key in SCALAR_KEYS:
        low, high = _bounds(dict_space[key])
        lows.append(low)
        highs.append(high)
    return spaces.Box(
        np.concatenate(lows).astype(np.float32),
        np.concatenate(highs).astype(np.float32),
        dtype=np.float32,
    )


def image_space(dict_space: spaces.Dict) -> spaces.Box:
    """The uint8 Box (C + 1, S, S) of the ``"image"`` observation."""
    c, s, _ = dict_space["map"].shape
    return spaces.Box(0, 255, shape=(c + 1, s, s), dtype=np.uint8)


def to_flat(obs: dict[str, np.ndarray]) -> np.ndarray:
    """One robot's Dict observation as its ``"flat"`` vector."""
    parts = [map_levels(obs["map"]).reshape(-1)]
    parts.extend(np.asarray(obs[key]).reshape(-1) for key in SCALAR_KEYS)
    return np.concatenate(parts).astype(np.float32)


def to_image(obs: dict[str, np.ndarray]) -> np.ndarray:
    """One robot's Dict observation as its ``"image"`` array."""
    crop = obs["map"]
    c, s, _ = crop.shape
    out = np.empty((c + 1, s, s), dtype=np.uint8)
    out[:c] = map_levels(crop)
    out[c] = np.uint8(round(255.0 * float(obs["time_left"][0])))
    return out
