"""An env episode as a normal run: run folder, sweep database (`report`), video."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from bullet_search.cli.main import main
from bullet_search.env import parallel_env
from bullet_search.errors import InputError
from bullet_search.experiments.store import Store

from .helpers import small_world


def _random_episode(env, seed: int = 0) -> None:
    for i, a in enumerate(env.possible_agents):
        env.action_space(a).seed(seed + i)
    env.reset(seed=seed)
    while env.agents:
        env.step({a: env.action_space(a).sample() for a in env.agents})


def test_write_run_folder_has_the_cli_files(tmp_path: Path) -> None:
    env = parallel_env(world=small_world(), backend="grid", steps=40, policy_name="random")
    _random_episode(env)
    folder = env.write_run_folder(tmp_path / "run")
    names = {p.name for p in folder.iterdir()}
    assert {"config.json", "result.json", "series.csv", "explored.npz", "env.json"} <= names
    assert {"coverage.png", "progress.png", "trajectories.png"} <= names
    result = json.loads((folder / "result.json").read_text())
    assert result["strategy"] == "random" and result["steps_run"] == 40
    assert result["world"] == "envtest" and result["backend"] == "grid"
    series = (folder / "series.csv").read_text().splitlines()
    assert len(series) == 1 + 41 * 3  # header + (steps + 1) x robots
    assert json.loads((folder / "env.json").read_text())["env_options"]["action_mode"] == "heading"
    # and `render` (which checks a folder against config.json and result.json) replays it
    video = tmp_path / "replay.mp4"
    assert main(["render", str(folder), "--out", str(video), "--quiet"]) == 0
    assert video.stat().st_size > 1000


def test_recorded_episodes_appear_in_report(tmp_path: Path, capsys) -> None:
    db = tmp_path / "sweep.db"
    hashes = set()
    for seed in (0, 1):
        env = parallel_env(world=small_world(), backend="grid", steps=30, policy_name="pg")
        _random_episode(env, seed)
        hashes.add(env.record(db))
    assert len(hashes) == 2  # one row per seed
    with Store.open(db, readonly=True) as store:
        assert set(store.statuses().values()) == {"ok"}
        loaded = store.load_result(sorted(hashes)[0])
        assert loaded.strategy == "pg" and loaded.steps_run == 30
    assert main(["report", "--db", str(db)]) == 0
    out = capsys.readouterr().out
    assert "pg" in out and "envtest" in out


def test_a_bad_video_name_fails_at_construction(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="video"):
        parallel_env(world=small_world(), backend="grid", steps=5, video=tmp_path / "x.avi")


def test_video_of_an_episode(tmp_path: Path) -> None:
    video = tmp_path / "episode.mp4"
    env = parallel_env(world=small_world(), backend="grid", steps=12, video=video)
    _random_episode(env)
    env.close()
    assert video.is_file() and video.stat().st_size > 1000


def test_recorded_episodes_appear_in_compare(tmp_path: Path, monkeypatch, capsys) -> None:
    """With the policy's name registered, `compare` reuses the stored episodes (runs none)."""
    monkeypatch.setenv(
        "BULLET_SEARCH_EXTRA_STRATEGIES", "bullet_search.env.policy_strategy:PolicyStrategy"
    )
    db = tmp_path / "sweep.db"
    for backend in ("grid", "bullet"):
        env = parallel_env(world="world2", backend=backend, steps=10, seed=0)
        _random_episode(env)
        env.record(db)
        env.close()
    argv = ["compare", "--worlds", "world2", "--strategies", "policy", "--seeds", "0-0"]
    assert main([*argv, "--steps", "10", "--db", str(db)]) == 0  # -q: the database alone
    out = capsys.readouterr().out
    assert "ran 0" in out and "2 were already stored" in out
    row = next(line for line in out.splitlines() if " policy " in line and "steps=10" in line)
    assert "1/1" in row  # one grid and one bullet episode
