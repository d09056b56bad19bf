"""The seeds of an env's episodes, and how copies of an env get seeds of their own.

``reset(seed=s)`` runs episode seed s. ``reset()`` without a seed: the env made by
``parallel_env`` runs the constructor's seed first, then the previous seed + 1. A *copy* of
an env (``copy.deepcopy``, ``pickle``, ``cloudpickle`` — what SuperSuit's
``concat_vec_envs_v1`` and SB3's vector envs do to make their copies) gets its own stream:
the k-th copy made of an env draws its unseeded episodes' seeds from a generator seeded with
``SeedSequence(seed, spawn_key=(..., k))`` (``numpy.random.SeedSequence.spawn``), re-seeded
the same way whenever the copy is reset with an explicit seed. So copies diverge, auto-resets
included, and a vectorised run is still reproducible from its one seed.
"""

from __future__ import annotations

import numbers

import numpy as np

from bullet_search.errors import InputError
from bullet_search.validation import MAX_SEED


def check_seed(seed: object) -> int:
    """``seed`` as an int in 0..2**63 - 1, else an InputError naming it (3.7, "7", 2**70...)."""
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral):
        raise InputError(f"reset(seed=...) must be an integer >= 0, got {seed!r}")
    value = int(seed)
    if not 0 <= value <= MAX_SEED:
        raise InputError(f"reset(seed=...) must be in 0..{MAX_SEED} (2**63 - 1), got {value}")
    return value


class SeedStream:
    """Episode seeds of one env; ``spawn()`` hands a copy its own stream."""

    def __init__(self, seed: int, key: tuple[int, ...] = ()) -> None:
        self.base = seed
        self.key = key
        self.last: int | None = None
        self.copies = 0
        self._rng: np.random.Generator | None = None

    def _generator(self) -> np.random.Generator:
        if self._rng is None:
            self._rng = np.random.default_rng(np.random.SeedSequence(self.base, spawn_key=self.key))
        return self._rng

    def explicit(self, seed: int) -> int:
        """``reset(seed=seed)``: that seed; later unseeded resets follow from it."""
        self.last = seed
        self.base = seed
        self._rng = None
        return seed

    def next(self) -> int:
        """``reset()``: the next seed of this stream."""
        if not self.key:  # the env itself: its seed, then + 1 (docs/env.md)
            seed = self.base if self.last is None else self.last + 1
            if seed > MAX_SEED:
                seed = 0
        else:  # a copy: drawn from its own spawned sequence
            seed = int(self._generator().integers(0, 2**62))
        self.last = seed
        return seed

    def spawn(self) -> SeedStream:
        """The stream of the next copy of this env (its ``copies``-th)."""
        child = SeedStream(self.base if self.last is None else self.last, (*self.key, self.copies))
        self.copies += 1
        return child
