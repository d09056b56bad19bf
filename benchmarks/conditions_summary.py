"""Ship a measured conditions study: write bullet_search/experiments/conditions_measured.py.

    python benchmarks/conditions_summary.py --db STORE --source "TEXT" [--out FILE.py]

Reads the store of a ``bullet-search sweep --preset conditions`` (grid backend, the paper's
defaults: only runs whose variant is "") and writes its statistics per condition (start,
cover, N, strategy: mean ± std over every robot of every run, runs, worlds) as the module
``report`` falls back on when a store holds no study (``experiments/conditions_report.py``).
``--source`` says which runs these are (the command, the seeds, the code): it is printed
under the report's table.
"""

from __future__ import annotations

import argparse
import json
import textwrap
from pathlib import Path

from bullet_search.experiments.conditions_stats import condition_stats
from bullet_search.experiments.store import Store

OUT = Path(__file__).resolve().parents[1] / "bullet_search/experiments/conditions_measured.py"
HEAD = '''"""A measured conditions study, shipped so that a report explains the protocol without it.

Written by ``python benchmarks/conditions_summary.py --db STORE`` from a store of
``sweep --preset conditions``; ``SOURCE`` says which runs (command, seeds, code). Measured
numbers, not targets: nothing in the code reads them but the report's explanation.
"""

from __future__ import annotations

from bullet_search.experiments.conditions_stats import Cell, CellKey
'''


def module_text(db: Path, source: str) -> str:
    with Store.open(db, readonly=True) as store:
        cells = condition_stats(store)
    chunks = textwrap.wrap(source, 84, drop_whitespace=False) or [""]
    quoted = "\n".join(f"    {json.dumps(c, ensure_ascii=False)}" for c in chunks)
    lines = [HEAD, f"SOURCE = (\n{quoted}\n)"]
    lines.append("MEASURED: dict[CellKey, Cell] = {")
    for key, cell in cells.items():
        if key.variant:
            continue
        lines.append(
            f'    CellKey("{key.backend}", "", {key.n_robots}, "{key.start}", {key.cover_pct}, '
            f'"{key.strategy}"): Cell({cell.coverage_mean_pct}, {cell.coverage_std_pct}, '
            f"{cell.runs}, {cell.worlds}),"
        )
    lines.append("}")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--db", type=Path, required=True)
    parser.add_argument("--source", required=True, help="which runs: command, seeds, code")
    parser.add_argument("--out", type=Path, default=OUT)
    args = parser.parse_args()
    text = module_text(args.db, args.source)
    args.out.write_text(text, encoding="utf-8")
    print(f"wrote {args.out}: {text.count('CellKey(')} cells")


if __name__ == "__main__":
    main()
