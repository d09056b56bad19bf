"""The README's code runs as written: the Python API block and the plug-in recipe (file,
Python and command line), each taken from README.md and run in a fresh directory."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
README = (REPO / "README.md").read_text(encoding="utf-8")
BLOCKS = re.findall(r"^```(\w+)\n(.*?)^```$", README, flags=re.MULTILINE | re.DOTALL)


def _block(lang: str, needle: str) -> str:
    found = [code for kind, code in BLOCKS if kind == lang and needle in code]
    assert len(found) == 1, f"README: expected one {lang} block containing {needle!r}"
    return found[0]


def _env() -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k != "BULLET_SEARCH_EXTRA_STRATEGIES"}
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    return env


def _python(code: str, cwd: Path) -> str:
    done = subprocess.run(
        [sys.executable, "-"], input=code, cwd=cwd, env=_env(), capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_readme_python_api_block_runs(tmp_path: Path) -> None:
    code = _block("python", "save_run(result")
    assert len(code.strip().splitlines()) <= 10
    out = _python(code, tmp_path)
    assert "tau = 1421 steps" in out  # world2, N = 3, k = 0.6 (the paper's Table II)
    assert len(out.strip().splitlines()) == 1 + 3  # the team line and one line per robot
    folder = tmp_path / "runs" / "api-example"
    result = json.loads((folder / "result.json").read_text())
    config = json.loads((folder / "config.json").read_text())
    assert (result["strategy"], result["backend"], result["steps_run"]) == ("sos", "grid", 100)
    assert config["world"] == "world2" and len(config["world_sha256"]) == 64
    assert (folder / "trajectories.png").is_file()


def test_readme_plugin_recipe_from_python_and_the_command_line(tmp_path: Path) -> None:
    module = _block("python", "# my_strategy.py")
    (tmp_path / "my_strategy.py").write_text(module)
    out = _python(_block("python", "register_strategy(Wander)"), tmp_path)
    assert re.fullmatch(r"wander: \d+\.\d\d % of A\(tau\) per robot\n", out)

    command = _block("sh", "BULLET_SEARCH_EXTRA_STRATEGIES")
    done = subprocess.run(
        ["bash", "-c", command], cwd=tmp_path, env=_env(), capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    (folder,) = (tmp_path / "runs").iterdir()
    result = json.loads((folder / "result.json").read_text())
    assert (result["strategy"], result["steps_run"], result["n_robots"]) == ("wander", 100, 3)
    assert "wander on world2 (grid)" in done.stdout  # the results table


def test_readme_simulate_block_steps_and_prints_a_frame(tmp_path: Path) -> None:
    code = _block("python", "simulate(RunConfig(")
    out = _python(code, tmp_path).splitlines()
    steps = [line.split(" ", 1) for line in out[:3]]
    assert [int(s) for s, _ in steps] == [50, 100, 150]
    series = [[float(x) for x in rest.strip("[]").split()] for _, rest in steps]
    assert all(len(row) == 3 for row in series)
    assert all(
        b >= a
        for first, then in zip(series, series[1:], strict=False)
        for a, b in zip(first, then, strict=True)
    )  # coverage only grows
    frame = [line.split() for line in out[-3:]]
    assert [row[0] for row in frame] == ["0", "1", "2"]  # robot ids, then coverage_pct
    assert [round(float(row[1]), 2) for row in frame] == series[-1]


def test_readme_export_and_strategies_commands_run(tmp_path: Path) -> None:
    for needle in ("bullet-search export", "bullet-search strategies sos"):
        command = _block("sh", needle)
        done = subprocess.run(
            ["bash", "-e", "-c", command], cwd=tmp_path, env=_env(), capture_output=True, text=True
        )
        assert done.returncode == 0, done.stderr
    runs = (tmp_path / "runs" / "small-runs.csv").read_text().splitlines()
    assert runs[0].startswith("hash,world,strategy,n_robots,seed,backend") and len(runs) == 5
    robots = json.loads((tmp_path / "runs" / "small-robots.json").read_text())
    assert len(robots) == 8 and "loss_covered_pct" in robots[0]
    table = (tmp_path / "runs" / "small-table.csv").read_text().split("\n\n")
    assert table[1].startswith("backend,variant,N,strategy,runs,robots,τ,coverage % mean")
    assert "margin_cells = null  (number or null, > 0 and <= 2000)  [paper III-E, eq. 9]" in (
        done.stdout.replace("\n    ", " ")  # sos's parameters, wrapped to the terminal
    )
    assert "| b_steps | integer | 100 | >= 0 and <= 10000000 |" in done.stdout  # prs, Markdown
