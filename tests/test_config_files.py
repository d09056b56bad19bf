"""Run configs are files: ``run --config`` repeats a run from any directory, options override
the file, a world is pinned by its content hash (config.json and the sweep store's key), and
result.json records what produced it."""

from __future__ import annotations

import hashlib
import json
import shutil
import subprocess
import sys
from importlib.metadata import version
from pathlib import Path

import pytest

import bullet_search
from bullet_search.cli.main import main

REPO = Path(__file__).resolve().parent.parent
QUIET = ["--quiet", "--no-plots"]


def _without_timing(path: Path) -> dict:
    data = json.loads(path.read_text())
    data.pop("timing")
    return data


@pytest.fixture
def own_world(tmp_path: Path) -> Path:
    """world1 copied to a folder of its own, as a user's world file."""
    folder = tmp_path / "mine"
    folder.mkdir()
    path = folder / "mine.yaml"
    shutil.copy(REPO / "worlds" / "world1.yaml", path)
    return path


@pytest.mark.parametrize(("backend", "steps"), [("grid", "60"), ("bullet", "20")])
def test_config_json_repeats_the_run_from_another_directory(
    backend: str, steps: str, own_world: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(own_world.parent)
    argv = ["run", "--world", "mine.yaml", "--strategy", "ars", "--backend", backend]
    assert main([*argv, "--robots", "2", "--steps", steps, "--out", "first", *QUIET]) == 0
    first = own_world.parent / "first"
    config = json.loads((first / "config.json").read_text())
    assert config["world"] == str(own_world.resolve())  # not "mine.yaml", as typed
    assert config["world_sha256"] == hashlib.sha256(own_world.read_bytes()).hexdigest()

    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    assert main(["run", "--config", str(first / "config.json"), "--out", "again", *QUIET]) == 0
    assert _without_timing(elsewhere / "again" / "result.json") == _without_timing(
        first / "result.json"
    )
    assert json.loads((elsewhere / "again" / "config.json").read_text()) == config

    # options given on the command line override the file
    cmd = ["run", "--config", str(first / "config.json"), "--seed", "5", "--out", "s5", *QUIET]
    assert main(cmd) == 0
    changed = json.loads((elsewhere / "s5" / "config.json").read_text())
    assert changed == {**config, "seed": 5}


def test_edited_world_stops_a_replayed_config_in_one_line(
    own_world: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(own_world.parent)
    argv = ["run", "--world", "mine.yaml", "--backend", "grid", "--steps", "5", *QUIET]
    assert main([*argv, "--out", "before"]) == 0
    own_world.write_text(own_world.read_text() + "# edited\n")
    capsys.readouterr()
    assert main(["run", "--config", "before/config.json", "--out", "after", *QUIET]) == 2
    err = capsys.readouterr().err
    assert "the file changed since this config was written" in err
    assert len(err.strip().splitlines()) == 1
    assert not (own_world.parent / "after" / "result.json").exists()
    # naming the world again runs it as it is now
    cmd = ["run", "--config", "before/config.json", "--world", "mine.yaml", "--out", "now"]
    assert main([*cmd, *QUIET]) == 0


def test_yaml_config_with_a_world_relative_to_the_file(
    own_world: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    configs = tmp_path / "configs"
    configs.mkdir()
    (configs / "small.yaml").write_text(
        "world: ../mine/mine.yaml\nstrategy: frontier\nbackend: grid\nrobots: 2\nsteps: 7\n"
        "strategy_params: {replan_steps: 5}\n"
    )
    monkeypatch.chdir(tmp_path)
    assert (
        main(["run", "--config", "configs/small.yaml", "--param", "near_m=3.0", "--out", "r"]) == 0
    )
    config = json.loads((tmp_path / "r" / "config.json").read_text())
    assert config["world"] == str(own_world.resolve())
    assert (config["robots"], config["steps"], config["strategy"]) == (2, 7, "frontier")
    assert config["strategy_params"] == {"replan_steps": 5, "near_m": 3.0}


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("robtos: 3\n", "--config bad.yaml: unknown config key 'robtos' (did you mean 'robots'?)"),
        ("- 1\n- 2\n", "--config bad.yaml: expected a mapping of run settings, got list"),
        ("robots: [\n", "--config bad.yaml: not valid YAML"),
        ("robots: 0\n", "--config bad.yaml: --robots must be an integer >= 1, got 0"),
    ],
)
def test_bad_config_file_is_one_line_exit_2(
    content: str, message: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad.yaml").write_text(content)
    assert main(["run", "--config", "bad.yaml", "--backend", "grid"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"bullet-search: error: {message}") and "\n" not in err
    assert not (tmp_path / "runs").exists()


def test_edited_world_is_swept_again(
    own_world: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    db = tmp_path / "s.db"
    argv = ["sweep", "--worlds", str(own_world), "--strategies", "frontier", "--robots", "2"]
    argv += ["--seeds", "1", "--backend", "grid", "--db", str(db), "--jobs", "1"]
    argv += ["--steps", "4", "--k", "0.05"]  # not -q: that prints the database alone
    assert main(argv) == 0
    assert "ran 1 (1 ok, 0 failed)" in capsys.readouterr().out
    assert main(argv) == 0
    assert "ran 0 (0 ok, 0 failed)" in capsys.readouterr().out  # stored: not run again
    text = own_world.read_text()
    own_world.write_text(
        text.replace("boxes:", "boxes:\n  - {center_m: [3.0, 3.0], size_m: [0.4, 0.4]}", 1)
    )
    assert main(argv) == 0
    assert "ran 1 (1 ok, 0 failed)" in capsys.readouterr().out  # edited: run again


def test_result_json_records_provenance_without_importing_pybullet(tmp_path: Path) -> None:
    code = (
        "import json, sys\n"
        "from bullet_search import RunConfig, run\n"
        "result = run(RunConfig(backend='grid', robots=2, steps=3))\n"
        "print(json.dumps([result.to_dict()['provenance'], 'pybullet' in sys.modules]))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, check=True
    )
    provenance, imported = json.loads(done.stdout)
    assert imported is False
    versions = provenance["versions"]
    assert versions["python"] == ".".join(map(str, sys.version_info[:3]))
    for dist in ("numpy", "scipy", "pybullet", "shapely"):
        assert versions[dist] == version(dist)
    assert versions["bullet_search"] == bullet_search.__version__
    if (REPO / ".git").exists() and shutil.which("git"):
        head = subprocess.run(
            ["git", "-C", str(REPO), "rev-parse", "HEAD"], capture_output=True, text=True
        ).stdout.strip()
        assert provenance["source_revision"] == head
    else:
        assert provenance["source_revision"] is None
    assert provenance["platform"]["system"] and provenance["platform"]["machine"]
