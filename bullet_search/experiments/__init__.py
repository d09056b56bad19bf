"""Sweeps of many runs: the plan, the SQLite store, summaries, reports, figures, text tables."""
