"""`bullet-search export`: a store's runs or robots as CSV / JSON (no pandas) or Parquet."""

from __future__ import annotations

import csv
import json
import sqlite3
import stat
import sys

import pytest

from bullet_search.cli.main import main
from bullet_search.metrics.losses import BUCKETS


@pytest.fixture(scope="module")
def db(tmp_path_factory):
    path = tmp_path_factory.mktemp("export") / "s.db"
    argv = ["sweep", "--db", str(path), "--backend", "grid", "--worlds", "world1"]
    argv += ["--strategies", "sos,frontier", "--robots", "2", "--seeds", "2", "--steps", "12"]
    assert main([*argv, "--jobs", "1", "-q"]) == 0
    return path


def _stored(db, sql):
    with sqlite3.connect(db) as conn:
        return conn.execute(sql).fetchall()


def test_runs_to_csv_match_the_store(db, tmp_path, capsys):
    capsys.readouterr()
    out = tmp_path / "runs.csv"
    assert main(["export", "--db", str(db), "--out", str(out)]) == 0
    assert capsys.readouterr().out == f"export: 4 runs to {out}\n"
    rows = list(csv.DictReader(out.open()))
    stored = dict(_stored(db, "SELECT hash, coverage_mean_pct FROM runs"))
    assert {r["hash"]: float(r["coverage_mean_pct"]) for r in rows} == stored
    assert [(r["strategy"], r["seed"]) for r in rows] == [
        ("frontier", "0"),
        ("frontier", "1"),
        ("sos", "0"),
        ("sos", "1"),
    ]
    assert {r["status"] for r in rows} == {"ok"} and {r["error"] for r in rows} == {""}
    assert stat.S_IMODE(out.stat().st_mode) & 0o044 == 0o044  # readable like any output


def test_robots_to_json_carry_each_robots_losses(db, tmp_path, capsys):
    out = tmp_path / "robots.json"
    assert main(["export", "--db", str(db), "--out", str(out), "--robots", "-q"]) == 0
    assert capsys.readouterr().out == f"{out}\n"
    rows = json.loads(out.read_text())
    assert len(rows) == 8  # 4 runs x 2 robots
    stored = {
        (h, i): (cov, json.loads(losses))
        for h, i, cov, losses in _stored(
            db, "SELECT hash, robot_id, coverage_pct, losses_json FROM robots"
        )
    }
    for row in rows:
        cov, losses = stored[(row["hash"], row["robot_id"])]
        assert row["coverage_pct"] == cov
        assert {b: row[f"loss_{b}_pct"] for b in BUCKETS} == {b: losses[b] for b in BUCKETS}
        assert sum(row[f"loss_{b}_pct"] for b in BUCKETS) == pytest.approx(100.0, abs=1e-3)


def test_parquet_reads_back(db, tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    out = tmp_path / "runs.parquet"
    assert main(["export", "--db", str(db), "--out", str(out), "-q"]) == 0
    table = pq.read_table(out)
    assert table.num_rows == 4 and table.column("n_robots").to_pylist() == [2, 2, 2, 2]


def test_parquet_without_pyarrow_and_bad_names_are_one_line(db, tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "pyarrow", None)  # as if not installed
    cases = [
        (tmp_path / "r.parquet", "Parquet needs pyarrow (pip install pyarrow)"),
        (tmp_path / "r.xlsx", "must end with .csv, .json, .parquet"),
        (tmp_path / "missing" / "r.csv", "does not exist"),
        (tmp_path, "must end with"),
    ]
    for out, needle in cases:
        assert main(["export", "--db", str(db), "--out", str(out)]) == 2
        err = capsys.readouterr().err.strip()
        assert "\n" not in err and needle in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # nothing written
    assert (
        main(["export", "--db", str(tmp_path / "none.db"), "--out", str(tmp_path / "a.csv")]) == 2
    )
    assert not (tmp_path / "a.csv").exists()
