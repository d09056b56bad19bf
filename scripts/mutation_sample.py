"""Print a reproducible random sample of mutmut's mutant names (one per line).

A full ``mutmut run`` over the scoped modules (~5,300 mutants) takes hours on two cores; the
CI-sized measurement runs a seeded random sample instead (docs/testing.md)::

    mutmut run "bullet_search.metrics.budget*"          # generates mutants/ (and its stats)
    python scripts/mutation_sample.py 450 2026 > /tmp/sample.txt
    mutmut run --max-children 2 $(cat /tmp/sample.txt)
    python scripts/mutation_sample.py --score /tmp/sample.txt

``--score`` reads the results mutmut stored in ``mutants/**/*.meta`` for the sampled names.
"""

from __future__ import annotations

import json
import math
import random
import sys
from collections import Counter
from pathlib import Path

MUTANTS = Path("mutants")


def all_results() -> dict[str, int | None]:
    """mutant name -> mutmut's exit code (None: not run yet), from every .meta file."""
    results: dict[str, int | None] = {}
    for meta in sorted(MUTANTS.glob("**/*.meta")):
        results.update(json.loads(meta.read_text()).get("exit_code_by_key", {}))
    return results


def sample(count: int, seed: int) -> list[str]:
    names = sorted(all_results())
    return sorted(random.Random(seed).sample(names, min(count, len(names))))


def score(sample_file: Path) -> str:
    """Score of the sampled mutants: killed (incl. timeouts) / all judged, with a 95 % interval."""
    from mutmut.stats import status_by_exit_code

    results = all_results()
    names = [n for n in sample_file.read_text().split() if n]
    status = Counter(status_by_exit_code[results.get(n)] for n in names)
    killed = status["killed"] + status["timeout"] + status["segfault"]
    judged = killed + status["survived"] + status["no tests"] + status["suspicious"]
    p = killed / judged if judged else 0.0
    half = 1.96 * math.sqrt(p * (1 - p) / judged) if judged else 0.0
    survivors = sorted(n for n in names if status_by_exit_code[results.get(n)] == "survived")
    untested = sorted(n for n in names if status_by_exit_code[results.get(n)] == "no tests")
    return "\n".join(
        [
            f"sampled {len(names)} of {len(results)} mutants: "
            + ", ".join(f"{k} {v}" for k, v in sorted(status.items())),
            f"score {100 * p:.1f} % of {judged} judged (95 % interval ±{100 * half:.1f} points)",
            *(f"survived: {n}" for n in survivors),
            *(f"no covering test: {n}" for n in untested),
        ]
    )


if __name__ == "__main__":
    if sys.argv[1] == "--score":
        print(score(Path(sys.argv[2])))
    else:
        print("\n".join(sample(int(sys.argv[1]), int(sys.argv[2]))))
