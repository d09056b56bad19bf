"""The result store: config hash, round trip of a real run, upsert rules, refusing foreign files."""

from __future__ import annotations

import hashlib
import json
import sqlite3
import subprocess
import sys

import numpy as np
import pytest
from sweep_helpers import fake_payload, subprocess_env

from bullet_search.config import RunConfig
from bullet_search.errors import InputError
from bullet_search.experiments.codec import canonical_config, config_hash, decode_series
from bullet_search.experiments.store import Store, variant_of
from bullet_search.experiments.store_file import APPLICATION_ID
from bullet_search.experiments.worker import execute_run

TINY = RunConfig(
    world="world2", strategy="frontier", robots=2, seed=3, k=0.05, backend="grid", steps=6
)


def test_hash_is_sha256_of_canonical_json_and_stable():
    data = TINY.to_dict()
    text = json.dumps(data, sort_keys=True, separators=(",", ":"))
    assert config_hash(TINY) == hashlib.sha256(text.encode()).hexdigest()
    shuffled = dict(reversed(list(data.items())))
    assert config_hash(shuffled) == config_hash(TINY)
    assert config_hash(TINY.replace(k=1)) == config_hash(TINY.replace(k=1.0))
    assert config_hash(TINY.replace(seed=4)) != config_hash(TINY)
    code = (
        "from bullet_search.config import RunConfig;"
        "from bullet_search.experiments.codec import config_hash;"
        f"print(config_hash(RunConfig.from_dict({data!r})))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env=subprocess_env(PYTHONHASHSEED="123"),
        check=True,
    ).stdout.strip()
    assert out == config_hash(TINY)


def test_variant_names_only_non_default_settings():
    assert variant_of(canonical_config(RunConfig(world="world1", seed=5))) == ""
    assert variant_of(canonical_config(TINY)) == "k=0.05, steps=6"


def test_round_trip_of_a_real_run(tmp_path):
    from bullet_search.simulation.run import run

    payload = execute_run(TINY.to_dict())
    assert payload["status"] == "ok", payload["error"]
    db = tmp_path / "s.db"
    with Store.open(db) as store:
        assert store.record(config_hash(TINY), payload)
    with Store.open(db, readonly=True) as store:
        (row,) = list(store.rows())
        assert (row.hash, row.status, row.world, row.n_robots, row.seed) == (
            config_hash(TINY),
            "ok",
            "world2",
            2,
            3,
        )
        assert row.config == canonical_config(TINY)
        direct = run(TINY)
        loaded = store.load_result(row.hash)
        expect, got = direct.to_dict(), loaded.to_dict()
        expect.pop("timing"), got.pop("timing")
        assert got == expect
        np.testing.assert_array_equal(loaded.series.coverage_cells, direct.series.coverage_cells)
        np.testing.assert_array_equal(loaded.series.union_cells, direct.series.union_cells)
        np.testing.assert_allclose(loaded.series.poses, direct.series.poses, atol=1e-5)
        np.testing.assert_array_equal(loaded.coverage_owner, direct.coverage_owner)
        robots = store.conn.execute(
            "SELECT robot_id, coverage_cells, interrupted_steps FROM robots ORDER BY robot_id"
        ).fetchall()
        assert robots == [(r.id, r.coverage_cells, r.interrupted_steps) for r in direct.robots]
        versions = json.loads(store.conn.execute("SELECT versions_json FROM runs").fetchone()[0])
        assert set(versions) == {"bullet_search", "python", "numpy", "pybullet"}


def test_ok_rows_are_never_overwritten_and_failed_rows_are(tmp_path):
    config = TINY.replace(seed=9)
    h = config_hash(config)
    with Store.open(tmp_path / "s.db") as store:
        failed = {
            **fake_payload(config, [10.0, 20.0]),
            "status": "failed",
            "result": None,
            "series": None,
            "error": "RuntimeError: boom",
        }
        assert store.record(h, failed)
        assert store.status_of(h) == "failed"
        assert store.record(h, fake_payload(config, [10.0, 20.0]))
        assert store.record(h, fake_payload(config, [50.0, 60.0])) is False
        row = store.conn.execute(
            "SELECT status, error, attempts, coverage_mean_pct FROM runs"
        ).fetchone()
        assert row == ("ok", None, 2, 15.0)
        assert store.conn.execute("SELECT COUNT(*) FROM robots").fetchone()[0] == 2
        series = decode_series(store.conn.execute("SELECT series FROM runs").fetchone()[0])
        assert series.poses.shape == (4, 2, 3)


def _foreign(path):
    conn = sqlite3.connect(path)
    conn.execute("CREATE TABLE runs (x)")
    conn.commit()
    conn.close()


def _truncated(path, tmp_path):
    good = tmp_path / "good.db"
    with Store.open(good) as store:
        for seed in range(30):
            c = TINY.replace(seed=seed)
            store.record(config_hash(c), fake_payload(c, [1.0, 2.0]))
    data = good.read_bytes()
    path.write_bytes(data[: len(data) // 2])


@pytest.mark.parametrize("kind", ["random", "text", "foreign", "truncated"])
def test_foreign_or_corrupt_files_are_refused_and_untouched(tmp_path, kind):
    path = tmp_path / "x.db"
    if kind == "random":
        path.write_bytes(np.random.default_rng(0).bytes(8192))
    elif kind == "text":
        path.write_text("hello, I am not a database\n")
    elif kind == "foreign":
        _foreign(path)
    else:
        _truncated(path, tmp_path)
    before = path.read_bytes()
    for readonly in (False, True):
        with pytest.raises(InputError, match="--db"):
            Store.open(path, readonly=readonly)
    with pytest.raises(InputError):
        Store.check(path)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith("x.db")) == ["x.db"]


def test_new_store_is_marked_and_missing_readonly_is_an_error(tmp_path):
    with pytest.raises(InputError, match="no such database"):
        Store.open(tmp_path / "missing.db", readonly=True)
    assert not (tmp_path / "missing.db").exists()
    with Store.open(tmp_path / "sub" / "new.db") as store:
        assert store.conn.execute("PRAGMA application_id").fetchone()[0] == APPLICATION_ID
        assert store.conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    assert Store.check(tmp_path / "sub" / "new.db") is True
