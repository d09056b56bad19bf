"""A measured conditions study, shipped so that a report explains the protocol without it.

Written by ``python benchmarks/conditions_summary.py --db STORE`` from a store of
``sweep --preset conditions``; ``SOURCE`` says which runs (command, seeds, code).
"""

from __future__ import annotations

from bullet_search.experiments.conditions_stats import Cell, CellKey

SOURCE = "no measured study shipped"
MEASURED: dict[CellKey, Cell] = {}
