"""Step a run yourself, as in a notebook: watch coverage grow, then look at the result.

    python examples/step_a_run.py --steps 300

``bullet_search.simulate(config)`` builds the run (every check ``run`` makes, first) and
returns it unstepped: ``step(n)`` advances it and gives a read-only snapshot, ``result()``
finishes it and returns the same ``Result`` as ``run(config)``. With pandas installed,
``result.robots_frame()`` and ``result.team_frame()`` are DataFrames; in Jupyter a ``Result``
displays itself as a table.
"""

from __future__ import annotations

import argparse

from bullet_search import RunConfig, simulate


def main() -> None:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--every", type=int, default=100, help="print a line this often")
    args = parser.parse_args()

    config = RunConfig(world="world2", strategy="sos", backend="grid", robots=3, steps=args.steps)
    with simulate(config) as sim:
        while not sim.done:
            snap = sim.step(args.every)  # read-only: changing it cannot change the run
            pct = 100.0 * snap.coverage_cells / snap.area_max_cells
            print(f"step {snap.step:4d}: coverage " + " ".join(f"{p:5.2f}" for p in pct) + " %")
        result = sim.result()
    print(f"tau = {result.tau} steps, {result.steps_run} run")
    try:
        robots = result.robots_frame()
    except ModuleNotFoundError as exc:  # pandas is optional
        print(exc)
        return
    print(robots[["coverage_pct", "interrupted_pct", "distance_m"]].round(2).to_string())
    team = result.team_frame().iloc[0]
    print(f"team: {team['coverage_mean_pct']:.2f} ± {team['coverage_std_pct']:.2f} %")


if __name__ == "__main__":
    main()
