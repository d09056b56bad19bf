"""Reading a sweep's result store with pandas (``pip install pandas``, or the ``test`` extra).

    python examples/results_with_pandas.py runs/example.db

The store is one SQLite file (``bullet_search/experiments/store.py`` documents its tables):
``runs`` has one row per run (the cross axes, the status and the team metrics) and ``robots``
one row per robot of an ok run. Opened read-only, so a running sweep is not disturbed.
"""

from __future__ import annotations

import argparse
import sqlite3
from pathlib import Path

import pandas as pd

RUNS = """
SELECT hash, world, strategy, n_robots, seed, backend, coverage_mean_pct, coverage_std_pct,
       interrupted_mean_pct, union_pct_of_free
FROM runs WHERE status = 'ok'
"""
ROBOTS = """
SELECT runs.strategy, runs.seed, robots.robot_id, robots.coverage_pct, robots.interrupted_pct
FROM robots JOIN runs USING (hash)
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("db", type=Path)
    args = parser.parse_args()

    with sqlite3.connect(f"file:{args.db}?mode=ro", uri=True) as conn:
        runs = pd.read_sql_query(RUNS, conn)
        robots = pd.read_sql_query(ROBOTS, conn)
    table = runs.groupby(["world", "strategy", "n_robots"])["coverage_mean_pct"].agg(
        ["count", "mean", "std"]
    )
    print("team coverage, % of A(tau), over seeds:")
    print(table.round(3).to_string())
    best = robots.loc[robots["coverage_pct"].idxmax()]
    print(
        f"best robot: {best['strategy']} seed {best['seed']} robot {best['robot_id']}, "
        f"{best['coverage_pct']:.2f} %"
    )


if __name__ == "__main__":
    main()
