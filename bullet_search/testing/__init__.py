"""Tools for plug-in authors: the strategy conformance kit.

``check_strategy(name, backend)`` runs a registered strategy on a small world and raises
``ConformanceError`` naming the first broken rule (see ``bullet_search.testing.conformance``)::

    from bullet_search import register_strategy
    from bullet_search.testing import check_strategy

    register_strategy(MyStrategy)
    check_strategy("mine", "grid")
"""

from bullet_search.testing.conformance import (
    TOLERANCES,
    ConformanceError,
    ConformanceReport,
    Tolerances,
    check_strategy,
    conformance_config,
    conformance_world,
)

__all__ = [
    "TOLERANCES",
    "ConformanceError",
    "ConformanceReport",
    "Tolerances",
    "check_strategy",
    "conformance_config",
    "conformance_world",
]
