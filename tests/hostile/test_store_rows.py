"""A sweep database whose rows were damaged (edited, copied from elsewhere): one line, exit 2,
before the report writes anything; the undamaged store still reports."""

from __future__ import annotations

import shutil
import sqlite3

import numpy as np
import pytest

from bullet_search.cli.main import main
from bullet_search.experiments.codec import _npz
from bullet_search.experiments.store import Store

SWEEP = ["sweep", "--strategies", "sos,ars", "--seeds", "1", "--steps", "12", "--quiet"]


@pytest.fixture(scope="module")
def good_db(tmp_path_factory):
    db = tmp_path_factory.mktemp("store") / "s.db"
    assert main([*SWEEP, "--db", str(db)]) == 0
    return db


def _other_series() -> bytes:
    """A series blob of one robot and one step (the runs have three robots, 13 steps)."""
    series = {"coverage_cells": np.zeros((1, 1), np.int32), "interrupted": np.zeros((1, 1), bool)}
    return _npz(
        poses=np.zeros((1, 1, 3), np.float32),
        union_cells=np.zeros(1, np.int32),
        sensed_cells=np.zeros((1, 1), np.int32),
        **series,
    )


ONE = "(SELECT hash FROM runs ORDER BY hash LIMIT 1)"

DAMAGE = {
    "result_json not JSON": ("UPDATE runs SET result_json = '{x'", "result_json"),
    "result_json a list": ("UPDATE runs SET result_json = '[1]'", "not a mapping"),
    "result_json without robots": (
        "UPDATE runs SET result_json = json_remove(result_json, '$.robots')",
        "robots missing",
    ),
    "result_json a robot's coverage a word": (
        "UPDATE runs SET result_json = json_set(result_json, '$.robots[0].coverage_pct', 'x')",
        "coverage_pct",
    ),
    "config_json not JSON": ("UPDATE runs SET config_json = '{x'", "config_json"),
    "config_json an unknown key": (
        "UPDATE runs SET config_json = json_set(config_json, '$.spead', 1)",
        "spead",
    ),
    "config_json a word for k": (
        "UPDATE runs SET config_json = json_set(config_json, '$.k', 'x')",
        "--k",
    ),
    "series not npz": ("UPDATE runs SET series = x'00112233'", "series blob"),
    "series of another team": ("UPDATE runs SET series = ?", "another length or team"),
    "explored not npz": ("UPDATE runs SET explored = x'00112233'", "explored blob"),
    "coverage a word": ("UPDATE robots SET coverage_pct = 'abc'", "robot row"),
    "coverage infinite": ("UPDATE robots SET coverage_pct = 1e999", "robot row"),
    "robot id beyond the team": (
        f"UPDATE robots SET robot_id = 99 WHERE hash = {ONE} AND robot_id = 0",
        "robot row",
    ),
    "a robot row gone": (f"DELETE FROM robots WHERE hash = {ONE} AND robot_id = 1", "missing"),
    "losses not JSON": ("UPDATE robots SET losses_json = '{x'", "losses_json"),
    "losses a list": ("UPDATE robots SET losses_json = '[1, 2]'", "losses_json"),
    "losses a word": (
        "UPDATE robots SET losses_json = json_set(losses_json, '$.own', 'x')",
        "losses_json",
    ),
    "team size a word": ("UPDATE runs SET n_robots = 'three'", "wrong type"),
    "tau zero": ("UPDATE runs SET tau = 0", "wrong type"),
}


@pytest.mark.parametrize("name", list(DAMAGE))
def test_a_damaged_row_is_one_line_and_no_report(capsys, tmp_path, good_db, name):
    sql, needle = DAMAGE[name]
    db = tmp_path / "d.db"
    shutil.copy(good_db, db)
    conn = sqlite3.connect(db)
    conn.execute(sql, (_other_series(),) if "?" in sql else ())
    conn.commit()
    conn.close()
    out = tmp_path / "report"
    capsys.readouterr()
    assert main(["report", "--db", str(db), "--out", str(out), "--no-videos", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "is damaged" in err and needle in err, (name, err)
    assert not out.exists()


def test_the_undamaged_store_reports_and_loads(capsys, tmp_path, good_db):
    out = tmp_path / "report"
    assert main(["report", "--db", str(good_db), "--out", str(out), "--no-videos", "-q"]) == 0
    assert (out / "report.md").is_file()
    with Store.open(good_db, readonly=True) as store:
        for row in store.rows(status="ok"):
            result = store.load_result(row.hash)
            assert result.series.poses.shape == (13, 3, 3)  # steps 0..12 of three robots


def test_a_blob_that_unpacks_too_big_is_refused(capsys, tmp_path, good_db, monkeypatch):
    from bullet_search.simulation import npz

    monkeypatch.setattr(npz, "MAX_ARRAY_BYTES", 100)  # the runs' poses are 13 x 3 x 3 x 4 bytes
    out = tmp_path / "report"
    assert main(["report", "--db", str(good_db), "--out", str(out), "--no-videos", "-q"]) == 2
    err = capsys.readouterr().err
    assert "unpacks to more than 100 bytes" in err and not out.exists()
