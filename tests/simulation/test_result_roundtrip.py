"""``Result.from_dict`` is the inverse of ``Result.to_dict`` (the store rebuilds results)."""

from __future__ import annotations

import numpy as np

from bullet_search.config import RunConfig
from bullet_search.simulation.result import RESULT_KEYS, Result
from bullet_search.simulation.run import run


def test_round_trip(tiny_world):
    result = run(RunConfig(strategy="ars", backend="grid", robots=2, steps=20), world=tiny_world)
    result.extras["note"] = {"kept": True}
    data = result.to_dict()
    back = Result.from_dict(data, result.config, result.series, result.coverage_owner)
    assert back.to_dict() == data
    assert back.extras == result.extras and back.extras["note"] == {"kept": True}
    assert back.series is result.series
    np.testing.assert_array_equal(back.coverage_owner, result.coverage_owner)
    assert set(data) - RESULT_KEYS == set(result.extras)
