"""`sweep --scheduler`: a real Dask scheduler and two workers on loopback, as subprocesses.

Same store, resume and failure behaviour as the local pool. Marked ``cluster`` (not skipped:
it runs in CI; deselect with ``-m "not cluster"`` when offline of 15 s).
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import signal
import subprocess
import time

import pytest
from sweep_helpers import TINY, subprocess_env

from bullet_search.cli.main import main
from bullet_search.experiments.store import Store

pytestmark = pytest.mark.cluster


def _stop(proc: subprocess.Popen) -> None:
    """Stop a process group this test started: SIGTERM, then SIGKILL after 5 s."""
    if proc.poll() is not None:
        return
    try:
        os.killpg(proc.pid, signal.SIGTERM)
        proc.wait(timeout=5)
    except (ProcessLookupError, subprocess.TimeoutExpired):
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=5)


@pytest.fixture
def cluster(tmp_path):
    """``tcp://127.0.0.1:PORT`` of a scheduler with two single-threaded workers."""
    dask = shutil.which("dask")
    if dask is None:
        pytest.fail("the `dask` command (dask[distributed]) is not installed")
    env = subprocess_env()
    sched_file = tmp_path / "scheduler.json"
    procs = []
    log = (tmp_path / "cluster.log").open("w")
    try:
        procs.append(
            subprocess.Popen(
                [
                    dask,
                    "scheduler",
                    "--host",
                    "127.0.0.1",
                    "--port",
                    "0",
                    "--no-dashboard",
                    "--scheduler-file",
                    str(sched_file),
                ],
                env=env,
                start_new_session=True,
                stdout=log,
                stderr=log,
            )
        )
        deadline = time.monotonic() + 30
        while not sched_file.exists() and time.monotonic() < deadline:
            assert procs[0].poll() is None, (tmp_path / "cluster.log").read_text()
            time.sleep(0.1)
        address = json.loads(sched_file.read_text())["address"]
        for _ in range(2):
            procs.append(
                subprocess.Popen(
                    [
                        dask,
                        "worker",
                        address,
                        "--nworkers",
                        "1",
                        "--nthreads",
                        "1",
                        "--no-dashboard",
                        "--memory-limit",
                        "0",
                    ],
                    env=env,
                    start_new_session=True,
                    stdout=log,
                    stderr=log,
                )
            )
        from distributed import Client

        with Client(address, timeout=20) as client:
            client.wait_for_workers(2, timeout=30)
        yield address
    finally:
        for proc in reversed(procs):
            _stop(proc)
        log.close()


def test_sweep_on_a_dask_cluster(capsys, tmp_path, cluster, explode):
    db = tmp_path / "s.db"
    argv = [
        "sweep",
        "--scheduler",
        cluster,
        "--db",
        str(db),
        "--backend",
        "grid",
        "--strategies",
        "explode,frontier",
        "--seeds",
        "3",
        *TINY,
    ]
    assert main(argv) == 1
    out = capsys.readouterr().out
    assert "ran 6 (3 ok, 3 failed)" in out and "Traceback" not in out
    with Store.open(db, readonly=True) as store:
        rows = list(store.rows())
        pids = {r[0] for r in store.conn.execute("SELECT pid FROM runs")}
    assert sorted((r.strategy, r.status) for r in rows) == (
        [("explode", "failed")] * 3 + [("frontier", "ok")] * 3
    )
    assert all("injected failure" in r.error for r in rows if r.status == "failed")
    assert os.getpid() not in pids and len(pids) == 2  # both workers ran runs
    stamps = {r.hash: r.started_at for r in rows}

    assert main(argv) == 0  # resume: nothing missing, failures skipped
    assert "ran 0 (0 ok, 0 failed)" in capsys.readouterr().out

    assert main([*argv, "--retry-failed", "--seeds", "4"]) == 1
    out = capsys.readouterr().out
    assert "ran 5 (1 ok, 4 failed)" in out  # 3 retried (still failing) + 2 new
    with Store.open(db, readonly=True) as store:
        rows = {r.hash: r for r in store.rows()}
    assert len(rows) == 8
    for h, started in stamps.items():
        row = rows[h]
        if row.strategy == "frontier":
            assert row.started_at == started and row.attempts == 1
        else:
            assert row.attempts == 2 and row.started_at != started
