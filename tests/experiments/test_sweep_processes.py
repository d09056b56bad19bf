"""Sweep processes (Linux, via /proc): none outlives its sweep; a crash fails only its run."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from sweep_helpers import TINY, subprocess_env

from bullet_search.cli.main import main
from bullet_search.experiments.store import Store


def descendants(pid: int) -> set[int]:
    """Every live process below ``pid`` (children, grandchildren), from /proc."""
    parents: dict[int, int] = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if fields[0] != "Z":  # zombies are dead, waiting only to be reaped
            parents[int(entry.name)] = int(fields[1])
    found: set[int] = set()
    frontier = {pid}
    while frontier:
        frontier = {p for p, pp in parents.items() if pp in frontier} - found
        found |= frontier
    return found


def alive(pids: set[int]) -> set[int]:
    out = set()
    for pid in pids:
        try:
            state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if state != "Z":
            out.add(pid)
    return out


def start_long_sweep(tmp_path: Path) -> subprocess.Popen:
    """A sweep of many whole runs on two local workers (minutes of work)."""
    return subprocess.Popen(
        [
            sys.executable,
            "-m",
            "bullet_search.cli.main",
            "sweep",
            "--db",
            str(tmp_path / "s.db"),
            "--backend",
            "grid",
            "--strategies",
            "frontier",
            "--seeds",
            "200",
            "--jobs",
            "2",
            "--quiet",
        ],
        cwd=tmp_path,
        env=subprocess_env(),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def wait_for_workers(proc: subprocess.Popen, count: int) -> set[int]:
    """Poll until the sweep has ``count`` worker processes (plus the resource tracker)."""
    for _ in range(1200):
        kids = descendants(proc.pid)
        if len(kids) >= count + 1:
            return kids
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.1)
    raise AssertionError("the sweep never started its workers")


def wait_gone(pids: set[int]) -> set[int]:
    """Give the processes up to a minute to exit; return those still alive."""
    for _ in range(600):
        if not alive(pids):
            return set()
        time.sleep(0.1)
    return alive(pids)


def test_sigterm_stops_the_sweep_and_every_worker(tmp_path):
    proc = start_long_sweep(tmp_path)
    kids = wait_for_workers(proc, 2)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 143, err
    assert "Traceback" not in err and "interrupted" in err, err
    assert wait_gone(kids) == set()
    with Store.open(tmp_path / "s.db", readonly=True) as store:
        assert all(r.status == "ok" for r in store.rows())  # nothing marked failed


def test_workers_die_when_the_sweep_is_killed(tmp_path):
    proc = start_long_sweep(tmp_path)
    kids = wait_for_workers(proc, 2)
    os.kill(proc.pid, signal.SIGKILL)
    proc.communicate(timeout=120)
    assert wait_gone(kids) == set()


def test_a_crashing_run_fails_alone_and_its_neighbours_still_run(capsys, tmp_path, explode):
    db = tmp_path / "s.db"
    code = main(
        [
            "sweep",
            "--db",
            str(db),
            "--backend",
            "grid",
            "--jobs",
            "2",
            *TINY,
            "--strategies",
            "crash,frontier",
            "--seeds",
            "3",
        ]
    )
    out = capsys.readouterr().out
    assert code == 1 and "ran 6 (3 ok, 3 failed)" in out, out
    with Store.open(db, readonly=True) as store:
        status = {(r.strategy, r.seed): r.status for r in store.rows()}
    assert status == {
        **{("crash", s): "failed" for s in range(3)},
        **{("frontier", s): "ok" for s in range(3)},
    }
