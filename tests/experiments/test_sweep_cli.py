"""`bullet-search sweep`: resume, failures stored with their error, --retry-failed, bad input."""

from __future__ import annotations

import sqlite3

import pytest
from sweep_helpers import TINY

from bullet_search.cli.main import main
from bullet_search.experiments.store import Store


def sweep(capsys, db, *argv):
    code = main(["sweep", "--db", str(db), "--backend", "grid", "--jobs", "2", *TINY, *argv])
    out, err = capsys.readouterr()
    return code, out, err


def stamps(db):
    conn = sqlite3.connect(db)
    try:
        return dict(conn.execute("SELECT hash, started_at FROM runs").fetchall())
    finally:
        conn.close()


def test_sweep_stores_every_run_and_resume_runs_only_missing(capsys, tmp_path):
    db = tmp_path / "s.db"
    code, out, _ = sweep(capsys, db, "--strategies", "frontier,ars", "--seeds", "2")
    assert code == 0, out
    assert "ran 4 (4 ok, 0 failed)" in out
    first = stamps(db)
    assert len(first) == 4
    code, out, _ = sweep(capsys, db, "--strategies", "frontier,ars", "--seeds", "2")
    assert code == 0 and "ran 0 (0 ok, 0 failed)" in out and "4 were already stored" in out
    code, out, _ = sweep(capsys, db, "--strategies", "frontier,ars", "--seeds", "3")
    assert "ran 2 (2 ok, 0 failed)" in out
    now = stamps(db)
    assert len(now) == 6 and all(now[h] == t for h, t in first.items())
    assert main(["sweep", "--list", "--db", str(db)]) == 0
    listing = capsys.readouterr().out
    assert "6 runs (6 ok, 0 failed)" in listing
    lines = [ln.split() for ln in listing.splitlines() if "world2" in ln]
    assert sorted((ln[-4], ln[-2], ln[-1]) for ln in lines) == [
        ("ars", "3", "0"),
        ("frontier", "3", "0"),
    ]


def test_a_failing_run_is_stored_with_its_error_and_the_rest_complete(
    capsys, tmp_path, explode, monkeypatch
):
    db = tmp_path / "s.db"
    code, out, err = sweep(capsys, db, "--strategies", "explode,frontier", "--seeds", "2")
    assert code == 1
    assert "ran 4 (2 ok, 2 failed)" in out
    assert "RuntimeError: injected failure for the sweep tests" in err  # a warning: stderr
    assert "Traceback" not in out + err
    with Store.open(db, readonly=True) as store:
        rows = {(r.strategy, r.seed): r for r in store.rows()}
    assert {k: r.status for k, r in rows.items()} == {
        ("explode", 0): "failed",
        ("explode", 1): "failed",
        ("frontier", 0): "ok",
        ("frontier", 1): "ok",
    }
    error = rows[("explode", 0)].error
    assert error.startswith("RuntimeError: injected failure for the sweep tests")
    assert "Traceback (most recent call last)" in error and "make_agent" in error
    # failed runs are not repeated by a plain restart ...
    monkeypatch.setenv("SWEEP_TEST_EXPLODE", "0")
    code, out, err = sweep(capsys, db, "--strategies", "explode,frontier", "--seeds", "2")
    assert code == 0 and "ran 0" in out and "2 failed before, skipped" in out
    # ... but by --retry-failed, which replaces them
    ok_before = {h: t for h, t in stamps(db).items()}
    code, out, _ = sweep(
        capsys, db, "--strategies", "explode,frontier", "--seeds", "2", "--retry-failed"
    )
    assert code == 0 and "ran 2 (2 ok, 0 failed)" in out
    with Store.open(db, readonly=True) as store:
        rows = {(r.strategy, r.seed): r for r in store.rows()}
    assert all(r.status == "ok" and r.error is None for r in rows.values())
    assert rows[("explode", 0)].attempts == 2 and rows[("frontier", 0)].attempts == 1
    assert stamps(db)[rows[("frontier", 1)].hash] == ok_before[rows[("frontier", 1)].hash]


def test_a_worker_that_dies_fails_its_runs_and_the_sweep_goes_on(capsys, tmp_path, explode):
    db = tmp_path / "s.db"
    code, out, err = sweep(
        capsys, db, "--strategies", "crash,frontier", "--seeds", "2", "--jobs", "1"
    )
    assert code == 1 and "ran 4 (2 ok, 2 failed)" in out, out + err
    with Store.open(db, readonly=True) as store:
        rows = {(r.strategy, r.seed): r for r in store.rows()}
    assert {k: r.status for k, r in rows.items()} == {
        ("crash", 0): "failed",
        ("crash", 1): "failed",
        ("frontier", 0): "ok",
        ("frontier", 1): "ok",
    }
    assert all("BrokenProcessPool" in rows[("crash", s)].error for s in (0, 1))


BAD = [
    (["--seeds", "0"], "--seeds 0: no seeds"),
    (["--worlds", ""], "--worlds is empty"),
    (["--strategies", " , "], "--strategies is empty"),
    (["--worlds", "world2,nowhere"], "unknown world 'nowhere'"),
    (["--strategies", "frontier,frontierr"], "strategy not registered: frontierr"),
    (["--preset", "nope"], "unknown preset 'nope'"),
    (["--robots", "0"], "at least 1 robot"),
    (["--backend", "grd"], "unknown backend 'grd'"),
    (["--set", "seed=3"], "--set seed"),
    (["--set", "bogus=3"], "unknown config key 'bogus'"),
    (["--jobs", "0"], "--jobs must be >= 1"),
    (["--scheduler", "tcp://127.0.0.1:9", "--scheduler-timeout", "0.5"], "cannot connect"),
    (["--scheduler", "tcp://10.0.0.5:99999"], "port 99999 is not in 1..65535"),
    (["--scheduler", "tcp://10.0.0.5:0"], "port 0 is not in 1..65535"),
    (["--set", "strategy_params=" + '{"a":' * 3000 + "1" + "}" * 3000], "nested deeper than 8"),
    (["--set", "novalue"], "--set 'novalue': expected KEY=VALUE"),
]


@pytest.mark.parametrize("extra,needle", BAD)
def test_bad_input_is_one_line_exit_2_and_writes_nothing(capsys, tmp_path, extra, needle):
    db = tmp_path / "runs" / "s.db"
    code, out, err = sweep(capsys, db, "--strategies", "frontier", *extra)
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert code == 2 and len(lines) == 1 and needle in lines[0], err
    assert "Traceback" not in err
    assert not (tmp_path / "runs").exists()


def test_paper_preset_names_the_missing_strategies(capsys, tmp_path, monkeypatch):
    from bullet_search.strategies import registry

    monkeypatch.setattr(registry, "BUILTIN", {"frontier": registry.BUILTIN["frontier"]})
    only_frontier = registry.StrategyRegistry()  # the process's registry stays as it is
    monkeypatch.setattr(registry, "default_registry", lambda: only_frontier)
    code, _, err = sweep(capsys, tmp_path / "s.db", "--preset", "paper")
    assert code == 2
    assert "strategy not registered: sos, ars, prs" in err and "--strategies" in err
    code, out, _ = sweep(
        capsys,
        tmp_path / "s.db",
        "--preset",
        "paper",
        "--strategies",
        "frontier",
        "--robots",
        "2",
        "--dry-run",
    )
    assert code == 0 and "sweep: 1 run, none stored" in out


def test_paper_preset_dry_run_counts(capsys, tmp_path):
    code = main(
        [
            "sweep",
            "--preset",
            "paper",
            "--strategies",
            "frontier",
            "--dry-run",
            "--db",
            str(tmp_path / "s.db"),
        ]
    )
    out = capsys.readouterr().out
    assert code == 0 and "sweep: 304 runs, none stored" in out  # 3 worlds x 2 N x 50 + 4
    assert not (tmp_path / "s.db").exists()


@pytest.mark.parametrize(
    "command", [["sweep"], ["sweep", "--list"], ["report"], ["report", "--out", "REP"], ["compare"]]
)
@pytest.mark.parametrize("content", [b"not a database at all" * 10, "foreign"])
def test_corrupt_or_foreign_database_exit_2_untouched(capsys, tmp_path, command, content):
    db = tmp_path / "x.db"
    if content == "foreign":
        conn = sqlite3.connect(db)
        conn.execute("CREATE TABLE runs (hash TEXT)")
        conn.commit()
        conn.close()
    else:
        db.write_bytes(content)
    before = db.read_bytes()
    argv = [a.replace("REP", str(tmp_path / "rep")) for a in command]
    extra = (
        ["--strategies", "frontier", *TINY]
        if command[0] in ("sweep", "compare") and ("--list" not in command)
        else []
    )
    code = main([*argv, "--db", str(db), *extra])
    err = capsys.readouterr().err
    assert code == 2 and "--db" in err and len(err.strip().splitlines()) == 1, err
    assert db.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.db"]
