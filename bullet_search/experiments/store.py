"""The sweep result store: one SQLite file, one row per run keyed by its config hash.

Tables (schema version 2; the SQL is ``store_file.SCHEMA``, a file is opened and checked by
``store_file``):

- ``meta(key, value)``: ``magic = bullet-search-sweep-store``, ``schema_version``, ``created_at``;
  the file also carries ``PRAGMA application_id`` = 0x42535357 ("BSSW"). A file without both
  (another application's database, or not a database) is refused with an InputError and never
  written.
- ``runs``: ``hash`` (sha256 of the canonical config JSON, primary key), ``config_json``, the
  cross axes (world, strategy, n_robots, seed, backend, k, variant), ``status`` (ok / failed),
  ``error`` (traceback text), result.json scalars (tau, area_max_cells, free_cells, steps_run)
  and team metrics, the whole ``result_json``, ``series`` and ``explored`` blobs
  (see ``codec``), ``timing_json``, ``versions_json`` (bullet_search, python, numpy, pybullet),
  ``started_at`` / ``finished_at`` (UTC, from the worker), ``wall_s``, ``cpu_s`` (the
  worker's process CPU time), ``host``, ``pid``,
  ``attempts``.
- ``robots``: one row per robot of an ok run (``hash``, ``robot_id`` and result.json's
  per-robot metrics).

Only a sweep's parent process writes. Each run is one ``BEGIN IMMEDIATE`` ... ``COMMIT``
(WAL journal, ``synchronous = FULL``, 30 s busy timeout), so a killed sweep loses at most the
runs still in flight and two sweeps on one file serialise their writes. An ``ok`` row is never
overwritten: if two sweeps finish the same run, the first one stored wins.
"""

from __future__ import annotations

import contextlib
import json
import sqlite3
import zipfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bullet_search.config import RunConfig
from bullet_search.errors import InputError
from bullet_search.experiments.codec import (
    canonical_config,
    canonical_json,
    decode_explored,
    decode_series,
)
from bullet_search.experiments.store_check import check_result_dict
from bullet_search.experiments.store_file import (
    check_path,
    open_connection,
)
from bullet_search.simulation.result import Result

DEFAULT_DB = Path("runs/sweep.db")
BLOB_ERRORS = (ValueError, KeyError, TypeError, OSError, EOFError, zipfile.BadZipFile)
"""What unpacking a damaged series or explored blob raises (numpy's npz reader)."""
AXES = ("world", "strategy", "robots", "seed", "backend")

RUN_COLUMNS = (
    "hash",
    "config_json",
    "world",
    "strategy",
    "n_robots",
    "seed",
    "backend",
    "k",
    "variant",
    "status",
    "error",
    "tau",
    "area_max_cells",
    "free_cells",
    "steps_run",
    "coverage_mean_pct",
    "coverage_std_pct",
    "interrupted_mean_pct",
    "union_cells",
    "union_pct_of_free",
    "distance_total_m",
    "result_json",
    "series",
    "explored",
    "timing_json",
    "versions_json",
    "started_at",
    "finished_at",
    "wall_s",
    "cpu_s",
    "host",
    "pid",
)


def variant_of(config: dict[str, Any]) -> str:
    """The config's settings other than the cross axes that differ from RunConfig's defaults.

    ``""`` means the defaults (the paper's parameters); otherwise e.g. ``"k=0.05, steps=40"``.
    Report and compare group runs by it, so runs with different settings never pool.
    """
    defaults = canonical_config(RunConfig())
    parts = []
    for key in sorted(config):
        if key in AXES or key == "world_sha256":  # the hash pins the world axis
            continue
        if config[key] != defaults.get(key):
            value = config[key]
            parts.append(f"{key}={canonical_json(value) if isinstance(value, dict) else value}")
    return ", ".join(parts)


@dataclass(frozen=True)
class RunRow:
    """One stored run, without its blobs."""

    hash: str
    config: dict[str, Any]
    world: str
    strategy: str
    n_robots: int
    seed: int
    backend: str
    k: float
    variant: str
    status: str
    error: str | None
    result: dict[str, Any] | None
    started_at: str | None
    finished_at: str | None
    wall_s: float | None
    attempts: int


class Store:
    """An open result store. Use ``Store.open(path)``; close with ``close()`` or ``with``."""

    def __init__(self, conn: sqlite3.Connection, path: Path, readonly: bool) -> None:
        self.conn = conn
        self.path = path
        self.readonly = readonly

    # --- opening ----------------------------------------------------------------------------
    @classmethod
    def check(cls, path: Path) -> bool:
        """Validate ``path`` without writing: True if it is a store, False if it is to be made.

        Raises InputError for a foreign, corrupt or unreadable file, or an unwritable place.
        """
        return check_path(path)

    @classmethod
    def open(cls, path: Path, readonly: bool = False) -> Store:
        """Open (or, unless ``readonly``, create) a store; refuse anything that is not one."""
        path = Path(path)
        return cls(open_connection(path, readonly), path, readonly)

    def close(self) -> None:
        self.conn.close()

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # --- writing ----------------------------------------------------------------------------
    def record(self, run_hash: str, payload: dict[str, Any]) -> bool:
        """Commit one finished run (ok or failed) at once. False if an ok row already existed.

        A finished run whose values SQLite cannot hold (an integer beyond 64 bits, ...) is
        stored as failed with that reason instead of being dropped.
        """
        try:
            return self._record(run_hash, payload)
        except (OverflowError, sqlite3.InterfaceError, sqlite3.DataError, TypeError) as exc:
            if payload.get("status") != "ok":
                raise
            failed = {
                key: payload.get(key)
                for key in ("config", "versions", "started_at", "finished_at", "wall_s")
            }
            failed.update(cpu_s=payload.get("cpu_s"), host=payload.get("host"))
            failed.update(pid=payload.get("pid"), status="failed")
            failed["error"] = f"the finished run could not be stored: {type(exc).__name__}: {exc}"
            return self._record(run_hash, failed)

    def _record(self, run_hash: str, payload: dict[str, Any]) -> bool:
        config = canonical_config(payload["config"]) if payload.get("config") else None
        if config is None:
            raise ValueError("payload without config")
        result = payload.get("result")
        team = (result or {}).get("team", {})
        values: dict[str, Any] = {
            "hash": run_hash,
            "config_json": canonical_json(config),
            "world": config["world"],
            "strategy": config["strategy"],
            "n_robots": config["robots"],
            "seed": config["seed"],
            "backend": config["backend"],
            "k": config["k"],
            "variant": variant_of(config),
            "status": payload["status"],
            "error": payload.get("error"),
            "tau": (result or {}).get("tau"),
            "area_max_cells": (result or {}).get("area_max_cells"),
            "free_cells": (result or {}).get("free_cells"),
            "steps_run": (result or {}).get("steps_run"),
            "coverage_mean_pct": team.get("coverage_mean_pct"),
            "coverage_std_pct": team.get("coverage_std_pct"),
            "interrupted_mean_pct": team.get("interrupted_mean_pct"),
            "union_cells": team.get("union_cells"),
            "union_pct_of_free": team.get("union_pct_of_free"),
            "distance_total_m": team.get("distance_total_m"),
            "result_json": json.dumps(result) if result is not None else None,
            "series": payload.get("series"),
            "explored": payload.get("explored"),
            "timing_json": json.dumps(result["timing"]) if result else None,
            "versions_json": json.dumps(payload.get("versions")),
            "started_at": payload.get("started_at"),
            "finished_at": payload.get("finished_at"),
            "wall_s": payload.get("wall_s"),
            "cpu_s": payload.get("cpu_s"),
            "host": payload.get("host"),
            "pid": payload.get("pid"),
        }
        cols = ", ".join(RUN_COLUMNS)
        marks = ", ".join(f":{c}" for c in RUN_COLUMNS)
        updates = ", ".join(f"{c} = excluded.{c}" for c in RUN_COLUMNS if c != "hash")
        conn = self.conn
        conn.execute("BEGIN IMMEDIATE")
        try:
            cur = conn.execute(
                f"INSERT INTO runs ({cols}) VALUES ({marks}) ON CONFLICT (hash) DO UPDATE SET "
                f"{updates}, attempts = runs.attempts + 1 WHERE runs.status != 'ok'",
                values,
            )
            stored = cur.rowcount > 0
            if stored:
                conn.execute("DELETE FROM robots WHERE hash = ?", (run_hash,))
                for r in (result or {}).get("robots", []):
                    breakdown = r.get("interrupted_breakdown_steps")
                    losses = r.get("losses")
                    conn.execute(
                        "INSERT INTO robots VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                        (
                            run_hash,
                            r["id"],
                            r["coverage_pct"],
                            r["coverage_cells"],
                            r["sensed_pct"],
                            r["sensed_cells"],
                            r["interrupted_pct"],
                            r["interrupted_steps"],
                            r["distance_m"],
                            json.dumps(breakdown) if breakdown is not None else None,
                            r.get("explored_pct"),
                            json.dumps(losses["pct"]) if losses is not None else None,
                        ),
                    )
            conn.execute("COMMIT")
        except BaseException:
            # SQLite may have rolled back itself (a full disk, an interrupt): never mask the
            # cause with "cannot rollback - no transaction is active"
            if conn.in_transaction:
                with contextlib.suppress(sqlite3.Error):
                    conn.execute("ROLLBACK")
            raise
        return stored

    # --- reading ----------------------------------------------------------------------------
    def statuses(self) -> dict[str, str]:
        """hash -> status of every stored run."""
        return dict(self.conn.execute("SELECT hash, status FROM runs").fetchall())

    def status_of(self, run_hash: str) -> str | None:
        row = self.conn.execute("SELECT status FROM runs WHERE hash = ?", (run_hash,)).fetchone()
        return row[0] if row else None

    def rows(
        self, status: str | None = None, where: str = "", params: tuple[Any, ...] = ()
    ) -> Iterator[RunRow]:
        """Stored runs (without blobs), ordered by the cross axes."""
        clauses = [c for c in (where, "status = ?" if status else "") if c]
        sql = (
            "SELECT hash, config_json, world, strategy, n_robots, seed, backend, k, variant, "
            "status, error, result_json, started_at, finished_at, wall_s, attempts FROM runs"
        )
        if clauses:
            sql += " WHERE " + " AND ".join(f"({c})" for c in clauses)
        sql += " ORDER BY backend, variant, n_robots, strategy, world, seed"
        args = params + ((status,) if status else ())
        for row in self.conn.execute(sql, args):
            config = self.decode_json(row[0], "config_json", row[1])
            result = self.decode_json(row[0], "result_json", row[11]) if row[11] else None
            if not isinstance(config, dict) or not (result is None or isinstance(result, dict)):
                raise self.damaged(row[0], "config_json or result_json is not a mapping")
            yield RunRow(
                row[0],
                config,
                row[2],
                row[3],
                row[4],
                row[5],
                row[6],
                row[7],
                row[8],
                row[9],
                row[10],
                result,
                row[12],
                row[13],
                row[14],
                row[15],
            )

    def damaged(self, run_hash: str, what: str) -> InputError:
        """The one-line error for a stored row that cannot be what this code wrote."""
        return InputError(f"--db {self.path}: run {str(run_hash)[:12]} is damaged ({what})")

    def decode_json(self, run_hash: str, column: str, text: Any) -> Any:
        """A JSON column of a row; a damaged one is one ``InputError`` line."""
        try:
            return json.loads(text)
        except (TypeError, ValueError, RecursionError) as exc:
            raise self.damaged(run_hash, f"{column}: {exc}") from None

    def robot_coverages(self, hashes: list[str]) -> list[tuple[str, int, float, float]]:
        """(hash, robot_id, coverage_pct, interrupted_pct) for the robots of these runs."""
        out: list[tuple[str, int, float, float]] = []
        for i in range(0, len(hashes), 500):
            chunk = hashes[i : i + 500]
            marks = ",".join("?" * len(chunk))
            out += self.conn.execute(
                f"SELECT hash, robot_id, coverage_pct, interrupted_pct FROM robots "
                f"WHERE hash IN ({marks}) ORDER BY hash, robot_id",
                chunk,
            ).fetchall()
        return out

    def resolve_hash(self, prefix: str) -> str:
        """The full hash of the run whose hash starts with ``prefix`` (at least 6 characters)."""
        prefix = prefix.strip().lower()
        if len(prefix) < 6 or any(c not in "0123456789abcdef" for c in prefix):
            raise InputError(f"--run {prefix!r}: give at least 6 hex digits of a run hash")
        found = [
            r[0]
            for r in self.conn.execute(
                "SELECT hash FROM runs WHERE hash LIKE ? LIMIT 2", (prefix + "%",)
            )
        ]
        if not found:
            raise InputError(f"--run {prefix}: no such run in {self.path}")
        if len(found) > 1:
            raise InputError(f"--run {prefix}: ambiguous, give more digits")
        return found[0]

    def load_result(self, run_hash: str) -> Result:
        """Rebuild the full Result of an ok run (metrics, series with poses, explored map)."""
        row = self.conn.execute(
            "SELECT config_json, result_json, series, explored, status FROM runs WHERE hash = ?",
            (run_hash,),
        ).fetchone()
        if row is None:
            raise InputError(f"run {run_hash}: not in {self.path}")
        if row[4] != "ok":
            raise InputError(f"run {run_hash[:12]}: failed, it has no result")
        config = self.decode_json(run_hash, "config_json", row[0])
        data = self.decode_json(run_hash, "result_json", row[1])
        check_result_dict(self, run_hash, config, data)
        try:
            series = decode_series(row[2])
        except BLOB_ERRORS as exc:
            raise self.damaged(run_hash, f"series blob: {exc}") from None
        explored = self.explored(run_hash) if row[3] is not None else None
        owner = None if explored is None else explored[0]
        n_robots = len(data["robots"])
        if series.poses.shape[:2] != (data["steps_run"] + 1, n_robots):
            raise self.damaged(run_hash, "series of another length or team than result_json")
        if owner is not None and int(owner.max()) >= n_robots:
            raise self.damaged(run_hash, "explored map owned by robots the run did not have")
        return Result.from_dict(data, config, series, owner)

    def explored(self, run_hash: str) -> tuple[Any, Any, float] | None:
        """(coverage_owner, obstacles, cell_m) of a run, or None when not stored."""
        row = self.conn.execute("SELECT explored FROM runs WHERE hash = ?", (run_hash,)).fetchone()
        if not row or row[0] is None:
            return None
        try:
            return decode_explored(row[0])
        except BLOB_ERRORS as exc:
            raise self.damaged(run_hash, f"explored blob: {exc}") from None

    def cell_counts(self) -> list[tuple[str, str, int, str, str, int, int]]:
        """(world, strategy, N, backend, variant, ok, failed) per cell of the cross."""
        return self.conn.execute(
            "SELECT world, strategy, n_robots, backend, variant, "
            "SUM(status = 'ok'), SUM(status = 'failed') FROM runs "
            "GROUP BY world, strategy, n_robots, backend, variant "
            "ORDER BY backend, variant, n_robots, strategy, world"
        ).fetchall()
