"""A sweep driven from Python: a cross of runs into a result store, resumable.

    python examples/sweep_from_python.py [--db runs/example.db] [--seeds 3] [--steps 100]

The same machinery as ``bullet-search sweep``: ``Cross`` is one cross product, ``validate``
checks it before anything runs, ``expand`` gives one ``RunConfig`` per run, ``missing_runs``
skips those already in the store (run it twice: the second time nothing runs) and
``Runner.run_local`` runs the rest in worker processes, committing each as it finishes.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from bullet_search.experiments.plan import Cross, expand, validate
from bullet_search.experiments.store import Store
from bullet_search.experiments.sweep import Runner, missing_runs


def main() -> None:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--db", type=Path, default=Path("runs/example.db"))
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--steps", type=int, default=100, help="steps per run (None: tau)")
    parser.add_argument("--jobs", type=int, default=2, help="worker processes")
    args = parser.parse_args()

    cross = Cross(
        worlds=("world2",),
        strategies=("sos", "ars"),
        robots=(3,),
        seeds=tuple(range(args.seeds)),
        backends=("grid",),
        base={"steps": args.steps},
    )
    configs = expand(validate([cross]))
    args.db.parent.mkdir(parents=True, exist_ok=True)
    with Store.open(args.db) as store:
        todo = missing_runs(configs, store, retry_failed=False)
        outcome = Runner(store, todo).run_local(jobs=args.jobs)
    print(
        f"{len(configs)} runs: {todo.ok} already stored, ran {outcome.ran} "
        f"({outcome.ok} ok, {outcome.failed} failed); store {args.db}"
    )


if __name__ == "__main__":
    main()
