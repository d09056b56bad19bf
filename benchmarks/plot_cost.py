"""CPU cost of a run folder's three PNGs, drawn again from a finished run folder.

    python benchmarks/plot_cost.py RUN_DIR [--repeat 5]

Prints the one-off cost of the first draw (matplotlib import included) and the median CPU
seconds of each further ``write_run_plots`` into a temporary folder, plus the PNG sizes.
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from bullet_search.simulation.outputs import read_series_csv
from bullet_search.simulation.result import Result, Series


def load(run_dir: Path) -> tuple[Result, np.ndarray, float]:
    data = json.loads((run_dir / "result.json").read_text())
    config = json.loads((run_dir / "config.json").read_text())
    s = read_series_csv(run_dir / "series.csv")
    with np.load(run_dir / "explored.npz") as npz:
        owner, obstacles, cell_m = npz["coverage_owner"], npz["obstacles"], float(npz["cell_m"])
    union = np.zeros(s["coverage_cells"].shape[0], np.int64)  # not drawn
    series = Series(s["coverage_cells"], s["sensed_cells"], s["poses"], s["interrupted"], union)
    return Result.from_dict(data, config, series, owner), obstacles, cell_m


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    result, obstacles, cell_m = load(args.run_dir)
    t0 = time.process_time()
    from bullet_search.render.runfolder import write_run_plots

    with tempfile.TemporaryDirectory() as tmp:
        write_run_plots(result, Path(tmp), obstacles, cell_m)
        first = time.process_time() - t0
        times = []
        for _ in range(args.repeat):
            t = time.process_time()
            write_run_plots(result, Path(tmp), obstacles, cell_m)
            times.append(time.process_time() - t)
        sizes = {p.name: p.stat().st_size for p in sorted(Path(tmp).glob("*.png"))}
    print(
        f"first draw (with imports) {first:.3f} s CPU; then median {statistics.median(times):.3f} s"
    )
    print("PNG bytes", sizes)


if __name__ == "__main__":
    main()
