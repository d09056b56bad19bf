"""Sweeps lose nothing (docs/design.md): SIGKILL the sweep mid-way, start it again, check."""

from __future__ import annotations

import contextlib
import os
import signal
import sqlite3
import subprocess
import sys
import time

from sweep_helpers import REPO, subprocess_env

from bullet_search.cli.main import main
from bullet_search.experiments.codec import config_hash
from bullet_search.experiments.plan import Axes, build_plan, expand, parse_seeds, validate

SEEDS = "0-19"
ARGS = [
    "sweep",
    "--worlds",
    "world2",
    "--strategies",
    "frontier",
    "--robots",
    "3",
    "--seeds",
    SEEDS,
    "--backend",
    "grid",
    "--k",
    "0.05",
    "--steps",
    "40",
    "--jobs",
    "1",
    "--quiet",
]


def ok_stamps(db):
    conn = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        return dict(conn.execute("SELECT hash, started_at FROM runs WHERE status = 'ok'"))
    finally:
        conn.close()


def test_killed_sweep_resumes_without_repeating_or_losing_runs(tmp_path, capsys):
    db = tmp_path / "s.db"
    proc = subprocess.Popen(
        [sys.executable, "-m", "bullet_search.cli.main", *ARGS, "--db", str(db)],
        cwd=REPO,
        env=subprocess_env(),
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    try:
        deadline = time.monotonic() + 60
        before: dict[str, str] = {}
        while time.monotonic() < deadline and proc.poll() is None:
            if db.exists():
                try:
                    before = ok_stamps(db)
                except sqlite3.OperationalError:  # schema not there yet
                    before = {}
                if len(before) >= 3:
                    break
            time.sleep(0.05)
        assert proc.poll() is None, proc.stderr.read().decode()
        assert 3 <= len(before) < 20
        os.kill(proc.pid, signal.SIGKILL)  # the parent only; its worker is orphaned
        proc.wait(timeout=10)
    finally:
        with contextlib.suppress(ProcessLookupError):  # the orphaned worker of this sweep
            os.killpg(proc.pid, signal.SIGKILL)
    after_kill = ok_stamps(db)
    assert set(before) <= set(after_kill) and len(after_kill) < 20

    loud = [a for a in ARGS if a != "--quiet"]  # -q would print the database alone
    assert main([*loud, "--db", str(db)]) == 0
    out = capsys.readouterr().out
    assert f"ran {20 - len(after_kill)} ({20 - len(after_kill)} ok, 0 failed)" in out
    final = ok_stamps(db)
    expected = {
        config_hash(c)
        for c in expand(
            validate(
                build_plan(
                    None,
                    Axes(
                        worlds=("world2",),
                        strategies=("frontier",),
                        robots=(3,),
                        seeds=parse_seeds(SEEDS),
                        backends=("grid",),
                        base={"k": 0.05, "steps": 40},
                    ),
                )
            )
        )
    }
    assert set(final) == expected
    conn = sqlite3.connect(db)
    assert conn.execute("SELECT COUNT(*), COUNT(DISTINCT hash) FROM runs").fetchone() == (20, 20)
    assert conn.execute("SELECT MAX(attempts) FROM runs").fetchone() == (1,)
    conn.close()
    for h, started in after_kill.items():  # finished runs were not run again
        assert final[h] == started


def test_two_sweeps_on_one_database_keep_every_run_exactly_once(tmp_path):
    db = tmp_path / "s.db"
    argv = [
        sys.executable,
        "-m",
        "bullet_search.cli.main",
        "sweep",
        "--worlds",
        "world2",
        "--strategies",
        "frontier",
        "--robots",
        "2",
        "--seeds",
        "8",
        "--backend",
        "grid",
        "--k",
        "0.05",
        "--steps",
        "10",
        "--jobs",
        "1",
        "--quiet",
        "--db",
        str(db),
    ]
    procs = [
        subprocess.Popen(
            argv,
            cwd=REPO,
            env=subprocess_env(),
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for _ in range(2)
    ]
    results = [p.communicate(timeout=120) for p in procs]
    assert [p.returncode for p in procs] == [0, 0], results
    conn = sqlite3.connect(db)
    try:
        assert conn.execute("PRAGMA integrity_check").fetchone() == ("ok",)
        assert conn.execute(
            "SELECT COUNT(*), COUNT(DISTINCT hash), SUM(status = 'ok'), MAX(attempts) FROM runs"
        ).fetchone() == (8, 8, 8, 1)
        assert conn.execute("SELECT COUNT(*) FROM robots").fetchone() == (16,)
    finally:
        conn.close()
