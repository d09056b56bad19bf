"""Hypothesis settings for the fuzz tests: a CI-sized profile and a nightly one.

``BULLET_SEARCH_FUZZ=nightly`` multiplies every fuzz test's example count by
``NIGHTLY_SCALE`` and lets Hypothesis pick fresh random cases (CI runs a fixed, derandomised
set so a failure reproduces). See ``docs/testing.md``.
"""

from __future__ import annotations

import math
import os
import string

from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

NIGHTLY = os.environ.get("BULLET_SEARCH_FUZZ", "").lower() == "nightly"
NIGHTLY_SCALE = 25


def fuzz(examples: int) -> settings:
    """Settings for a fuzz test with ``examples`` cases in CI (x NIGHTLY_SCALE nightly)."""
    return settings(
        max_examples=examples * (NIGHTLY_SCALE if NIGHTLY else 1),
        deadline=None,
        derandomize=not NIGHTLY,
        database=None,
        suppress_health_check=[
            HealthCheck.too_slow,
            HealthCheck.filter_too_much,
            HealthCheck.function_scoped_fixture,  # capsys: read and reset on every call
        ],
    )


NASTY_FLOATS = st.sampled_from(
    [0.0, -0.0, -1.0, 1e-300, 1e300, 1e308, math.inf, -math.inf, math.nan, 2**63, 0.05, 0.5]
)
NUMBERS = st.one_of(
    st.integers(min_value=-(2**70), max_value=2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    NASTY_FLOATS,
)
TEXT = st.one_of(
    st.text(max_size=12),
    st.sampled_from(["", " ", "grid", "bullet", "world2", "sos", "ars", "nan", "inf", "-1"]),
)
SCALARS = st.one_of(st.none(), st.booleans(), NUMBERS, TEXT)


def plain_values(max_leaves: int = 12) -> st.SearchStrategy:
    """JSON-like values: scalars, lists and string-keyed mappings, a few levels deep."""
    return st.recursive(
        SCALARS,
        lambda inner: st.one_of(
            st.lists(inner, max_size=4), st.dictionaries(TEXT, inner, max_size=4)
        ),
        max_leaves=max_leaves,
    )


def pairs(values: st.SearchStrategy = NUMBERS) -> st.SearchStrategy:
    """Mostly two numbers, sometimes the wrong length or not a list."""
    return st.one_of(
        st.tuples(values, values).map(list),
        st.lists(values, max_size=3),
        SCALARS,
    )


CLI_WORDS = st.one_of(
    st.sampled_from(["0", "1", "3", "-1", "0.5", "1e400", "inf", "nan", "NaN", "-0", "", " "]),
    st.integers(min_value=-(2**65), max_value=2**65).map(str),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.text(alphabet=string.printable, max_size=10),
)
