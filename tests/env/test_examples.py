"""The env examples run (small sizes) and do what they say."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def load(name: str):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_random_rollout_writes_a_run_folder(tmp_path: Path, capsys) -> None:
    example = load("env_random_rollout")
    out = tmp_path / "random"
    returns = example.main(["--steps", "30", "--seed", "2", "--out", str(out)])
    result = json.loads((out / "result.json").read_text())
    assert result["strategy"] == "random" and result["steps_run"] == 30
    # rewards are coverage increments: the returns add up to the coverage after step 0
    at_start = np.genfromtxt(out / "series.csv", delimiter=",", names=True, max_rows=3)
    gained = [
        r["coverage_cells"] - int(at_start["coverage_cells"][r["id"]]) for r in result["robots"]
    ]
    assert [returns[f"robot_{i}"] for i in range(3)] == gained
    assert "team: coverage" in capsys.readouterr().out


def test_policy_gradient_learns_to_head_for_the_unknown(tmp_path: Path) -> None:
    example = load("env_train_pg")
    png = tmp_path / "curve.png"
    curve, theta = example.main(["--episodes", "4", "--steps", "60", "--png", str(png)])
    assert len(curve) == 4 and all(c > 0 for c in curve)
    assert theta[0] > 0  # the weight of "unknown cells ahead" grew from 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_ppo_example_learns_above_random() -> None:
    """SB3 PPO through SuperSuit (the [rl] extra, and torch): a short seeded training run."""
    pytest.importorskip("torch", reason="torch is not installed (a CPU build; see the example)")
    pytest.importorskip("stable_baselines3", reason="the [rl] extra is not installed")
    pytest.importorskip("supersuit", reason="the [rl] extra is not installed")
    example = load("env_train_ppo")
    out = example.main(["--timesteps", "3000", "--eval-seeds", "1000-1002"])
    assert len(out["ppo"]) == len(out["random"]) == 3
    # measured: PPO 4-5 %, random 1.6 % of A(tau) on these seeds after 3000 robot-steps
    assert np.mean(out["ppo"]) > 1.5 * np.mean(out["random"])
