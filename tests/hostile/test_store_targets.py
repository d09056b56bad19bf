"""The sweep database is checked before any run: locked, read-only, damaged, foreign."""

from __future__ import annotations

import sqlite3

import pytest

from bullet_search.cli.main import main
from bullet_search.errors import InputError
from bullet_search.experiments import store_file as store_module
from bullet_search.experiments.store import Store

SWEEP = ["sweep", "--strategies", "frontier", "--seeds", "2", "--steps", "3", "--quiet"]


def never_run(*args, **kwargs):
    raise AssertionError("a run started although the database cannot take its result")


def test_a_locked_database_is_refused_before_any_run(capsys, tmp_path, monkeypatch):
    db = tmp_path / "s.db"
    Store.open(db).close()
    monkeypatch.setattr(store_module, "LOCK_PROBE_S", 0.2)
    monkeypatch.setattr("bullet_search.experiments.sweep.Runner.run_local", never_run)
    holder = sqlite3.connect(db, isolation_level=None)
    holder.execute("BEGIN EXCLUSIVE")
    try:
        assert main([*SWEEP, "--db", str(db)]) == 2
    finally:
        holder.execute("ROLLBACK")
        holder.close()
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "locked by another process" in err


def test_a_read_only_database_is_refused_before_any_run(capsys, tmp_path, monkeypatch):
    db = tmp_path / "s.db"
    Store.open(db).close()
    monkeypatch.setattr("bullet_search.experiments.sweep.Runner.run_local", never_run)
    # Root ignores file modes, so the read-only file system is what is simulated here.
    monkeypatch.setattr(store_module, "read_only_fs", lambda path: True)
    assert main([*SWEEP, "--db", str(db)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "read-only" in err
    assert main(["sweep", "--list", "--db", str(db)]) == 0  # reading still works


def test_the_write_probe_reports_sqlite_refusals_in_one_line(tmp_path):
    db = tmp_path / "s.db"
    Store.open(db).close()
    conn = sqlite3.connect(f"{db.resolve().as_uri()}?mode=ro", uri=True, isolation_level=None)
    with pytest.raises(InputError, match="read-only"):
        store_module.probe_write(conn, db)
    conn.close()


@pytest.mark.parametrize(
    "text,needle",
    [
        ("database disk image is malformed", "damaged"),
        ("database is locked", "locked"),
        ("attempt to write a readonly database", "read-only"),
        ("disk I/O error\nline two", "cannot use the database (disk I/O error line two)"),
    ],
)
def test_sqlite_problems_are_named_in_one_line(text, needle):
    message = store_module.sqlite_problem(sqlite3.OperationalError(text))
    assert needle in message and "\n" not in message


def test_a_new_database_on_a_read_only_file_system(tmp_path, monkeypatch):
    monkeypatch.setattr(store_module, "read_only_fs", lambda path: True)
    with pytest.raises(InputError, match="read-only file system"):
        Store.check(tmp_path / "new.db")
    assert list(tmp_path.iterdir()) == []


def test_empty_db_path_is_refused():
    with pytest.raises(InputError, match="--db is empty"):
        Store.check("")  # type: ignore[arg-type]
