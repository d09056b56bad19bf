"""The lane bonus: cells a robot sensed beyond A(τ)'s count, taken out of the loss buckets.

A(τ) = π r² + 2 γ r τ counts 2 γ r new cells per step, the leading edge of a continuous disk.
The grid's disk of radius r is 2r + 1 cells wide, so a one-cell move can reveal 2r + 1 cells:
``slack`` (rasterisation) is then negative, about −2.5 % of A(τ) for a robot driving straight,
and ``shadow`` is negative when a move reveals cells outside its crescent (a shadow seen from a
new angle). Shown as buckets, these read as negative losses; shown apart, they are a *bonus*
and every loss is >= 0: the losses then add up to 100 % + bonus (docs/metrics.md).
"""

from __future__ import annotations

from collections.abc import Mapping

SIGNED_BUCKETS = ("shadow", "slack")
"""The buckets that may be negative (metrics/losses.py)."""


def split_bonus(pct: Mapping[str, float]) -> tuple[dict[str, float], float]:
    """(the buckets with their negative parts taken out, the bonus >= 0), same units as ``pct``.

    ``sum(losses.values()) - bonus == sum(pct.values())`` (100 % of A(τ) for a robot's buckets).
    """
    losses = dict(pct)
    bonus = 0.0
    for name in SIGNED_BUCKETS:
        value = losses.get(name, 0.0)
        if value < 0:
            bonus -= value
            losses[name] = 0.0
    return losses, bonus


BONUS_NOTE = (
    "bonus: cells sensed beyond A(tau)'s count of 2 gamma r per step (the grid's sensing disk "
    "is 2r + 1 cells wide; a shadow seen again from a new angle), so the losses add up to "
    "100 + bonus (docs/metrics.md)"
)
