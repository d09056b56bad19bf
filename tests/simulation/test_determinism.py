"""Same config and seed -> identical result.json apart from timing, across processes."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

SCRIPT = """
import json, sys
from bullet_search.config import RunConfig
from bullet_search.simulation.run import run
cfg = RunConfig(world="world1", backend=sys.argv[1], robots=3, seed=7, k=float(sys.argv[2]))
d = run(cfg).to_dict()
d.pop("timing")
sys.stdout.write(json.dumps(d, sort_keys=True))
"""


def result_in_subprocess(backend: str, k: str) -> dict:
    proc = subprocess.run(
        [sys.executable, "-c", SCRIPT, backend, k],
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    )
    return json.loads(proc.stdout)


@pytest.mark.parametrize("backend,k", [("grid", "0.1"), ("bullet", "0.04")])
def test_identical_results_in_separate_processes(backend, k):
    a = result_in_subprocess(backend, k)
    b = result_in_subprocess(backend, k)
    assert a == b
    assert a["tau"] > 0 and sum(r["coverage_cells"] for r in a["robots"]) > 0


def test_different_seeds_may_differ_but_same_seed_same_in_process():
    from bullet_search.config import RunConfig
    from bullet_search.simulation.run import run

    cfg = RunConfig(world="world3", backend="grid", robots=2, seed=3, k=0.05)
    a, b = run(cfg).to_dict(), run(cfg).to_dict()
    a.pop("timing")
    b.pop("timing")
    assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)
