"""Classes of bad input that used to run silently, fail late or fail with an internal name.

Each class is tested with several members, through the console script or ``main`` as a user
would meet it: one line, exit 2, before any work; nothing written.
"""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path

import pytest

from bullet_search.cli.main import main
from bullet_search.config import RunConfig
from bullet_search.errors import InputError
from bullet_search.experiments.store import Store
from bullet_search.world.safe_yaml import loads_strict_json, read_plain_yaml
from tests.hostile.helpers import TINY_RUN, bullet_search


def one_line_exit_2(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.count("\n") == 1 and "Error:" not in err.split("error:", 1)[-1][:40], err
    return err


@pytest.mark.parametrize(
    "text,value",
    [
        ("a: 8:00", "8:00"),  # YAML 1.1: 480 (base 60)
        ("a: 1:30", "1:30"),
        ("a: 030", 30),  # YAML 1.1: octal 24
        ("a: 0o30", 24),
        ("a: 0x1f", 31),
        ("a: yes", "yes"),  # YAML 1.1: True
        ("a: off", "off"),
        ("a: 2026-12-25", "2026-12-25"),  # YAML 1.1: a date
        ("a: 1_000", "1_000"),
        ("a: 1e3", 1000.0),
        ("a: -.inf", float("-inf")),
        ("a: ~", None),
        ("a: FALSE", False),
    ],
)
def test_yaml_numbers_are_read_as_yaml_1_2_core(tmp_path, text, value):
    path = tmp_path / "c.yaml"
    path.write_text(text + "\n")
    got = read_plain_yaml(path, "c.yaml")["a"]
    assert got == value and type(got) is type(value)


@pytest.mark.parametrize("line", ["steps: 8:00", "seed: 1:30", "robots: yes"])
def test_yaml_1_1_readings_in_a_run_config_are_refused(capsys, tmp_path, line):
    config = tmp_path / "c.yaml"
    config.write_text(f"world: world2\nbackend: grid\n{line}\n")
    err = one_line_exit_2(capsys, ["run", "--config", str(config), "--out", str(tmp_path / "o")])
    assert line.split(":")[0] in err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize(
    "text,needle",
    [
        ('{"steps": 5, "steps": 7}', "duplicate key 'steps'"),
        ('{"strategy_params": {"a": 1, "a": 2}}', "duplicate key 'a'"),
        ('{"seed": 1' + "0" * 5000 + "}", "a number of 5001 characters"),
        ('{"k": 1e999}', "not a finite number"),
        ('{"k": NaN}', "not a finite number"),
        ('{"k": -Infinity}', "not a finite number"),
    ],
)
def test_json_configs_refuse_duplicates_huge_and_infinite_numbers(capsys, tmp_path, text, needle):
    config = tmp_path / "c.json"
    config.write_text(text)
    err = one_line_exit_2(capsys, ["run", "--config", str(config), *TINY_RUN])
    assert needle in err


@pytest.mark.parametrize(
    "param,needle",
    [
        ("block_cells=1" + "0" * 5000, "a number of 5001 characters"),
        ("block_cells=1e999", "not a finite number"),
        ('selection={"a": 1, "a": 2}', "duplicate key 'a'"),
        ("a=" + "[" * 100000 + "]" * 100000, "nested deeper than 8 levels"),
    ],
)
def test_strategy_params_refuse_huge_infinite_and_duplicated_values(capsys, param, needle):
    err = one_line_exit_2(
        capsys, ["run", "--world", "world2", "--strategy", "sos", "--param", param, *TINY_RUN]
    )
    assert needle in err


def test_loads_strict_json_keeps_plain_json():
    assert loads_strict_json('{"a": [1, 2.5, "x", null, true]}', "t") == {
        "a": [1, 2.5, "x", None, True]
    }
    with pytest.raises(json.JSONDecodeError):
        loads_strict_json("not json", "t")


@pytest.mark.parametrize("value", ["0.0001", "0.99", "0"])
def test_a_range_below_one_cell_is_refused(capsys, value):
    err = one_line_exit_2(capsys, ["run", "--world", "world2", "--range", value, *TINY_RUN])
    assert "range" in err


@pytest.mark.parametrize(
    "values",
    [
        {"motion_scale": 1e-300},
        {"motion_scale": 1e-4},
        {"sensing_range_cells": 1e-9},
        {"sensing_range_cells": 0.5, "steps": 5},
    ],
)
def test_the_api_refuses_the_same_values(values):
    with pytest.raises(InputError):
        RunConfig(world="world2", backend="grid", **values)


def test_sweep_set_motion_scale_tiny_is_refused_before_running(capsys, tmp_path):
    db = tmp_path / "s.db"
    argv = ["sweep", "--db", str(db), "--worlds", "world2", "--strategies", "frontier"]
    argv += ["--robots", "2", "--seeds", "1", "--backend", "grid", "--steps", "5"]
    err = one_line_exit_2(capsys, [*argv, "--set", "motion_scale=1e-300"])
    assert "motion_scale" in err and not db.exists()


def test_a_finished_run_sqlite_cannot_hold_is_stored_as_failed(tmp_path):
    store = Store.open(tmp_path / "s.db")
    config = RunConfig(world="world2", backend="grid", steps=3).to_dict()
    payload = {
        "config": config,
        "status": "ok",
        "result": {"tau": 10**30, "team": {}, "robots": [], "timing": {}},
    }
    assert store.record("ab" * 32, payload) is True
    row = store.conn.execute("SELECT status, error FROM runs").fetchone()
    assert row[0] == "failed" and "could not be stored" in row[1] and "OverflowError" in row[1]
    store.close()


def test_a_rollback_sqlite_already_made_does_not_mask_the_cause(tmp_path, monkeypatch):
    store = Store.open(tmp_path / "s.db")
    config = RunConfig(world="world2", backend="grid", steps=3).to_dict()
    real = store.conn

    class Interrupting:
        """A connection whose first INSERT is interrupted after SQLite rolled back."""

        in_transaction = False

        def execute(self, sql: str, *args: object):
            if sql.startswith("INSERT"):
                real.execute("ROLLBACK")
                raise KeyboardInterrupt
            return real.execute(sql, *args)

    monkeypatch.setattr(store, "conn", Interrupting())
    with pytest.raises(KeyboardInterrupt):
        store.record("cd" * 32, {"config": config, "status": "failed", "error": "x"})
    monkeypatch.setattr(store, "conn", real)
    assert real.execute("SELECT COUNT(*) FROM runs").fetchone() == (0,)
    store.close()


def test_help_on_an_ascii_terminal_is_printed_not_a_unicode_error(tmp_path):
    for argv in (["--help"], ["run", "--help"], ["sweep", "--help"], ["report", "--help"]):
        done = bullet_search(*argv, cwd=tmp_path, PYTHONIOENCODING="ascii", HOME=str(tmp_path))
        assert done.returncode == 0, done.stderr
        assert "UnicodeEncodeError" not in done.stderr and "usage:" in done.stdout


def test_a_budget_out_of_range_is_named_by_its_inputs_not_give_steps():
    from bullet_search.simulation.prepare import time_budget_steps

    config = RunConfig(world="world2", backend="grid", steps=5, motion_scale=1e-3)
    with pytest.raises(InputError) as info:
        time_budget_steps(config, 10**9, 10**9)  # tau ~ 1e17 steps: no --steps makes it a run
    assert "give --steps" not in str(info.value) and "motion_scale 0.001" in str(info.value)


def test_store_check_of_a_database_that_is_not_ours(tmp_path):
    path = tmp_path / "x.db"
    conn = sqlite3.connect(path)
    conn.execute("CREATE TABLE runs (x)")
    conn.commit()
    conn.close()
    with pytest.raises(InputError):
        Store.check(path)
    assert Path(path).read_bytes()[:16] == b"SQLite format 3\x00"


def _damaged_copy(run: Path, dest: Path, change) -> Path:
    import shutil

    shutil.copytree(run, dest)
    change(dest)
    return dest


def _set_result(**fields):
    def change(folder: Path) -> None:
        data = json.loads((folder / "result.json").read_text())
        data.update(fields)
        (folder / "result.json").write_text(json.dumps(data))

    return change


def _raw_result(text: str):
    return lambda folder: (folder / "result.json").write_text(text)


def _cell_m(value: float):
    def change(folder: Path) -> None:
        import numpy as np

        data = dict(np.load(folder / "explored.npz"))
        data["cell_m"] = np.float64(value)
        np.savez_compressed(folder / "explored.npz", **data)

    return change


RENDER_DAMAGE = {
    "tau NaN": (_set_result(tau=float("nan")), "not a finite number"),
    "tau 0": (_set_result(tau=0), "tau must be a whole number >= 1"),
    "tau negative": (_set_result(tau=-5), "tau must be a whole number >= 1"),
    "tau below steps_run": (_set_result(tau=2), "beyond tau"),
    "no robots": (_set_result(robots=[]), "robots must list"),
    "100000 meetings": (
        _set_result(meetings=[{"step": 1, "robots": [0, 1], "leader": 0}] * 100_000),
        "100000 meetings",
    ),
    "100000-deep JSON": (_raw_result("[" * 100_000 + "]" * 100_000), "nested deeper than 8 levels"),
    "duplicate keys": (_raw_result('{"tau": 1, "tau": 2}'), "duplicate key 'tau'"),
    "cell_m 1e300": (_cell_m(1e300), "cell_m 1e+300"),
    "cell_m inf": (_cell_m(float("inf")), "cell_m"),
}


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("finished") / "r"
    assert (
        main(
            [
                "run",
                "--world",
                "world2",
                "--backend",
                "grid",
                "--steps",
                "20",
                "-q",
                "--no-plots",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    return out


@pytest.mark.parametrize("damage,needle", RENDER_DAMAGE.values(), ids=RENDER_DAMAGE.keys())
def test_render_refuses_a_result_that_cannot_be_a_run(
    capsys, tmp_path, finished_run, damage, needle
):
    folder = _damaged_copy(finished_run, tmp_path / "d", damage)
    err = one_line_exit_2(capsys, ["render", str(folder), "--out", str(tmp_path / "v.mp4")])
    assert needle in err
    assert not (tmp_path / "v.mp4").exists()


@pytest.mark.parametrize("returned", [None, 42, "east", [1.0, 2.0]])
def test_a_plugin_act_that_returns_no_action_is_an_error_naming_robot_step_value(returned):
    from bullet_search.simulation.run import run
    from bullet_search.strategies.base import Agent, Idle, Strategy
    from bullet_search.strategies.registry import StrategyRegistry

    class Broken(Agent):
        def act(self, view):
            return returned if view.step >= 2 else Idle()

    class BrokenStrategy(Strategy):
        name = "broken"

        def make_agent(self, robot_id):
            return Broken(robot_id, self.ctx, self.rng.spawn(1)[0])

    registry = StrategyRegistry()
    registry.register(BrokenStrategy)
    config = RunConfig(world="world2", strategy="broken", backend="grid", robots=2, steps=5)
    with pytest.raises(TypeError) as info:
        run(config, registry=registry)
    message = str(info.value)
    assert "robot 0's act() at step 2" in message and repr(returned)[:10] in message


def test_run_with_another_world_is_labelled_with_the_world_it_ran_in():
    from bullet_search.simulation.run import run
    from bullet_search.world import load_world

    world3 = load_world("world3")
    result = run(RunConfig(world="world2", backend="grid", robots=2, steps=3), world=world3)
    assert result.world == "world3" and result.config["world"] == "world3"
    assert result.config["world_sha256"] is None
    same = run(
        RunConfig(world="world2", backend="grid", robots=2, steps=3), world=load_world("world2")
    )
    assert same.config["world"] == "world2"


def _stored(tmp_path: Path) -> Path:
    db = tmp_path / "s.db"
    argv = ["sweep", "--db", str(db), "--worlds", "world2", "--strategies", "frontier"]
    assert (
        main([*argv, "--robots", "2", "--seeds", "1", "--backend", "grid", "--steps", "3", "-q"])
        == 0
    )
    return db


@pytest.mark.parametrize(
    "damage,needle",
    [
        ("UPDATE meta SET value = 'two' WHERE key = 'schema_version'", "is not a number"),
        (
            "UPDATE meta SET value = '9" + "9" * 5000 + "' WHERE key = 'schema_version'",
            "not a number",
        ),
        ("DROP TABLE runs", "lacks the runs table"),
        ("DROP TABLE robots", "lacks the robots table"),
        ("ALTER TABLE runs DROP COLUMN wall_s", "lacks runs.wall_s"),
    ],
)
def test_a_damaged_store_is_one_line_for_every_command(capsys, tmp_path, damage, needle):
    db = _stored(tmp_path)
    conn = sqlite3.connect(db)
    conn.execute(damage)
    conn.commit()
    conn.close()
    for argv in (["report", "--db", str(db)], ["sweep", "--db", str(db), "--list"]):
        assert needle in one_line_exit_2(capsys, argv)


WALLED_IN = """name: pocket
size_m: [10.0, 10.0]
cell_m: 0.05
start_area: {center_m: [2.0, 2.0], size_m: [1.0, 1.0]}
walls:
  - {from_m: [0.0, 4.0], to_m: [4.0, 4.0], thickness_m: 0.2}
  - {from_m: [4.0, 0.0], to_m: [4.0, 4.0], thickness_m: 0.2}
"""


def test_a_walled_in_start_area_is_said_with_the_share_it_reaches(capsys, tmp_path):
    from bullet_search.world import load_world
    from bullet_search.world.pocket import start_reach_share

    path = tmp_path / "pocket.yaml"
    path.write_text(WALLED_IN)
    share = start_reach_share(load_world(path))
    assert 0.12 < share < 0.16  # the 3.9 m square pocket of a 10 m square world
    code = main(["run", "--world", str(path), *TINY_RUN[:-1], "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code == 0 and f"reaches only {100 * share:.1f} % of the free space" in err
    for shipped in ("open", "world1", "world2", "world3"):
        assert start_reach_share(load_world(shipped)) == 1.0


@pytest.mark.parametrize(
    "option,name", [("--physics-substeps", "physics_substeps"), ("--lidar-beams", "lidar_beams")]
)
def test_bullet_only_options_on_the_grid_are_said_and_not_recorded(capsys, tmp_path, option, name):
    out = tmp_path / "o"
    code = main(["run", "--world", "world2", *TINY_RUN[:-1], option, "77", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 0 and f"{option}: the grid backend ignores it" in err
    assert json.loads((out / "config.json").read_text())[name] == RunConfig().__getattribute__(name)


def test_a_file_size_limit_during_a_sweep_names_its_cause_and_the_store_resumes(tmp_path):
    import resource
    import subprocess

    from tests.hostile.helpers import cli_env, console_script

    db = tmp_path / "f.db"
    argv = [*console_script(), "sweep", "--db", str(db), "--worlds", "world2", "--strategies"]
    argv += ["frontier", "--robots", "2", "--seeds", "0-5", "--backend", "grid", "--steps"]
    argv += ["60", "-q", "--jobs", "1"]

    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (120 * 1024, 120 * 1024))

    done = subprocess.run(
        argv,
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=cli_env(HOME=str(tmp_path)),
        preexec_fn=limit,
        timeout=600,
    )
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    assert done.returncode == 1 and len(lines) == 1, done.stderr
    assert "cannot rollback" not in lines[0] and "error" in lines[0]
    again = subprocess.run(
        argv,
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=cli_env(HOME=str(tmp_path)),
        timeout=600,
    )
    assert again.returncode == 0, again.stderr
    with Store.open(db, readonly=True) as store:
        assert sorted(store.statuses().values()) == ["ok"] * 6
