"""PRS's balanced sector offset counts the unknown per sector by binary search on sorted
angles: the counts must equal the per-angle formula's, also for angles on (or a few ulps
around) a boundary, at 0 and at 2π (seeded, 2,000 cases)."""

from __future__ import annotations

import math

import numpy as np

from bullet_search.strategies.prs_schedule import _sector, _sector_counts


def test_sector_counts_equal_the_per_angle_formula():
    rng = np.random.default_rng(4)
    for _ in range(2000):
        P = int(rng.integers(2, 9))
        width = 2 * math.pi / P
        offset = width * int(rng.integers(0, 72)) / 72
        bounds = offset + width * np.arange(P)
        edges = np.concatenate(
            [
                bounds,
                np.nextafter(bounds, 0.0),
                np.nextafter(bounds, 7.0),
                bounds + rng.uniform(-3e-9, 3e-9, P),
                [0.0, np.nextafter(2 * math.pi, 0.0), 2 * math.pi],
            ]
        )
        angles = np.concatenate(
            [
                rng.uniform(0, 2 * math.pi, int(rng.integers(0, 300))),
                edges[rng.random(len(edges)) < 0.7],
            ]
        )
        angles = np.where(angles > 2 * math.pi, angles - 2 * math.pi, angles).clip(0, 2 * math.pi)
        expected = np.bincount(_sector(angles, offset, width, P), minlength=P)
        assert np.array_equal(_sector_counts(np.sort(angles), offset, width, P), expected)
