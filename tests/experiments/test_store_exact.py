"""The store keeps every value it is given, in the right column (pinned by mutation testing)."""

from __future__ import annotations

import sqlite3

import numpy as np
import pytest
from sweep_helpers import fake_payload

from bullet_search.config import RunConfig
from bullet_search.errors import InputError
from bullet_search.experiments.codec import config_hash, encode_explored
from bullet_search.experiments.store import Store
from bullet_search.experiments.store_file import BUSY_TIMEOUT_S


def stored(tmp_path, **changes):
    config = RunConfig(world="world1", strategy="ars", robots=2, seed=7, backend="grid", k=0.5)
    payload = fake_payload(config, [40.0, 20.0], [10.0, 30.0], tau=200)
    payload.update(cpu_s=0.75, pid=4242, host="node-3", **changes)
    store = Store.open(tmp_path / "s.db")
    h = config_hash(config)
    assert store.record(h, payload)
    return store, h, config, payload


def test_every_column_of_a_run(tmp_path):
    store, h, config, payload = stored(tmp_path)
    (row,) = list(store.rows())
    assert (row.hash, row.world, row.strategy, row.n_robots, row.seed, row.backend) == (
        h,
        "world1",
        "ars",
        2,
        7,
        "grid",
    )
    assert row.k == 0.5 and row.variant == "k=0.5" and row.status == "ok" and row.error is None
    assert row.config["seed"] == 7 and row.result["tau"] == 200
    assert (row.started_at, row.finished_at) == (payload["started_at"], payload["finished_at"])
    assert row.wall_s == 1.0 and row.attempts == 1
    raw = store.conn.execute(
        "SELECT tau, area_max_cells, free_cells, steps_run, cpu_s, pid, host, "
        "coverage_mean_pct, union_cells FROM runs"
    ).fetchone()
    assert raw == (200, 10_000, 50_000, 3, 0.75, 4242, "node-3", 30.0, 1000)
    assert store.robot_coverages([h]) == [(h, 0, 40.0, 10.0), (h, 1, 20.0, 30.0)]
    store.close()


def test_failed_runs_and_lookups(tmp_path):
    store, h, config, payload = stored(tmp_path)
    other = config.replace(seed=8)
    h2 = config_hash(other)
    store.record(
        h2,
        {
            **fake_payload(other, [1.0, 1.0]),
            "status": "failed",
            "result": None,
            "error": "Boom: bad\ntrace",
        },
    )
    failed = list(store.rows(status="failed"))
    assert [r.seed for r in failed] == [8] and failed[0].error == "Boom: bad\ntrace"
    assert [r.seed for r in store.rows(status="ok")] == [7]
    with pytest.raises(InputError, match=f"run {h2[:12]}: failed, it has no result"):
        store.load_result(h2)
    with pytest.raises(InputError, match="not in"):
        store.load_result("0" * 64)
    result = store.load_result(h)
    assert result.extras == {} and result.strategy == "ars" and result.tau == 200
    letters = next(i for i in range(6, 64) if any(c in "abcdef" for c in h[:i]))
    assert store.resolve_hash(h[:letters].upper()) == h
    store.close()


def test_explored_map_round_trip(tmp_path):
    owner = np.array([[0, 1], [-1, 0]], np.int16)
    obstacles = np.array([[False, False], [True, False]])
    store, h, _, _ = stored(tmp_path, explored=encode_explored(owner, obstacles, 0.05))
    got_owner, got_obstacles, cell_m = store.explored(h)
    assert (got_owner == owner).all() and (got_obstacles == obstacles).all() and cell_m == 0.05
    assert store.explored("0" * 64) is None
    store.close()


def test_busy_timeout_is_restored_after_the_write_probe(tmp_path):
    store, *_ = stored(tmp_path)
    assert store.conn.execute("PRAGMA busy_timeout").fetchone()[0] == int(BUSY_TIMEOUT_S * 1000)
    store.close()


def test_a_damaged_file_is_caught_by_the_thorough_check(tmp_path):
    store, *_ = stored(tmp_path)
    store.conn.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    store.close()
    db = tmp_path / "s.db"
    conn = sqlite3.connect(db)
    pages = conn.execute("PRAGMA page_count").fetchone()[0]
    conn.close()
    raw = bytearray(db.read_bytes())
    size = len(raw) // pages
    raw[size * (pages - 1) :] = b"\x07" * size  # trash the last b-tree page
    db.write_bytes(bytes(raw))
    with pytest.raises(InputError, match="damaged"):
        Store.check(db)


def test_empty_short_and_truncated_files(tmp_path):
    empty = tmp_path / "empty.db"
    empty.write_bytes(b"")
    assert Store.check(empty) is False  # an empty file is a store to be made
    short = tmp_path / "short.db"
    short.write_bytes(b"SQLite format 3\x00" + b"\x00" * 20)  # a header cut short
    with pytest.raises(InputError, match="not an SQLite database"):
        Store.check(short)


def test_timing_and_many_robot_rows(tmp_path):
    store, h, config, payload = stored(tmp_path)
    (timing,) = store.conn.execute("SELECT timing_json FROM runs").fetchone()
    assert timing == '{"wall_s": 0.01}'
    hashes = [h]
    for seed in range(600):  # more than one 500-hash chunk
        other = config.replace(seed=1000 + seed)
        hashes.append(config_hash(other))
        store.record(hashes[-1], fake_payload(other, [5.0, 6.0]))
    rows = store.robot_coverages(hashes)
    assert len(rows) == 2 * len(hashes) and {r[0] for r in rows} == set(hashes)
    store.close()


def test_store_targets_judged_before_any_write(tmp_path):
    empty = tmp_path / "empty.db"
    empty.write_bytes(b"")
    assert Store.check(empty) is False  # an empty file is a database to be made
    short = tmp_path / "short.db"
    short.write_bytes(b"SQLite format 3\x00" + bytes(20))  # the magic, but no full header
    with pytest.raises(InputError, match=rf"^--db {short}: not an SQLite database"):
        Store.check(short)
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(
        InputError, match=rf"^--db {blocker}/r.db: cannot create the database there$"
    ):
        Store.check(blocker / "r.db")
    missing = tmp_path / "missing.db"
    with pytest.raises(InputError, match=rf"^--db {missing}: no such database"):
        Store.open(missing, readonly=True)
    assert short.read_bytes() == b"SQLite format 3\x00" + bytes(20) and not missing.exists()
