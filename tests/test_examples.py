"""Every example in examples/ runs (small sizes) and prints what it promises."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
OURS = ("custom_strategy.py", "sweep_from_python.py", "results_with_pandas.py", "step_a_run.py")


def _run(cwd: Path, script: str, *args: str) -> str:
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / script), *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_custom_strategy_passes_the_kit_and_runs(tmp_path: Path) -> None:
    out = _run(tmp_path, "custom_strategy.py", "--steps", "100")
    assert "conformance: passed on grid, 173 steps, tau = 173" in out
    coverages = [float(x) for x in re.findall(r"robot \d: coverage (\d+\.\d+) %", out)]
    assert len(coverages) == 3 and all(c > 0 for c in coverages)


def test_sweep_from_python_then_pandas(tmp_path: Path) -> None:
    argv = ["--db", "ex.db", "--seeds", "2", "--steps", "20", "--jobs", "1"]
    first = _run(tmp_path, "sweep_from_python.py", *argv)
    assert "4 runs: 0 already stored, ran 4 (4 ok, 0 failed)" in first
    again = _run(tmp_path, "sweep_from_python.py", *argv)
    assert "4 runs: 4 already stored, ran 0" in again  # resumable: nothing runs twice

    table = _run(tmp_path, "results_with_pandas.py", "ex.db")
    rows = re.findall(r"(ars|sos)\s+3\s+(\d+)\s+(\d+\.\d+)", table)
    assert sorted((s, int(n)) for s, n, _ in rows) == [("ars", 2), ("sos", 2)]
    assert re.search(r"best robot: (sos|ars) seed [01] robot [012], \d+\.\d\d %", table)


def test_step_a_run_prints_growing_coverage_and_the_same_final_numbers(tmp_path: Path) -> None:
    out = _run(tmp_path, "step_a_run.py", "--steps", "120", "--every", "40")
    steps = [int(s) for s in re.findall(r"^step +(\d+):", out, re.M)]
    assert steps == [40, 80, 120]
    lines = re.findall(r"^step +\d+: coverage (.*) %$", out, re.M)
    series = [[float(x) for x in line.split()] for line in lines]
    pairs = zip(series, series[1:], strict=False)
    assert all(b >= a for first, then in pairs for a, b in zip(first, then, strict=True))
    assert "tau = 1421 steps, 120 run" in out
    frame = re.findall(r"^([012]) +(\d+\.\d+) +\d+\.\d+ +\d+\.\d+$", out, re.M)
    assert [round(float(c), 2) for _, c in frame] == series[-1]  # the frame is the last step
    mean = sum(series[-1]) / 3
    team = float(re.search(r"^team: (\d+\.\d+) ±", out, re.M).group(1))
    assert abs(team - mean) < 0.01


def test_every_example_is_tested() -> None:
    mine = {p.name for p in EXAMPLES.glob("*.py") if not p.name.startswith("env_")}
    assert mine == set(OURS)  # a new example gets a test here (env_*.py: tests/env/)
